"""Open3D's and libigl's side of examples/validate.rs: the same known motions on the same dev meshes
(whole and partial scans), and the same basin protocol.

Usage: python peers_validate.py MESH_DIR [--basin-only | --no-basin] [--meshes a.obj,b.off]

Cases (as examples/validate.rs): motions of 5°/0.05, 20°/0.1, 40°/0.2 and 60°/0.2 (rotation
about (0.3, 1, 0.2) through the bounding-box centre, then a shift along (1, -0.5, 0.5) of that
fraction of the diagonal); the partial scan keeps the faces whose centroid c has
(c - centre)·(1, 0.2, 0.4)/|.| >= -0.05 diag. The source is 20k area-uniform samples of the moved
(partial) mesh.

- Open3D 0.20 works on clouds only: the target is 100k area-uniform samples of the mesh with
  their triangles' normals; no distance limit (10 diag); at most 100 iterations (200 for the
  basin), relative fitness/RMSE tolerances 1e-9 (Meridian: 300 iterations, mesh target).
- libigl 2.6.3 `iterative_closest_point` is mesh to mesh (point-to-plane steps on random
  samples re-drawn every iteration, a fixed number of iterations): 5k samples, 100 iterations
  for the accuracy table; 5k samples, 200 iterations for the basin.
(Budgets were cut to fit a loaded 2-core machine; the default mesh list skips armadillo.)

Basin: rotations about six fixed axes in 10° steps up to 180° (no shift); the source is 5k
samples of the moved whole mesh; success = rotation error under 0.5°; the largest rotation
before the first failure is reported per axis.

Prints markdown tables.
"""

import sys

import numpy as np
import open3d as o3d
import igl

AXES = [[1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 0], [1, -1, 1], [0.3, 1, -0.7]]
MOTIONS = [(5.0, 0.05), (20.0, 0.1), (40.0, 0.2), (60.0, 0.2)]
reg = o3d.pipelines.registration


def rot(axis, deg):
    a = np.asarray(axis, float)
    a /= np.linalg.norm(a)
    t = np.radians(deg)
    K = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + np.sin(t) * K + (1 - np.cos(t)) * K @ K


def motion(axis, deg, centre, shift):
    R = rot(axis, deg)
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = centre + shift - R @ centre
    return T


def err(T, G, centre):
    """Rotation error (deg) and translation error at G·centre of T against G⁻¹."""
    H = np.linalg.inv(G)
    dR = T[:3, :3] @ H[:3, :3].T
    ang = np.degrees(np.arccos(np.clip((np.trace(dR) - 1) / 2, -1, 1)))
    x = G[:3, :3] @ centre + G[:3, 3]
    return float(ang), float(np.linalg.norm((T[:3, :3] @ x + T[:3, 3]) - (H[:3, :3] @ x + H[:3, 3])))


def o3d_mesh(V, F):
    m = o3d.geometry.TriangleMesh(o3d.utility.Vector3dVector(V), o3d.utility.Vector3iVector(F))
    m.compute_vertex_normals()
    return m


def samples(V, F, n, seed):
    o3d.utility.random.seed(seed)
    return o3d_mesh(V, F).sample_points_uniformly(n, use_triangle_normal=True)


def moved(V, G):
    return V @ G[:3, :3].T + G[:3, 3]


def run_o3d(src_pts, target, est, iters):
    s = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(src_pts))
    crit = reg.ICPConvergenceCriteria(1e-9, 1e-9, iters)
    r = reg.registration_icp(s, target, DMAX, np.eye(4), est, crit)
    return r.transformation


def run_igl(V, F, VY, FY, n, iters):
    np.random.seed(1)
    R, t = igl.iterative_closest_point(V, F, VY, FY, n, iters)
    # Row vectors: x R + t; as a column-vector 4x4: x' = Rᵀ x + tᵀ.
    T = np.eye(4)
    T[:3, :3] = R.T
    T[:3, 3] = np.asarray(t).ravel()
    return T


def main():
    global DMAX
    d = sys.argv[1]
    basin_only = "--basin-only" in sys.argv
    no_basin = "--no-basin" in sys.argv
    names = ["spot.obj", "fandisk.off", "stanford-bunny.obj"]
    if "--meshes" in sys.argv:
        names = sys.argv[sys.argv.index("--meshes") + 1].split(",")
    p2p, p2l = reg.TransformationEstimationPointToPoint(), reg.TransformationEstimationPointToPlane()
    if not basin_only:
        print("| mesh | scan | peer | motion | rot err (°) | trans err / diag |")
        print("|---|---|---|---|---|---|")
    basins = []
    for name in names:
        V, F = igl.read_triangle_mesh(f"{d}/{name}")
        V = np.ascontiguousarray(V, dtype=np.float64)
        F = np.ascontiguousarray(F, dtype=np.int64)
        lo, hi = V.min(0), V.max(0)
        diag, centre = float(np.linalg.norm(hi - lo)), (lo + hi) / 2
        DMAX = 10 * diag
        tgt = samples(V, F, 100_000, 3)
        if not basin_only:
            cut = np.array([1.0, 0.2, 0.4])
            cut /= np.linalg.norm(cut)
            c = V[F].mean(1)
            for scan, FF in [("whole", F), ("partial", F[(c - centre) @ cut >= -0.05 * diag])]:
                for deg, shift in MOTIONS:
                    sdir = np.array([1.0, -0.5, 0.5])
                    sdir /= np.linalg.norm(sdir)
                    G = motion([0.3, 1, 0.2], deg, centre, sdir * shift * diag)
                    VM = moved(V, G)
                    src = np.asarray(samples(VM, FF, 20_000, 1).points)
                    rows = [
                        ("Open3D PointToPoint", run_o3d(src, tgt, p2p, 100)),
                        ("Open3D PointToPlane", run_o3d(src, tgt, p2l, 100)),
                        ("libigl ICP", run_igl(VM, FF, V, F, 5000, 100)),
                    ]
                    for peer, T in rows:
                        a, t = err(T, G, centre)
                        print(f"| {name} | {scan} | {peer} | {deg:g}°, {shift} diag | {a:.2e} | {t / diag:.2e} |", flush=True)
        for peer in [] if no_basin else ["Open3D PointToPoint", "Open3D PointToPlane", "libigl ICP"]:
            largest = []
            for ax in AXES:
                ok = 0
                for step in range(1, 19):
                    G = motion(ax, 10.0 * step, centre, np.zeros(3))
                    VM = moved(V, G)
                    if peer.startswith("Open3D"):
                        src = np.asarray(samples(VM, F, 5000, 1).points)
                        T = run_o3d(src, tgt, p2p if peer == "Open3D PointToPoint" else p2l, 200)
                    else:
                        T = run_igl(VM, F, V, F, 5000, 200)
                    if err(T, G, centre)[0] < 0.5:
                        ok = 10 * step
                    else:
                        break
                largest.append(ok)
            basins.append((name, peer, largest))
            print(f"basin {name} {peer}: {largest}", file=sys.stderr, flush=True)
    print("\n| mesh | peer | largest rotation recovered per axis (°) | min |")
    print("|---|---|---|---|")
    for name, peer, largest in basins:
        print(f"| {name} | {peer} | {largest} | {min(largest)} |")


if __name__ == "__main__":
    main()
