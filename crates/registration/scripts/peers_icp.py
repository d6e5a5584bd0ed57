"""Peer timings and basins for meridian-registration (Open3D, with libigl/trimesh as fallbacks).

Usage: python peers_icp.py MESH OUTDIR
Writes OUTDIR/src.npy, OUTDIR/tgt.npy (100k points each, different seeds, the source moved by a
known motion) and prints Open3D's point-to-point and point-to-plane times and final RMSE, then
Open3D's basin (largest rotation recovered) on the same motion axes as examples/basin.rs.
"""
import sys, time, json
import numpy as np
import open3d as o3d

mesh_path, out = sys.argv[1], sys.argv[2]
mesh = o3d.io.read_triangle_mesh(mesh_path)
v = np.asarray(mesh.vertices)
diag = float(np.linalg.norm(v.max(0) - v.min(0)))
centre = (v.max(0) + v.min(0)) / 2

def motion(axis, deg, shift):
    axis = np.asarray(axis, float); axis /= np.linalg.norm(axis)
    a = np.radians(deg)
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    R = np.eye(3) + np.sin(a) * K + (1 - np.cos(a)) * K @ K
    T = np.eye(4); T[:3, :3] = R; T[:3, 3] = centre + np.asarray(shift) * diag - R @ centre
    return T

o3d.utility.random.seed(1)
tgt = np.asarray(mesh.sample_points_uniformly(100_000).points)
o3d.utility.random.seed(2)
src0 = np.asarray(mesh.sample_points_uniformly(100_000).points)
G = motion([1, 2, 0.5], 10.0, [0.03, -0.02, 0.02])
src = src0 @ G[:3, :3].T + G[:3, 3]
np.save(f"{out}/src.npy", src); np.save(f"{out}/tgt.npy", tgt)

def pc(x):
    p = o3d.geometry.PointCloud(); p.points = o3d.utility.Vector3dVector(x); return p

S, T = pc(src), pc(tgt)
T.estimate_normals(o3d.geometry.KDTreeSearchParamKNN(12))
dmax = 0.05 * diag
crit = o3d.pipelines.registration.ICPConvergenceCriteria(max_iteration=30)
res = {}
for name, est in [("point", o3d.pipelines.registration.TransformationEstimationPointToPoint()),
                  ("plane", o3d.pipelines.registration.TransformationEstimationPointToPlane())]:
    best = 1e9
    for _ in range(3):
        t0 = time.perf_counter()
        r = o3d.pipelines.registration.registration_icp(S, T, dmax, np.eye(4), est, crit)
        best = min(best, time.perf_counter() - t0)
    Tinv = np.linalg.inv(G)
    dR = r.transformation[:3, :3] @ Tinv[:3, :3].T
    ang = np.degrees(np.arccos(np.clip((np.trace(dR) - 1) / 2, -1, 1)))
    res[name] = dict(seconds=best, rmse=r.inlier_rmse, fitness=r.fitness, rot_err_deg=float(ang))
print(json.dumps(dict(diag=diag, dmax=dmax, icp=res), indent=1))

# Basin: rotations about 6 fixed axes, 30k points, no distance limit; success = rotation error < 0.5 deg.
axes = [[1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 0], [1, -1, 1], [0.3, 1, -0.7]]
small = src0[::3]
basin = {}
for name, est in [("point", o3d.pipelines.registration.TransformationEstimationPointToPoint()),
                  ("plane", o3d.pipelines.registration.TransformationEstimationPointToPlane())]:
    largest = {}
    for ai, ax in enumerate(axes):
        ok_max = 0
        for deg in range(10, 181, 10):
            G2 = motion(ax, deg, [0, 0, 0])
            s2 = small @ G2[:3, :3].T + G2[:3, 3]
            r = o3d.pipelines.registration.registration_icp(pc(s2), T, 10 * diag, np.eye(4), est,
                    o3d.pipelines.registration.ICPConvergenceCriteria(1e-9, 1e-9, 200))
            dR = r.transformation[:3, :3] @ G2[:3, :3]
            ang = np.degrees(np.arccos(np.clip((np.trace(dR) - 1) / 2, -1, 1)))
            if ang < 0.5:
                ok_max = deg
            else:
                break
        largest[ai] = ok_max
    basin[name] = largest
print(json.dumps(dict(open3d_basin_deg=basin)))
