"""Peer side of the core benchmark cases: `python bench_core.py CASE INPUT RUNS` prints JSON
{"times": [...seconds...], "peak_rss_kib": N}. Each case runs in its own process so that the
peak RSS belongs to that case. Add a case: one function `setup(path) -> timed callable` below.
"""

import sys

import bench_common as bc


def load_trimesh(path):
    import trimesh

    return lambda: trimesh.load(path, process=False, force="mesh")


def load_igl(path):
    import igl

    return lambda: igl.read_triangle_mesh(path)


def topology_trimesh(path):
    import trimesh

    m = trimesh.load(path, process=False, force="mesh")
    V, F = m.vertices, m.faces

    def run():
        t = trimesh.Trimesh(V, F, process=False)
        return t.edges_unique, t.face_adjacency

    return run


if __name__ == "__main__":
    bc.main(globals(), sys.argv[1:])
