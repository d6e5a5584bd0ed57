"""Reference dumps of the parameterization area: harmonic and Tutte maps onto the unit circle,
LSCM with two pins (libigl).

Every mesh gets `param_accepted` (1 when the mesh is what Meridian's maps accept: edge-manifold,
consistently oriented, every vertex referenced, every component with a boundary, no boundary
loop touching itself; 0 otherwise). On accepted meshes with one component (libigl's
`boundary_loop` returns one loop) the maps are dumped:

- `harmonic_uv`: igl.harmonic(V, F, bnd, map_vertices_to_circle(V, bnd), 1), bnd =
  igl.boundary_loop(F) (the loop with most vertices);
- `tutte_uv`: the same with the uniform Laplacian (igl.adjacency_matrix minus its row sums,
  which is what libigl's harmonic(F, b, bc, k) builds), solved by igl.min_quad_with_fixed;
- `lscm_uv`: igl.lscm(V, F, [bnd[0], bnd[n/2]], [[0, 0], [1, 0]]) (libigl's tutorial pins),
  with the pins in `lscm_pins` / `lscm_pin_uv`;
- `param_boundary_loop`: libigl's loop, so the Rust side can say when it picked another one;
- `mvc_flipped`: 0, the expectation for mean-value maps (no libigl counterpart);
- `tutte_flipped`: faces of libigl's Tutte map with non-positive signed area once the map is
  oriented like the majority of faces (libigl's circle may run clockwise).

The UVs are always stored whole (up to FULL_MAX_VERTICES vertices): the Rust side measures the
distortion of libigl's maps with Meridian's measures.
"""

import igl
import numpy as np
import scipy.sparse as sp
import scipy.sparse.csgraph as cg

import refs_common as rc
from refs_operators import manifold_oriented

FULL_MAX_VERTICES = 25_000


def accepted(V, F):
    if len(F) == 0 or not manifold_oriented(F):
        return False
    if np.unique(F).size != len(V):
        return False
    he = np.concatenate([F[:, [1, 2]], F[:, [2, 0]], F[:, [0, 1]]])
    und = np.sort(he, axis=1)
    _, inv, counts = np.unique(und, axis=0, return_inverse=True, return_counts=True)
    bnd = he[counts[inv] == 1]
    if len(bnd) == 0:
        return False
    # A boundary vertex with two outgoing boundary half-edges: a loop touches itself there.
    if np.bincount(bnd[:, 0], minlength=len(V)).max() > 1:
        return False
    _, comp = cg.connected_components(igl.adjacency_matrix(F))
    return np.unique(comp[bnd[:, 0]]).size == comp.max() + 1


def signed_areas(UV, F):
    a, b, c = UV[F[:, 0]], UV[F[:, 1]], UV[F[:, 2]]
    return 0.5 * ((b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0]))


def flipped(UV, F):
    s = signed_areas(UV, F)
    if s.sum() < 0:
        s = -s
    return int((s <= 0).sum())


def param(mesh, out):
    V, F = mesh.V, mesh.F.astype(np.int64)
    d = rc.Dump("param", mesh, out)
    ok = accepted(V, F)
    d.count("param_accepted", int(ok), peer="numpy: manifold, oriented, referenced, open, simple loops")
    if ok and cg.connected_components(igl.adjacency_matrix(F))[0] == 1 and len(V) <= FULL_MAX_VERTICES:
        d.full = True
        bnd = igl.boundary_loop(F)
        d.small_array("param_boundary_loop", bnd, peer="igl.boundary_loop")
        bc = igl.map_vertices_to_circle(np.asfortranarray(V), bnd.astype(np.int32))
        H = igl.harmonic(V, F, bnd, bc, 1)
        d.per_element("harmonic_uv", H, peer="igl.harmonic(V, F, boundary_loop, map_vertices_to_circle, 1)")
        A = sp.csc_matrix(igl.adjacency_matrix(F), dtype=np.float64)
        Lu = A - sp.diags(np.asarray(A.sum(axis=1)).ravel())
        empty = sp.csc_matrix((0, len(V)))
        T = igl.min_quad_with_fixed(sp.csc_matrix(-Lu), np.zeros((len(V), 2)), bnd, bc, empty, np.zeros((0, 2)), True)
        T = np.asarray(T)
        d.per_element("tutte_uv", T, peer="igl.min_quad_with_fixed(uniform Laplacian), as igl.harmonic(F, b, bc, 1)")
        d.count("tutte_flipped", flipped(T, F), peer="numpy on the Tutte map of libigl")
        # No libigl counterpart: the expectation (positive weights, convex boundary; Floater 2003).
        d.count("mvc_flipped", 0, peer="expected 0 (Floater 2003)")
        b = np.array([bnd[0], bnd[len(bnd) // 2]], dtype=np.int64)
        bcl = np.array([[0.0, 0.0], [1.0, 0.0]])
        U, _ = igl.lscm(V, F, b, bcl)
        d.small_array("lscm_pins", b, peer="boundary_loop[0], boundary_loop[n/2]")
        d.small_array("lscm_pin_uv", bcl, peer="libigl tutorial pins")
        d.per_element("lscm_uv", U, peer="igl.lscm(V, F, b, bc)")
    d.close()


def main():
    rc.run("param", param, ["libigl", "numpy", "scipy"])


if __name__ == "__main__":
    main()
