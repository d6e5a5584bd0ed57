"""Peer side of the parameterization benchmark cases (see bench_core.py for the protocol).

The cap is the input file (camelhead.off) subdivided once with igl.upsample (midpoint 4-split,
90,816 faces), untimed, as Meridian's side does with its own midpoint subdivision. Timed: the
map from V, F, as in libigl's tutorials 501 (harmonic) and 502 (LSCM).
"""

import sys

import numpy as np

import bench_common as bc


def _cap(path):
    import igl

    V, F = igl.read_triangle_mesh(path)
    V, F = igl.upsample(V, F.astype(np.int64))
    return np.ascontiguousarray(V, dtype=np.float64), np.ascontiguousarray(F, dtype=np.int64)


def harmonic_igl(path):
    import igl

    V, F = _cap(path)

    def run():
        bnd = igl.boundary_loop(F)
        bc_ = igl.map_vertices_to_circle(np.asfortranarray(V), bnd.astype(np.int32))
        return igl.harmonic(V, F, bnd, bc_, 1)

    return run


def lscm_igl(path):
    import igl

    V, F = _cap(path)

    def run():
        bnd = igl.boundary_loop(F)
        b = np.array([bnd[0], bnd[len(bnd) // 2]], dtype=np.int64)
        return igl.lscm(V, F, b, np.array([[0.0, 0.0], [1.0, 0.0]]))

    return run


CASES = {"harmonic_igl": harmonic_igl, "lscm_igl": lscm_igl}

if __name__ == "__main__":
    bc.main(CASES, sys.argv[1:])
