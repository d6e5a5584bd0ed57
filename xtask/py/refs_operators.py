"""Reference dumps of the operators area: Laplacians, mass matrices, gradient, curvature, the
fixed-value quadratic solve, the intrinsic Delaunay Laplacian.

Peers: libigl (cotmatrix, massmatrix, grad, gaussian_curvature, principal_curvature,
min_quad_with_fixed) and robust_laplacian (mesh_laplacian with mollify_factor=0).

Preconditions, so that each peer is asked only where its answer is defined:
- cotangent quantities need faces of positive area; faces with 2A <= 1e-12 max|e|^2 (Meridian's
  degenerate test) are counted (`degenerate_faces`) and the cotangent matrix is dumped on the
  other faces (Meridian's `Degenerate::Skip` must agree); grad and the solve are then skipped;
- robust_laplacian builds a tufted cover of any mesh; Meridian's intrinsic Delaunay Laplacian
  is defined on edge-manifold, consistently oriented meshes only (`idt_rejected` says whether
  Meridian must reject the mesh; the matrix is dumped only where it must not).
"""

import igl
import numpy as np
import scipy.sparse as sp

import refs_common as rc

DEGENERATE_RATIO = 1e-12
# The fixed rows of the quadratic problem: every STEP-th vertex (plus unreferenced ones).
MQWF_STEP = 50
# libigl factors the equality-constrained problem densely in the constraint row: small meshes only.
MQWF_MAX_FACES = 10_000
# The gradient (3F × V, 6 entries per row) is kept whole only on the smallest meshes.
GRAD_FULL_MAX_FACES = 2_500


def degenerate_faces(V, F):
    e = [V[F[:, 2]] - V[F[:, 1]], V[F[:, 0]] - V[F[:, 2]], V[F[:, 1]] - V[F[:, 0]]]
    dbl = np.linalg.norm(np.cross(e[1], e[2]), axis=1)
    lmax = np.max(np.stack([np.einsum("ij,ij->i", x, x) for x in e]), axis=0)
    return ~(dbl > DEGENERATE_RATIO * lmax)


def manifold_oriented(F):
    """Every edge has one or two faces, and two faces traverse it in opposite directions."""
    he = np.concatenate([F[:, [1, 2]], F[:, [2, 0]], F[:, [0, 1]]])
    und = np.sort(he, axis=1)
    _, inv, counts = np.unique(und, axis=0, return_inverse=True, return_counts=True)
    if counts.max(initial=0) > 2:
        return False
    # Same-direction duplicates of a directed half-edge mean inconsistent orientation.
    _, dcounts = np.unique(he, axis=0, return_counts=True)
    return dcounts.max(initial=0) <= 1


