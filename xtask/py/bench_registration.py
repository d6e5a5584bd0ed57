"""Peer side of the registration benchmark cases (see bench_core.py for the protocol).

As xtask/src/bench/registration.rs: the bunny, 100k area-uniform samples for the target and 100k
(another seed) of the bunny moved by 10° about (1, 2, 0.5) through the box centre then
(0.03, -0.02, 0.02) diagonals for the source; at most 30 iterations, maximum correspondence
distance 5% of the diagonal, target normals from 12 neighbours estimated in the untimed setup.
The timed call is `registration_icp` (it builds its own kd-tree of the target). The final RMSE
is printed on stderr.

Threads: Open3D's ICP correspondence search and reductions run in OpenMP over all hardware
threads, as rayon.
"""

import sys

import numpy as np

import bench_common as bc

N = 100_000


def _rot(axis, deg):
    a = np.asarray(axis, float)
    a /= np.linalg.norm(a)
    t = np.radians(deg)
    K = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + np.sin(t) * K + (1 - np.cos(t)) * K @ K


def _setup(path):
    import open3d as o3d

    mesh = o3d.io.read_triangle_mesh(path)
    v = np.asarray(mesh.vertices)
    lo, hi = v.min(0), v.max(0)
    diag, centre = float(np.linalg.norm(hi - lo)), (lo + hi) / 2
    o3d.utility.random.seed(1)
    tgt = mesh.sample_points_uniformly(N)
    o3d.utility.random.seed(2)
    src = np.asarray(mesh.sample_points_uniformly(N).points)
    R = _rot([1, 2, 0.5], 10.0)
    shift = np.array([0.03, -0.02, 0.02]) * diag
    src = src @ R.T + (centre + shift - R @ centre)
    tgt.estimate_normals(o3d.geometry.KDTreeSearchParamKNN(12))
    return o3d, o3d.geometry.PointCloud(o3d.utility.Vector3dVector(src)), tgt, 0.05 * diag


def _icp(path, estimation):
    o3d, S, T, dmax = _setup(path)
    reg = o3d.pipelines.registration
    est = getattr(reg, estimation)()
    crit = reg.ICPConvergenceCriteria(max_iteration=30)

    def run():
        r = reg.registration_icp(S, T, dmax, np.eye(4), est, crit)
        print(f"rmse {r.inlier_rmse:.6e} fitness {r.fitness:.4f}", file=sys.stderr)
        return r

    return run


def icp_point_o3d(path):
    return _icp(path, "TransformationEstimationPointToPoint")


def icp_plane_o3d(path):
    return _icp(path, "TransformationEstimationPointToPlane")


if __name__ == "__main__":
    bc.main(globals(), sys.argv[1:])
