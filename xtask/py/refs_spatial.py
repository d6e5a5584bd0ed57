"""Reference dumps of the spatial area: closest points, signed distances, ray hits, marching cubes.

Query points and ray directions are not random draws: both sides make them from a splitmix64
hash of the query index (`queries()` here, `xtask/src/validate/spatial.rs` there), so the Rust
side regenerates them and checks them bit for bit against the stored copy.

Peers: libigl (point_mesh_squared_distance, signed_distance with pseudo-normals), trimesh's
exact ray engine (ray_triangle, float64; not embree, which is float32), scikit-image
(marching_cubes on analytic fields and on one dev mesh's signed-distance grid).
"""

import igl
import numpy as np
import trimesh
from skimage import measure
from trimesh.ray.ray_triangle import RayMeshIntersector

import refs_common as rc

N_QUERIES = 2_000
QUERY_SEED = 20261212
# Marching-cubes fields: (mesh the rows are attached to, field name).
MC_FIELDS = {"icosphere3": "sphere", "torus_48x24": "torus", "spot": "sdf"}
MC_DIMS = 48


def splitmix64(x):
    x = (x + np.uint64(0x9E3779B97F4A7C15)).astype(np.uint64)
    z = x
    z = (z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
    z = (z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
    return z ^ (z >> np.uint64(31))


def unit(stream, n):
    """n×3 numbers in [0, 1): the hash of QUERY_SEED + 3·(stream·n + i) + k, top 53 bits."""
    x = np.uint64(QUERY_SEED) + np.uint64(3) * (np.uint64(stream * n) + np.arange(n, dtype=np.uint64))
    x = x[:, None] + np.arange(3, dtype=np.uint64)[None, :]
    with np.errstate(over="ignore"):
        z = splitmix64(x)
    return (z >> np.uint64(11)).astype(np.float64) * (1.0 / 9007199254740992.0)


def queries(V, n=N_QUERIES):
    """Query points in the bounding box grown by 10% of its largest side, and ray directions
    (unnormalised, in [-1, 1)^3)."""
    lo, hi = V.min(axis=0), V.max(axis=0)
    pad = 0.1 * (hi - lo).max()
    lo, hi = lo - pad, hi + pad
    P = lo + (hi - lo) * unit(0, n)
    D = 2.0 * unit(1, n) - 1.0
    return P, D


def is_closed(F):
    e = np.sort(np.concatenate([F[:, [1, 2]], F[:, [2, 0]], F[:, [0, 1]]]), axis=1)
    _, counts = np.unique(e, axis=0, return_counts=True)
    return bool(np.all(counts == 2))


def rays(d, V, F, P, D):
    t = trimesh.Trimesh(V, F, process=False)
    eng = RayMeshIntersector(t)
    loc, ray, tri = eng.intersects_location(P, D, multiple_hits=False)
    dist = np.full(len(P), np.inf)
    face = np.full(len(P), -1.0)
    dist[ray] = np.linalg.norm(loc - P[ray], axis=1)
    face[ray] = tri
    d.per_element("ray_hit_distance", dist, peer="trimesh ray_triangle.intersects_location (first hit; inf = miss)")
    d.per_element("ray_hit_face", face, peer="trimesh ray_triangle.intersects_location (−1 = miss)")


def mc_grid(mesh_name, V):
    """Grid (origin, spacing, dims) of a marching-cubes field; the same numbers in spatial.rs."""
    if mesh_name == "spot":
        lo, hi = V.min(axis=0), V.max(axis=0)
        pad = 0.05 * (hi - lo).max()
        lo, hi = lo - pad, hi + pad
    else:
        lo, hi = np.full(3, -1.5), np.full(3, 1.5)
    spacing = (hi - lo) / (MC_DIMS - 1)
    return lo, spacing, MC_DIMS


def mc_values(field, V, F):
    """The field on the grid as vol[i, j, k] (x, y, z indices)."""
    lo, s, n = mc_grid(field[0], V)
    i = np.arange(n, dtype=np.float64)
    x, y, z = (lo[a] + i * s[a] for a in range(3))
    X, Y, Z = np.meshgrid(x, y, z, indexing="ij")
    name = field[1]
    if name == "sphere":
        vol = np.sqrt((X - 0.01) ** 2 + (Y - 0.02) ** 2 + (Z - 0.03) ** 2) - 1.0
    elif name == "torus":
        q = np.sqrt(X**2 + Y**2) - 1.0
        vol = np.sqrt(q**2 + Z**2) - 0.35
    else:
        P = np.column_stack([X.ravel(), Y.ravel(), Z.ravel()])
        S, _, _, _ = igl.signed_distance(P, V, F, sign_type=igl.SIGNED_DISTANCE_TYPE_PSEUDONORMAL)
        vol = S.reshape(X.shape)
    return vol, lo, s


def marching(d, mesh):
    field = (mesh.name, MC_FIELDS[mesh.name])
    vol, lo, s = mc_values(field, mesh.V, mesh.F)
    verts, faces, _, _ = measure.marching_cubes(vol, level=0.0, spacing=tuple(s))
    verts = verts + lo
    t = trimesh.Trimesh(verts, faces, process=False)
    tag = f"mc_{field[1]}"
    peer = f"skimage.measure.marching_cubes({MC_DIMS}³ {field[1]} field)"
    d.scalar(f"{tag}_area", t.area, peer=peer + " → trimesh.area")
    a, b, c = verts[faces[:, 0]], verts[faces[:, 1]], verts[faces[:, 2]]
    # skimage's orientation depends on gradient_direction; the enclosed volume is |Σ a·(b×c)/6|.
    vol6 = np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0
    d.scalar(f"{tag}_volume", abs(vol6), peer=peer + " → |Σ a·(b×c)/6|")
    closed = is_closed(faces)
    d.count(f"{tag}_closed", 1 if closed else None, peer=peer + ": closed, edge-manifold (else no claim)")
    if closed:
        E = len(np.unique(np.sort(np.concatenate([faces[:, [1, 2]], faces[:, [2, 0]], faces[:, [0, 1]]]), axis=1), axis=0))
        chi = len(np.unique(faces)) - E + len(faces)
        d.count(f"{tag}_euler_characteristic", chi, peer=peer + ": V − E + F")


def spatial(mesh, out):
    V, F = mesh.V, mesh.F
    d = rc.Dump("spatial", mesh, out)
    P, D = queries(V)
    d.per_element("spatial_queries", P, peer="splitmix64 query points (regenerated by the Rust side)")
    sqrd, I, C = igl.point_mesh_squared_distance(P, V, F)
    d.per_element("closest_sqrd", sqrd, peer="igl.point_mesh_squared_distance")
    d.per_element("closest_points", C, peer="igl.point_mesh_squared_distance (points)")
    d.per_element("closest_faces", I.astype(np.float64), peer="igl.point_mesh_squared_distance (faces)")
    if is_closed(F):
        S, _, _, _ = igl.signed_distance(P, V, F, sign_type=igl.SIGNED_DISTANCE_TYPE_PSEUDONORMAL)
        d.per_element("signed_distance", S, peer="igl.signed_distance(pseudonormal)")
        d.per_element("signed_distance_sign", np.sign(S), peer="sign of igl.signed_distance(pseudonormal)")
    rays(d, V, F, P, D)
    if mesh.name in MC_FIELDS:
        marching(d, mesh)
    d.close()


def main():
    rc.run("spatial", spatial, ["libigl", "trimesh", "numpy", "scikit-image", "rtree"])


if __name__ == "__main__":
    main()
