"""Meridian through its Python module (the release wheel in target/python-venv): the same work
as the Rust side of each case, so `docs/benchmarks.md` shows what the binding adds (see
xtask/src/bench/python.rs). Inputs are made as the other peers make them (the cap by
igl.upsample, the handles by refs_deformation.handles_and_targets), untimed; arrays are read
with meridian.read_triangle_mesh. Timed: the meridian calls, with their array conversions.
"""

import sys

import numpy as np

import bench_common as bc
import meridian


def _mesh(path):
    return meridian.read_triangle_mesh(path)


def _cap(path):
    from bench_param import _cap as cap

    return cap(path)


def load(path):
    return lambda: meridian.read_triangle_mesh(path)


def cotan_mass(path):
    V, F = _mesh(path)
    return lambda: (meridian.cotmatrix(V, F), meridian.massmatrix(V, F, type="voronoi"))


def heat_precompute(path):
    V, F = _mesh(path)
    return lambda: meridian.HeatMethodDistanceSolver(V, F)


def heat_solve(path):
    solver = meridian.HeatMethodDistanceSolver(*_mesh(path))
    return lambda: solver.compute_distance(0)


def harmonic_cap(path):
    V, F = _cap(path)
    return lambda: meridian.tutte(V, F, weights="cotangent")


def lscm_cap(path):
    import igl

    V, F = _cap(path)
    # The pins of the Rust side (the boundary loop's first vertex and the one half-way round),
    # found untimed here: the loop search is not what the binding is measured on.
    bnd = igl.boundary_loop(F)
    b = np.array([bnd[0], bnd[len(bnd) // 2]], dtype=np.int64)
    bc_ = np.array([[0.0, 0.0], [1.0, 0.0]])
    return lambda: meridian.lscm(V, F, b, bc_)


def biharmonic_cap(path):
    from refs_deformation import handles_and_targets

    V, F = _cap(path)
    b, targets = handles_and_targets(V)
    disp = targets - V[b]
    return lambda: V + meridian.harmonic(V, F, b, disp, 2)


def arap_cap(path):
    from refs_deformation import handles_and_targets

    V, F = _cap(path)
    b, targets = handles_and_targets(V)

    def run():
        arap = meridian.ARAP(V, F, b, max_iter=10, tolerance=0.0, acceleration=False)
        return arap.solve(targets)

    return run


def grid_1k():
    """The 25 × 20 grid of xtask/src/bench/python.rs::grid_1k (same vertex and face order)."""
    nx, ny = 25, 20
    j, i = np.meshgrid(np.arange(ny + 1), np.arange(nx + 1), indexing="ij")
    V = np.stack([i.ravel(), j.ravel(), np.zeros(i.size)], 1).astype(np.float64)
    jj, ii = np.meshgrid(np.arange(ny), np.arange(nx), indexing="ij")
    a = (jj * (nx + 1) + ii).ravel()
    b, c, d = a + 1, a + nx + 2, a + nx + 1
    F = np.stack([np.stack([a, b, c], 1), np.stack([a, c, d], 1)], 1).reshape(-1, 3)
    return V, F.astype(np.int64)


CALLS = 200  # calls per timed run of call_1k (xtask/src/bench/python.rs::CALLS)


def call_1k(_path):
    """CALLS calls on one thread: the binding's fixed cost shows as (this − ours) / CALLS, free
    of the thread wake-ups that dominate one small call on a loaded machine."""
    import os

    # Read by rayon when its pool starts, at the first call below (this process runs one case).
    os.environ["RAYON_NUM_THREADS"] = "1"
    V, F = grid_1k()

    def run():
        for _ in range(CALLS):
            meridian.gaussian_curvature(V, F)

    return run


CASES = {
    "load": load,
    "cotan_mass": cotan_mass,
    "heat_precompute": heat_precompute,
    "heat_solve": heat_solve,
    "harmonic_cap": harmonic_cap,
    "lscm_cap": lscm_cap,
    "biharmonic_cap": biharmonic_cap,
    "arap_cap": arap_cap,
    "call_1k": call_1k,
}

if __name__ == "__main__":
    bc.main(CASES, sys.argv[1:])
