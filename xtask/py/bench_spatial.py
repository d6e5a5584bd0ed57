"""Peer side of the spatial benchmark cases (see bench_core.py for the protocol).

Queries and rays are the splitmix64 points of refs_spatial.py (1M of them), the same numbers
Meridian's side uses. Trees and ray scenes are built in the untimed setup: what is timed is the
query batch (the build has its own case).

Threads: libigl's AABB queries run in igl::parallel_for (all hardware threads, as rayon);
trimesh's ray engine here is embree (embreex, float32, with its own threads); scikit-image's
marching cubes is single-threaded.
"""

import sys

import numpy as np

import bench_common as bc
import refs_spatial as rs

N = 1_000_000


def _mesh(path):
    import igl

    V, F = igl.read_triangle_mesh(path)
    return np.ascontiguousarray(V, dtype=np.float64), np.ascontiguousarray(F, dtype=np.int64)


def bvh_igl(path):
    import igl

    V, F = _mesh(path)

    def run():
        t = igl.AABB()
        t.init(V, F)
        return t

    return run


def closest_igl(path):
    import igl

    V, F = _mesh(path)
    P, _ = rs.queries(V, N)
    t = igl.AABB()
    t.init(V, F)
    return lambda: t.squared_distance(V, F, P)


def rays_embree(path):
    import trimesh
    from trimesh.ray.ray_pyembree import RayMeshIntersector

    V, F = _mesh(path)
    P, D = rs.queries(V, N)
    eng = RayMeshIntersector(trimesh.Trimesh(V, F, process=False))
    return lambda: eng.intersects_first(P, D)


def mc_skimage(_path):
    from skimage import measure

    vol = torus_volume(256)
    return lambda: measure.marching_cubes(vol, level=0.0)


def torus_volume(n):
    """Torus (R = 1, r = 0.35) on [-1.5, 1.5]³, n³ points, as bench/cases.rs samples it."""
    i = np.arange(n, dtype=np.float64)
    x = -1.5 + i * (3.0 / (n - 1))
    X, Y, Z = np.meshgrid(x, x, x, indexing="ij")
    q = np.sqrt(X**2 + Y**2) - 1.0
    return np.sqrt(q**2 + Z**2) - 0.35


if __name__ == "__main__":
    bc.main(globals(), sys.argv[1:])
