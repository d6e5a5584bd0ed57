"""Reference dumps of decimation (issue 25 item 1): the peers' quadric decimations at 10% of the
faces, measured against the input the way Meridian measures its own output.

Peers, each to round(0.1 * F) faces on exactly our V, F:
- libigl `igl.decimate` (edge collapse, shortest edge, midpoint placement) and `igl.qslim`
  (Garland-Heckbert quadrics);
- Open3D `simplify_quadric_decimation(target_number_of_triangles)`;
- PyMeshLab `meshing_decimation_quadric_edge_collapse(targetfacenum, preserveboundary=True,
  optimalplacement=True, preservenormal=True, planarquadric=True)`.

Measure (the one of `meridian_fairing::quality::sampled_distances` with k = 4, which
`QualityReport::measure_with` applies both ways): each surface is sampled at the centroids of
the 16 triangles of every face's regular 4-subdivision, each weighing area/16, and at its
referenced vertices; the point-to-surface distances to the other mesh give an area-weighted
mean and RMS per direction (output to input, input to output), and the symmetric mean is their
average; the Hausdorff distance is the largest distance over every sample both ways. The
vertex-only one-sided mean (output vertices to the input's triangles) is stored too
(`*_vertex_mean_distance`): it is biased towards methods that keep their vertices on the input
(endpoint or midpoint placement), whose faces cut chords through the surface. Angles: the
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


K = 4


def centroid_lattice(k):
    """Barycentric (w_a, w_b) of the centroids of the k^2 triangles of a face's k-subdivision,
    in the order of `centroid_lattice` in meridian-fairing's quality/distance.rs."""
    out = []
    for i in range(k):
        for j in range(k - i):
            out.append(((i + 1 / 3) / k, (j + 1 / 3) / k))
            if i + j + 1 < k:
                out.append(((i + 2 / 3) / k, (j + 2 / 3) / k))
    return out


def sampled_distances(V, F, V0, F0, k=K):
    """(area-weighted mean, area-weighted RMS, max) of the distances from the surface of (V, F)
    to the surface of (V0, F0), as `meridian_fairing::quality::sampled_distances`."""
    lat = centroid_lattice(k)
    a, b, c = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    P = np.concatenate([x * a + y * b + (1 - x - y) * c for x, y in lat] + [referenced(V, F)])
    d = np.sqrt(np.maximum(igl.point_mesh_squared_distance(P, V0, F0)[0], 0.0))
    area = 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1)
    dq = d[: len(lat) * len(F)].reshape(len(lat), len(F))
    w = area / len(lat)
    mean = float((dq * w).sum() / area.sum())
    rms = float(np.sqrt((dq ** 2 * w).sum() / area.sum()))
    return mean, rms, float(d.max())


def surface_distances(V, F, V0, F0):
    """(symmetric mean, symmetric rms, hausdorff, vertex-only one-sided mean) of mesh (V, F)
    against the reference (V0, F0)."""
    m1, r1, x1 = sampled_distances(V, F, V0, F0)
    m2, r2, x2 = sampled_distances(V0, F0, V, F)
    vertex = np.sqrt(np.maximum(igl.point_mesh_squared_distance(referenced(V, F), V0, F0)[0], 0.0))
    return 0.5 * (m1 + m2), float(np.sqrt(0.5 * (r1 ** 2 + r2 ** 2))), max(x1, x2), float(vertex.mean())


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
    # The measure on a pair Meridian rebuilds: the input and its copy scaled by 1.01 about the
    # vertex centroid (checks that both sides measure alike).
    c = V.mean(axis=0)
    mean, _, haus, _ = surface_distances(c + (V - c) * 1.01, F, V, F)
    d.scalar("metric_check_mean_distance", mean, peer="numpy + igl.point_mesh_squared_distance")
    d.scalar("metric_check_hausdorff", haus, peer="numpy + igl.point_mesh_squared_distance")
    for name, run, peer in PEERS:
        try:
            res = run(V, F, n)
        except Exception as e:  # a peer that fails on a mesh is recorded as having no answer
            print(f"    {name} failed: {e}", flush=True)
            res = None
        if res is None:
            if name != "ours":  # no MERIDIAN_BIN: ours is measured by the validation instead
                d.count(f"{name}_faces", None, peer=peer)
            continue
        U, G = res
        mean, rms, haus, vertex_mean = surface_distances(U, G, V, F)
        amin, below = angles(U, G)
        m = "; igl.point_mesh_squared_distance at 16 area-weighted points per face and the vertices, both ways"
        d.count(f"{name}_faces", len(G), peer=peer)
        d.scalar(f"{name}_mean_distance", mean, peer=peer + m)
        d.scalar(f"{name}_rms_distance", rms, peer=peer + m)
        d.scalar(f"{name}_hausdorff", haus, peer=peer + m)
        d.scalar(f"{name}_vertex_mean_distance", vertex_mean,
                 peer=peer + "; igl.point_mesh_squared_distance from the output's vertices")
        d.scalar(f"{name}_min_angle_deg", amin, peer=peer + "; igl.internal_angles")
        d.scalar(f"{name}_share_below_10", below, peer=peer + "; igl.internal_angles")
        print(f"    {name}: {len(G)} F, hausdorff {haus:.3e}, mean {mean:.3e}, min angle {amin:.2f}", flush=True)
    d.close()


def main():
    rc.run("remeshing_dec", decimation, ["libigl", "open3d-cpu", "pymeshlab", "numpy"], only=DEC_MESHES)


if __name__ == "__main__":
    main()
