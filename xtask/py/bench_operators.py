"""Peer side of the operators benchmark cases (see bench_core.py for the protocol)."""

import sys

import bench_common as bc


def _mesh(path):
    import igl

    V, F = igl.read_triangle_mesh(path)
    return V, F


def _heat_system(V, F):
    """A = M − tL (Voronoi mass, libigl-sign L, t = mean edge length²), b = M·1_{first}."""
    import igl
    import numpy as np
    import scipy.sparse as sp

    L = igl.cotmatrix(V, F)
    M = igl.massmatrix(V, F, igl.MASSMATRIX_TYPE_VORONOI)
    t = igl.avg_edge_length(V, F) ** 2
    A = sp.csc_matrix(M - t * L)
    b = np.zeros(len(V))
    b[0] = 1.0
    return A, b


def cotan_mass_igl(path):
    import igl

    V, F = _mesh(path)
    return lambda: (igl.cotmatrix(V, F), igl.massmatrix(V, F, igl.MASSMATRIX_TYPE_VORONOI))


def intrinsic_robust(path):
    import robust_laplacian

    V, F = _mesh(path)
    return lambda: robust_laplacian.mesh_laplacian(V, F, mollify_factor=0.0)


def heat_spsolve(path):
    import scipy.sparse.linalg as sla

    A, b = _heat_system(*_mesh(path))
    return lambda: sla.spsolve(A, b)


def heat_igl(path):
    import igl
    import numpy as np
    import scipy.sparse as sp

    A, b = _heat_system(*_mesh(path))
    n = A.shape[0]
    known = np.zeros(0, dtype=np.int64)
    empty = sp.csc_matrix((0, n))
    B = -b.reshape(-1, 1)  # min ½xᵀAx − xᵀb  ⇔  A x = b
    return lambda: igl.min_quad_with_fixed(A, B, known, np.zeros((0, 1)), empty, np.zeros((0, 1)), True)


if __name__ == "__main__":
    bc.main(globals(), sys.argv[1:])
