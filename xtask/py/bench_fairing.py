"""Peer side of the fairing benchmark cases (see bench_core.py for the protocol)."""

import sys

import bench_common as bc


def implicit_igl_spsolve(path):
    """One implicit step (M − λL) x′ = M x, λ = mean edge length², everything after loading timed:
    igl.cotmatrix, igl.massmatrix (Voronoi), scipy's spsolve with the three coordinate columns."""
    import igl
    import numpy as np
    import scipy.sparse as sp
    import scipy.sparse.linalg as sla

    V, F = igl.read_triangle_mesh(path)
    V = np.asarray(V, dtype=np.float64)

    def step():
        L = igl.cotmatrix(V, F)
        M = igl.massmatrix(V, F, igl.MASSMATRIX_TYPE_VORONOI)
        lam = igl.avg_edge_length(V, F) ** 2
        return sla.spsolve(sp.csc_matrix(M - lam * L), M @ V)

    return step


if __name__ == "__main__":
    bc.main(globals(), sys.argv[1:])
