"""Reference dumps of decimation (issue 25 item 1): the peers' quadric decimations at 10% of the
faces, measured against the input the way Meridian measures its own output.

Peers, each to round(0.1 * F) faces on exactly our V, F:
- libigl `igl.decimate` (edge collapse, shortest edge, midpoint placement) and `igl.qslim`
  (Garland-Heckbert quadrics);
- Open3D `simplify_quadric_decimation(target_number_of_triangles)`;
- PyMeshLab `meshing_decimation_quadric_edge_collapse(targetfacenum, preserveboundary=True,
  optimalplacement=True, preservenormal=True, planarquadric=True)`.

Measure (the one of `meridian_fairing::quality::surface_distances`): point-to-surface distances
from every referenced output vertex to the input's triangles (mean, RMS, max), and from every
input vertex to the output's triangles; the symmetric Hausdorff distance is the larger maximum.
Both sides are vertex-sampled, so it is a lower bound, tight at similar densities. Angles: the
smallest corner angle (degrees) and the share of triangles with an angle under 10 degrees.

With `MERIDIAN_BIN` set to a `meridian` binary (a release build), Meridian's own
`meridian simplify --faces N` runs on the same V, F and is measured the same way (`ours_*`).
The validation compares ours with the best peer at equal face counts.
"""

import os
import subprocess
import tempfile

import igl
import numpy as np

import refs_common as rc

DEC_MESHES = {"armadillo", "igea", "spot", "fandisk"}
RATIO = 0.1


def referenced(V, F):
    used = np.unique(F.ravel())
    return V[used]


def surface_distances(V, F, V0, F0):
    """(mean, rms, hausdorff) of mesh (V, F) against the reference (V0, F0)."""
    d_ab = np.sqrt(igl.point_mesh_squared_distance(referenced(V, F), V0, F0)[0])
    d_ba = np.sqrt(igl.point_mesh_squared_distance(referenced(V0, F0), V, F)[0])
    return float(d_ab.mean()), float(np.sqrt((d_ab ** 2).mean())), float(max(d_ab.max(), d_ba.max()))


def angles(V, F):
    """(smallest angle in degrees, share of triangles with an angle under 10 degrees)."""
    a = igl.internal_angles(V, F)
    a = np.nan_to_num(a, nan=0.0)
    return float(np.degrees(a.min())), float(np.mean(a.min(axis=1) < np.radians(10.0)))


def peer_libigl_decimate(V, F, n):
    U, G, _, _ = igl.decimate(V, F.astype(np.int32), n)
    return U, G


def peer_libigl_qslim(V, F, n):
    U, G, _, _ = igl.qslim(V, F.astype(np.int32), n)
    return U, G


def peer_open3d(V, F, n):
    import open3d as o3d

    m = o3d.geometry.TriangleMesh(o3d.utility.Vector3dVector(V), o3d.utility.Vector3iVector(F.astype(np.int32)))
    s = m.simplify_quadric_decimation(target_number_of_triangles=n)
    return np.asarray(s.vertices), np.asarray(s.triangles).astype(np.int64)


def peer_pymeshlab(V, F, n):
    import pymeshlab

    ms = pymeshlab.MeshSet()
    ms.add_mesh(pymeshlab.Mesh(V, F.astype(np.int32)))
    ms.meshing_decimation_quadric_edge_collapse(
        targetfacenum=n, preserveboundary=True, optimalplacement=True, preservenormal=True, planarquadric=True
    )
    m = ms.current_mesh()
    return m.vertex_matrix(), m.face_matrix().astype(np.int64)


def ours(V, F, n):
    binary = os.environ.get("MERIDIAN_BIN")
    if not binary:
        return None
    with tempfile.TemporaryDirectory() as d:
        src, out = os.path.join(d, "in.obj"), os.path.join(d, "out.obj")
        with open(src, "w") as f:
            np.savetxt(f, V, fmt="v %.17g %.17g %.17g")
            np.savetxt(f, F + 1, fmt="f %d %d %d")
        subprocess.run([binary, "simplify", src, "--faces", str(n), "--out", out, "--json"],
                       check=True, capture_output=True)
        U, G = [], []
        with open(out) as f:
            for line in f:
                w = line.split()
                if w and w[0] == "v":
                    U.append([float(x) for x in w[1:4]])
                elif w and w[0] == "f":
                    G.append([int(x.split("/")[0]) - 1 for x in w[1:4]])
        return np.array(U), np.array(G, dtype=np.int64)


PEERS = [
    ("libigl_decimate", peer_libigl_decimate, "igl.decimate(V, F, n)"),
    ("libigl_qslim", peer_libigl_qslim, "igl.qslim(V, F, n)"),
    ("open3d", peer_open3d, "open3d simplify_quadric_decimation(target_number_of_triangles=n)"),
    ("pymeshlab", peer_pymeshlab,
     "pymeshlab meshing_decimation_quadric_edge_collapse(targetfacenum=n, preserveboundary, optimalplacement, preservenormal, planarquadric)"),
    ("ours", ours, "meridian simplify --faces n (MERIDIAN_BIN)"),
]


def decimation(mesh, out):
    V, F = np.asarray(mesh.V, dtype=np.float64), mesh.F.astype(np.int64)
    n = max(1, int(round(RATIO * len(F))))
    d = rc.Dump("remeshing_dec", mesh, out)
    d.count("target_faces", n, peer="numpy: round(0.1 F)")
    for name, run, peer in PEERS:
        try:
            res = run(V, F, n)
        except Exception as e:  # a peer that fails on a mesh is recorded as having no answer
            print(f"    {name} failed: {e}", flush=True)
            res = None
        if res is None:
            d.count(f"{name}_faces", None, peer=peer)
            continue
        U, G = res
        mean, rms, haus = surface_distances(U, G, V, F)
        amin, below = angles(U, G)
        d.count(f"{name}_faces", len(G), peer=peer)
        d.scalar(f"{name}_mean_distance", mean, peer=peer + "; igl.point_mesh_squared_distance")
        d.scalar(f"{name}_rms_distance", rms, peer=peer + "; igl.point_mesh_squared_distance")
        d.scalar(f"{name}_hausdorff", haus, peer=peer + "; igl.point_mesh_squared_distance both ways")
        d.scalar(f"{name}_min_angle_deg", amin, peer=peer + "; igl.internal_angles")
        d.scalar(f"{name}_share_below_10", below, peer=peer + "; igl.internal_angles")
        print(f"    {name}: {len(G)} F, hausdorff {haus:.3e}, mean {mean:.3e}, min angle {amin:.2f}", flush=True)
    d.close()


def main():
    rc.run("remeshing_dec", decimation, ["libigl", "open3d-cpu", "pymeshlab", "numpy"], only=DEC_MESHES)


if __name__ == "__main__":
    main()
