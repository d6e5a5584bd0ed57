"""Peer side of the inside-outside benchmark cases (see bench_core.py for the protocol).

Queries are the splitmix64 points of refs_spatial.py (1M of them, in the bounding box grown by
10%), the same numbers Meridian's side uses.

Threads: libigl's winding_number and fast_winding_number run in igl::parallel_for (all
hardware threads, as rayon); both build their hierarchy inside the call, so it is timed (ours
too). trimesh's contains uses its embree intersector (embreex), built in the untimed setup.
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


def wn_igl(path):
    import igl

    V, F = _mesh(path)
    P, _ = rs.queries(V, N)
    return lambda: igl.winding_number(V, F, P)


def fwn_igl(path):
    import igl

    V, F = _mesh(path)
    P, _ = rs.queries(V, N)
    return lambda: igl.fast_winding_number(V, F, P)


def contains_trimesh(path):
    import trimesh

    V, F = _mesh(path)
    P, _ = rs.queries(V, N)
    t = trimesh.Trimesh(V, F, process=False)
    t.ray.intersects_any(P[:1], np.array([[0.0, 0.0, 1.0]]))  # builds the embree scene
    return lambda: t.contains(P)


if __name__ == "__main__":
    bc.main(globals(), sys.argv[1:])
