"""The peer side of `implicit_step_1.3M_faces`: one implicit step (M - lam L) x' = M x on a noised
icosphere of 1,310,720 faces with libigl's cotmatrix/massmatrix (barycentric) and scipy's
`spsolve` (SuperLU, the three columns at once). Prints the median of 3 runs after a warm-up.

Usage: python peer_implicit.py  (needs trimesh, libigl, numpy, scipy)
"""
import time

import igl
import numpy as np
import scipy.sparse as sp
import trimesh
from scipy.sparse.linalg import spsolve

m = trimesh.creation.icosphere(subdivisions=8)
rng = np.random.default_rng(1)
diag = np.linalg.norm(m.bounds[1] - m.bounds[0])
V = np.asarray(m.vertices) + rng.normal(0.0, 0.001 * diag, m.vertices.shape)
F = np.asarray(m.faces, dtype=np.int64)
E = m.edges_unique
lam = np.mean(np.linalg.norm(V[E[:, 0]] - V[E[:, 1]], axis=1)) ** 2


def step():
    L = igl.cotmatrix(V, F)
    M = igl.massmatrix(V, F, igl.MASSMATRIX_TYPE_BARYCENTRIC)
    A = (M - lam * L).tocsc()
    return spsolve(A, M @ V)


def run(f):
    f()
    ts = []
    for _ in range(3):
        t = time.perf_counter()
        f()
        ts.append(time.perf_counter() - t)
    return sorted(ts)[1]


print(f"{len(V)} vertices, {len(F)} faces")
print(f"libigl cotmatrix+massmatrix + scipy spsolve: {run(step):.3f} s (median of 3)")
