"""Peer side of the deformation benchmark cases (see bench_core.py for the protocol).

The cap is camelhead.off subdivided once with igl.upsample (90,816 faces), untimed, as
Meridian's side does with its own midpoint subdivision. The handles follow refs_deformation.py
(the lowest and highest 4% along the longest axis, the high end turned 0.5 rad), untimed. Timed:
libigl from V, F to the deformed positions, except pose_igl (one solve, precomputed).

The armadillo cases read armadillo.obj as it is: arap_open3d bends it by the same end handles
(Open3D's spokes energy, 10 iterations); bbw_igl takes 10 point handles by farthest-point
sampling (farthest_points, the rule of Meridian's side) and is timed once, without a warm-up
(it takes minutes).
"""

import sys

import numpy as np

import bench_common as bc
from bench_param import _cap
from refs_deformation import handles_and_targets


def biharmonic_igl(path):
    import igl

    V, F = _cap(path)
    b, targets = handles_and_targets(V)
    disp = targets - V[b]

    def run():
        return V + igl.harmonic(V, F, b, disp, 2)

    return run


def _arap_igl(path, iterations):
    import igl

    V, F = _cap(path)
    b, targets = handles_and_targets(V)
    F32, b32 = F.astype(np.int32), b.astype(np.int32)

    def run():
        data = igl.ARAPData()
        data.max_iter = iterations
        igl.arap_precomputation(V, F32, 3, b32, data)
        return igl.arap_solve(targets, data, V.copy())

    return run


def arap_igl(path):
    return _arap_igl(path, 10)


def arap50_igl(path):
    """Precomputation + 50 plain iterations: the energy the Anderson row is timed to."""
    return _arap_igl(path, 50)


def pose_igl(path):
    """A further pose of a precomputed k = 2 system: igl.min_quad_with_fixed_precompute of
    Q = (-L) M^-1 (-L) (igl.harmonic's matrix, Voronoi mass) in the setup, then one
    min_quad_with_fixed_solve per new handle position (two poses alternate)."""
    import igl
    import scipy.sparse as sp

    V, F = _cap(path)
    b, targets = handles_and_targets(V)
    # The same handles turned 0.8 rad instead of 0.5: a second pose.
    _, other = handles_and_targets(V, angle=0.8)
    L = igl.cotmatrix(V, F)
    Mi = sp.diags(1.0 / igl.massmatrix(V, F, igl.MASSMATRIX_TYPE_VORONOI).diagonal())
    Q = sp.csc_matrix((-L) @ Mi @ (-L))
    data = igl.min_quad_with_fixed_data()
    igl.min_quad_with_fixed_precompute(Q, b, sp.csc_matrix((0, len(V))), True, data)
    B = np.zeros((len(V), 3))
    poses = [np.ascontiguousarray(targets - V[b]), np.ascontiguousarray(other - V[b])]
    state = {"i": 0}

    def run():
        state["i"] ^= 1
        return V + igl.min_quad_with_fixed_solve(data, B, poses[state["i"]], np.zeros((0, 3)))

    return run


def _armadillo(path):
    import igl

    V, F = igl.read_triangle_mesh(path)
    return np.ascontiguousarray(V, dtype=np.float64), np.ascontiguousarray(F, dtype=np.int64)


def arap_open3d(path):
    import open3d as o3d

    V, F = _armadillo(path)
    b, targets = handles_and_targets(V)
    idx = o3d.utility.IntVector(b.astype(np.int32).tolist())
    pos = o3d.utility.Vector3dVector(targets)
    spokes = o3d.geometry.DeformAsRigidAsPossibleEnergy.Spokes

    def run():
        m = o3d.geometry.TriangleMesh(o3d.utility.Vector3dVector(V), o3d.utility.Vector3iVector(F))
        return m.deform_as_rigid_as_possible(idx, pos, 10, spokes)

    return run


def farthest_points(V, k):
    """k vertices by farthest-point sampling: the lowest x first, then each time the vertex
    farthest from those chosen (np.argmin/argmax: lowest index on ties)."""
    first = int(np.argmin(V[:, 0]))
    idx = [first]
    d = ((V - V[first]) ** 2).sum(axis=1)
    while len(idx) < min(k, len(V)):
        v = int(np.argmax(d))
        idx.append(v)
        d = np.minimum(d, ((V - V[v]) ** 2).sum(axis=1))
    return np.array(idx, dtype=np.int64)


def bbw_igl(path):
    import igl

    V, F = _armadillo(path)
    b = farthest_points(V, 10)
    bc_ = np.eye(len(b))

    def run():
        return igl.bbw(V, F, b, bc_)

    # About ten minutes per call on the 2 shared cores (the active set refactors per iteration
    # and handle, one handle after the other): timed once, without the warm-up.
    run.single = True
    return run


CASES = {
    "biharmonic_igl": biharmonic_igl,
    "arap_igl": arap_igl,
    "arap50_igl": arap50_igl,
    "pose_igl": pose_igl,
    "arap_open3d": arap_open3d,
    "bbw_igl": bbw_igl,
}

if __name__ == "__main__":
    bc.main(CASES, sys.argv[1:])