def operators(mesh, out):
    V, F = mesh.V, mesh.F.astype(np.int64)
    n = len(V)
    d = rc.Dump("operators", mesh, out)
    bad = degenerate_faces(V, F)
    d.count("degenerate_faces", int(bad.sum()), peer="numpy: 2A <= 1e-12 max|e|^2")
    good = F[~bad]
    L = igl.cotmatrix(V, good)
    d.sparse("cotmatrix", L, peer="igl.cotmatrix (non-degenerate faces)")
    M = igl.massmatrix(V, F, igl.MASSMATRIX_TYPE_BARYCENTRIC)
    d.per_element("mass_barycentric", M.diagonal(), peer="igl.massmatrix(BARYCENTRIC).diagonal()")
    if not bad.any():
        Mv = igl.massmatrix(V, F, igl.MASSMATRIX_TYPE_VORONOI)
        d.per_element("mass_voronoi", Mv.diagonal(), peer="igl.massmatrix(VORONOI).diagonal()")
        d.sparse("grad", igl.grad(V, F), peer="igl.grad", full_max_faces=GRAD_FULL_MAX_FACES)
    d.per_element("angle_defect", igl.gaussian_curvature(V, F), peer="igl.gaussian_curvature (2π − Σθ)")

    PD1, PD2, PV1, PV2, badv = igl.principal_curvature(V, F)
    d.per_element("principal_k1", PV1, peer="igl.principal_curvature PV1 (radius 5, k-ring)")
    d.per_element("principal_k2", PV2, peer="igl.principal_curvature PV2 (radius 5, k-ring)")
    d.count("principal_bad_vertices", len(badv), peer="igl.principal_curvature bad_vertices")
    # Directions up to sign: each flipped so that d · g >= 0, g = (1, 2, 3)/√14 (Meridian's
    # validation flips its own the same way and leaves out the vertices where d ⟂ g, nearly).
    g = np.array([1.0, 2.0, 3.0]) / np.sqrt(14.0)

    def canonical(D):
        D = np.asarray(D, dtype=np.float64)
        return D * np.where(D @ g < 0.0, -1.0, 1.0)[:, None]

    d.per_element("principal_d1", canonical(PD1), peer="igl.principal_curvature PD1, sign: d·(1,2,3) ≥ 0", sampled=True)
    d.per_element("principal_d2", canonical(PD2), peer="igl.principal_curvature PD2, sign: d·(1,2,3) ≥ 0", sampled=True)

    if not bad.any() and len(F) <= MQWF_MAX_FACES:
        # min ½xᵀAx + xᵀB, A = M_bary − L (SPD), B = x-coordinates, x fixed to the
        # y-coordinates on every 50th vertex and on unreferenced vertices (zero rows of A).
        used = np.zeros(n, dtype=bool)
        used[F.ravel()] = True
        known = np.union1d(np.arange(0, n, MQWF_STEP), np.flatnonzero(~used)).astype(np.int64)
        A = sp.csc_matrix(M - L)
        B = V[:, 0].copy().reshape(-1, 1)
        Y = V[known, 1].copy().reshape(-1, 1)
        empty = sp.csc_matrix((0, n))
        Z = igl.min_quad_with_fixed(A, B, known, Y, empty, np.zeros((0, 1)), True)
        d.per_element("min_quad_with_fixed", np.asarray(Z).ravel(), peer="igl.min_quad_with_fixed (see refs_operators.py)")
        # The same with one linear equality: Σ_i x_i = n/4.
        Aeq = sp.csc_matrix(np.ones((1, n)))
        Beq = np.array([[0.25 * n]])
        Ze = igl.min_quad_with_fixed(A, B, known, Y, Aeq, Beq, False)
        d.per_element("min_quad_with_fixed_eq", np.asarray(Ze).ravel(), peer="igl.min_quad_with_fixed, Aeq = ones, Beq = n/4")

    ok = manifold_oriented(F)
    d.count("idt_rejected", 0 if ok else 1, peer="numpy: not edge-manifold or not consistently oriented")
    if ok:
        import robust_laplacian

        Lr, Mr = robust_laplacian.mesh_laplacian(np.asarray(V, dtype=np.float64), F, mollify_factor=0.0)
        # robust_laplacian regularises unreferenced vertices (1 on the diagonal, a tiny mass);
        # Meridian, like libigl, gives them a zero row and zero mass: zero them here.
        used = np.zeros(len(V), dtype=bool)
        used[F.ravel()] = True
        keep = sp.diags(used.astype(np.float64))
        Lr = (keep @ Lr @ keep).tocsc()
        Lr.eliminate_zeros()
        Mr = sp.diags(Mr.diagonal() * used)
        d.sparse("robust_laplacian", -Lr, peer="−robust_laplacian.mesh_laplacian(mollify_factor=0), unreferenced vertices zeroed")
        d.per_element("robust_laplacian_mass", Mr.diagonal(), peer="robust_laplacian.mesh_laplacian mass, unreferenced vertices zeroed")
    d.close()


def main():
    rc.run("operators", operators, ["libigl", "robust-laplacian", "numpy", "scipy"])


if __name__ == "__main__":
    main()
