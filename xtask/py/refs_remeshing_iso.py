"""Isotropic remeshing and hole filling against PyMeshLab, measured the same way for both.

Usage (from the workspace root, after `cargo build --release -p meridian-cli`):

    target/peers-venv/bin/python xtask/py/refs_remeshing_iso.py MESHES_DIR [MERIDIAN_BIN]

For armadillo and fandisk: PyMeshLab's `meshing_isotropic_explicit_remeshing` and
`meridian remesh` at the same absolute target length (1% of the bounding-box diagonal, PyMeshLab's
default), the same 10 iterations and 30° feature angle; both outputs measured by this script:
faces, minimum corner angle, share of triangles with an angle under 10°, and distances to the
input (PyMeshLab's `get_hausdorff_distance`, vertex-sampled both ways: the symmetric maximum and
the mean from the output to the input). Wall times are one run each, after a warm-up.

For the bunny and the beetle: `meridian fill-holes` must leave the mesh closed (no boundary
edge), with PyMeshLab's `meshing_close_holes` as the peer count.
"""

import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np
import pymeshlab


def angles(V, F):
    """Corner angles in degrees, F × 3."""
    P = V[F]
    out = np.empty(F.shape)
    for k in range(3):
        u = P[:, (k + 1) % 3] - P[:, k]
        w = P[:, (k + 2) % 3] - P[:, k]
        out[:, k] = np.degrees(np.arctan2(np.linalg.norm(np.cross(u, w), axis=1), (u * w).sum(1)))
    return out


def distances(ms, out_id, in_id):
    """(symmetric Hausdorff, mean output → input), vertex-sampled both ways."""
    a = ms.get_hausdorff_distance(sampledmesh=out_id, targetmesh=in_id, samplevert=True,
                                  sampleedge=False, sampleface=False)
    b = ms.get_hausdorff_distance(sampledmesh=in_id, targetmesh=out_id, samplevert=True,
                                  sampleedge=False, sampleface=False)
    return max(a["max"], b["max"]), a["mean"]


def quality(ms, out_id, in_id):
    m = ms.mesh(out_id)
    V, F = m.vertex_matrix(), m.face_matrix()
    a = angles(V, F)
    haus, mean = distances(ms, out_id, in_id)
    return {
        "faces": int(F.shape[0]),
        "min_angle": float(a.min()),
        "below_10": float((a.min(1) < 10.0).mean()),
        "hausdorff": haus,
        "mean": mean,
    }


def remesh_row(meshes, name, meridian, tmp):
    path = os.path.join(meshes, name)
    ms = pymeshlab.MeshSet()
    ms.load_new_mesh(path)
    diag = ms.current_mesh().bounding_box().diagonal()
    L = 0.01 * diag
    rows = {}
    # PyMeshLab: warm-up on a copy, then the timed run.
    for timed in (False, True):
        ms.set_current_mesh(0)
        ms.generate_copy_of_current_mesh()
        t0 = time.perf_counter()
        ms.meshing_isotropic_explicit_remeshing(iterations=10, targetlen=pymeshlab.PureValue(L),
                                                featuredeg=30)
        dt = time.perf_counter() - t0
    pm_id = ms.current_mesh_id()
    rows["pymeshlab"] = dict(quality(ms, pm_id, 0), seconds=dt)
    out = os.path.join(tmp, "meridian-" + os.path.splitext(name)[0] + ".ply")
    cmd = [meridian, "remesh", path, "--edge-length", repr(L), "--iterations", "10",
           "--features", "30", "--out", out, "--json"]
    subprocess.run(cmd, check=True, capture_output=True)  # warm-up
    t0 = time.perf_counter()
    run = subprocess.run(cmd, check=True, capture_output=True)
    dt = time.perf_counter() - t0
    ours = json.loads(run.stdout)
    ms.load_new_mesh(out)
    rows["meridian"] = dict(quality(ms, ms.current_mesh_id(), 0), seconds=dt,
                            reported_hausdorff=ours["hausdorff"])
    return L, rows


def boundary_edges(F):
    e = np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1)
    _, counts = np.unique(e, axis=0, return_counts=True)
    return int((counts == 1).sum())


def fill_row(meshes, name, meridian, tmp):
    path = os.path.join(meshes, name)
    out = os.path.join(tmp, "filled-" + os.path.splitext(name)[0] + ".ply")
    t0 = time.perf_counter()
    run = subprocess.run([meridian, "fill-holes", path, "--out", out, "--json"], check=True,
                         capture_output=True)
    dt = time.perf_counter() - t0
    ours = json.loads(run.stdout)
    ms = pymeshlab.MeshSet()
    ms.load_new_mesh(out)
    F = ms.current_mesh().face_matrix()
    ms2 = pymeshlab.MeshSet()
    ms2.load_new_mesh(path)
    ms2.meshing_close_holes(maxholesize=1000)
    return {
        "loops": ours["loops"],
        "filled": ours["filled"],
        "meridian_boundary_edges_after": boundary_edges(F),
        "pymeshlab_boundary_edges_after": boundary_edges(ms2.current_mesh().face_matrix()),
        "seconds": dt,
    }


def main():
    meshes = sys.argv[1]
    meridian = sys.argv[2] if len(sys.argv) > 2 else "target/release/meridian"
    with tempfile.TemporaryDirectory() as tmp:
        for name in ("armadillo.obj", "fandisk.off"):
            L, rows = remesh_row(meshes, name, meridian, tmp)
            print(f"{name}: target edge length {L:.6g}")
            print(f"  {'':10} {'faces':>8} {'min°':>7} {'<10°':>8} {'Hausdorff':>11} "
                  f"{'mean':>11} {'s':>7}")
            for who, r in rows.items():
                print(f"  {who:10} {r['faces']:8d} {r['min_angle']:7.2f} "
                      f"{100 * r['below_10']:7.3f}% {r['hausdorff']:11.4e} {r['mean']:11.4e} "
                      f"{r['seconds']:7.2f}")
        for name in ("stanford-bunny.obj", "beetle.off"):
            print(name, json.dumps(fill_row(meshes, name, meridian, tmp)))


if __name__ == "__main__":
    main()
