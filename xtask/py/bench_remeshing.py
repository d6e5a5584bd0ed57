"""Peer side of the remeshing benchmark cases (see bench_core.py for the protocol).

Decimation: the 1M-face bench mesh to round(0.1 F) faces. Isotropic remeshing: the armadillo
at 1% of its bounding-box diagonal, 10 iterations, 30-degree features (the settings of
refs_remeshing_iso.py). Reading the file is untimed; each timed call starts from V, F.
"""

import sys

import numpy as np

import bench_common as bc

RATIO = 0.1


def _vf(path):
    import igl

    V, F = igl.read_triangle_mesh(path)
    return np.ascontiguousarray(V, dtype=np.float64), np.ascontiguousarray(F, dtype=np.int32)


def _target(F):
    return int(round(RATIO * len(F)))


def decimate_open3d(path):
    import open3d as o3d

    V, F = _vf(path)
    n = _target(F)

    def run():
        m = o3d.geometry.TriangleMesh(o3d.utility.Vector3dVector(V), o3d.utility.Vector3iVector(F))
        return m.simplify_quadric_decimation(target_number_of_triangles=n)

    return run


def decimate_qslim(path):
    import igl

    V, F = _vf(path)
    n = _target(F)
    return lambda: igl.qslim(V, F, n)


def decimate_igl(path):
    import igl

    V, F = _vf(path)
    n = _target(F)
    return lambda: igl.decimate(V, F, n)


def decimate_pymeshlab(path):
    import pymeshlab

    V, F = _vf(path)
    n = _target(F)

    def run():
        ms = pymeshlab.MeshSet()
        ms.add_mesh(pymeshlab.Mesh(V, F))
        ms.meshing_decimation_quadric_edge_collapse(
            targetfacenum=n, preserveboundary=True, optimalplacement=True, preservenormal=True,
            planarquadric=True)
        return ms.current_mesh().face_number()

    return run


def remesh_pymeshlab(path):
    import pymeshlab

    V, F = _vf(path)
    diag = float(np.linalg.norm(V.max(axis=0) - V.min(axis=0)))

    def run():
        ms = pymeshlab.MeshSet()
        ms.add_mesh(pymeshlab.Mesh(V, F))
        ms.meshing_isotropic_explicit_remeshing(
            iterations=10, targetlen=pymeshlab.PureValue(0.01 * diag), featuredeg=30)
        return ms.current_mesh().face_number()

    return run


CASES = {
    "decimate_open3d": decimate_open3d,
    "decimate_qslim": decimate_qslim,
    "decimate_igl": decimate_igl,
    "decimate_pymeshlab": decimate_pymeshlab,
    "remesh_pymeshlab": remesh_pymeshlab,
}

if __name__ == "__main__":
    bc.main(CASES, sys.argv[1:])
