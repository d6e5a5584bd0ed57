"""Reference dumps of the fairing area: one implicit-fairing step and the explicit smoothing
baselines.

Peers:
- implicit step (M - lam L) x' = M x with igl.cotmatrix, igl.massmatrix (barycentric and Voronoi)
  and scipy.sparse.linalg.spsolve, lam = h^2 with h the mean (unique) edge length, dumped as
  `implicit_lambda` so that both sides use the same value;
- trimesh.smoothing.filter_laplacian (explicit, with and without volume_constraint; implicit
  time integration, the uniform backward-Euler step) and filter_taubin, trimesh's defaults.

Preconditions: closed edge-manifold meshes without degenerate faces (trimesh's umbrella counts
only outgoing half-edges at a boundary, so it equals the undirected neighbourhood only on closed
meshes), and only a few of them so that the dumps stay small: FAIRING_MESHES below.
"""

import igl
import numpy as np
import scipy.sparse as sp
import trimesh
from scipy.sparse.linalg import spsolve

import refs_common as rc

FAIRING_MESHES = {"icosphere3", "icosphere4_noisy", "torus_48x24", "spot", "max-noisy"}
# The trimesh filters are dumped on the smaller meshes only (the larger ones carry the step).
SMOOTHING_MAX_FACES = 10_000


def mean_edge_length(V, F):
    e = np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
    e = np.unique(np.sort(e, axis=1), axis=0)
    return float(np.mean(np.linalg.norm(V[e[:, 0]] - V[e[:, 1]], axis=1)))


def fairing(mesh, out):
    V, F = np.asarray(mesh.V, dtype=np.float64), mesh.F.astype(np.int64)
    d = rc.Dump("fairing", mesh, out)
    lam = mean_edge_length(V, F) ** 2
    d.scalar("implicit_lambda", lam, peer="numpy: mean unique edge length squared")
    L = igl.cotmatrix(V, F)
    for kind, t in (("barycentric", igl.MASSMATRIX_TYPE_BARYCENTRIC), ("voronoi", igl.MASSMATRIX_TYPE_VORONOI)):
        M = igl.massmatrix(V, F, t)
        x = spsolve(sp.csc_matrix(M - lam * L), M @ V)
        d.per_element(f"implicit_{kind}", x, peer=f"scipy spsolve(M - lam L, M x), igl.cotmatrix, igl.massmatrix({kind.upper()})")
    if len(F) <= SMOOTHING_MAX_FACES:
        def filtered(f, **kw):
            m = trimesh.Trimesh(V.copy(), F.copy(), process=False)
            f(m, **kw)
            return np.asarray(m.vertices)

        lap = trimesh.smoothing.filter_laplacian
        d.per_element("laplacian_volume", filtered(lap, lamb=0.5, iterations=10, volume_constraint=True),
                      peer="trimesh filter_laplacian(lamb=0.5, iterations=10, volume_constraint=True)")
        d.per_element("laplacian_plain", filtered(lap, lamb=0.5, iterations=10, volume_constraint=False),
                      peer="trimesh filter_laplacian(lamb=0.5, iterations=10, volume_constraint=False)")
        d.per_element("laplacian_implicit", filtered(lap, lamb=0.5, iterations=3, implicit_time_integration=True, volume_constraint=False),
                      peer="trimesh filter_laplacian(lamb=0.5, iterations=3, implicit_time_integration=True)")
        d.per_element("taubin", filtered(trimesh.smoothing.filter_taubin, lamb=0.5, nu=0.5, iterations=10),
                      peer="trimesh filter_taubin(lamb=0.5, nu=0.5, iterations=10)")
    d.close()


def main():
    rc.run("fairing", fairing, ["libigl", "trimesh", "numpy", "scipy"], only=FAIRING_MESHES)


if __name__ == "__main__":
    main()
