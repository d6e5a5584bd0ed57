"""Peer side of the deformation benchmark cases (see bench_core.py for the protocol).

The cap is camelhead.off subdivided once with igl.upsample (90,816 faces), untimed, as
Meridian's side does with its own midpoint subdivision. The handles follow refs_deformation.py
(the lowest and highest 4% along the longest axis, the high end turned 0.5 rad), untimed. Timed:
libigl from V, F to the deformed positions.
"""

import sys

import numpy as np

import bench_common as bc
from bench_param import _cap
from refs_deformation import handles_and_targets


def biharmonic_igl(path):
    import igl

    V, F = _cap(path)
    b, targets = handles_and_targets(V)
    disp = targets - V[b]

    def run():
        return V + igl.harmonic(V, F, b, disp, 2)

    return run


def arap_igl(path):
    import igl

    V, F = _cap(path)
    b, targets = handles_and_targets(V)
    F32, b32 = F.astype(np.int32), b.astype(np.int32)

    def run():
        data = igl.ARAPData()
        data.max_iter = 10
        igl.arap_precomputation(V, F32, 3, b32, data)
        return igl.arap_solve(targets, data, V.copy())

    return run


CASES = {"biharmonic_igl": biharmonic_igl, "arap_igl": arap_igl}

if __name__ == "__main__":
    bc.main(CASES, sys.argv[1:])
