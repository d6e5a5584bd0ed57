"""Peer side of the geodesics benchmark cases (see bench_core.py for the protocol).

Heat method: potpourri3d.MeshHeatMethodDistanceSolver(t_coef=1, use_robust=False) and libigl
heat_geodesics_precompute(V, F, data) (its default t = mean edge length²) / heat_geodesics_solve,
source vertex 0; neither has a multi-column solve, so the 100-source case is 100 solves (the
evenly spaced vertices i·n/100 of bench/geodesics.rs). Exact: pygeodesic's
PyGeodesicAlgorithmExact, built in the untimed setup (as our ExactGeodesics::new), from vertex 0
of the icosphere(6) that Meridian's side wrote to target/bench-input/icosphere6.off.

Precomputes on meshes above HEAVY_FACES take minutes each (simplicial factorisations): they are
timed once, without the warm-up run, whatever --runs says (the record's `times` then holds one
value).
"""

import json
import os
import resource
import sys
import time

import numpy as np

N_SOURCES = 100
HEAVY_FACES = 500_000
ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))


def _mesh(path):
    import igl

    V, F = igl.read_triangle_mesh(path)
    return np.ascontiguousarray(V, dtype=np.float64), np.ascontiguousarray(F, dtype=np.int64)


def _single_if_heavy(run, F):
    run.single = len(F) > HEAVY_FACES
    return run


def heat_precompute_pp3d(path):
    import potpourri3d as pp3d

    V, F = _mesh(path)
    return _single_if_heavy(lambda: pp3d.MeshHeatMethodDistanceSolver(V, F, t_coef=1.0, use_robust=False), F)


def _igl_data(V, F):
    import igl

    data = igl.HeatGeodesicsData()
    igl.heat_geodesics_precompute(V, F, data)
    return data


def heat_precompute_igl(path):
    V, F = _mesh(path)
    return _single_if_heavy(lambda: _igl_data(V, F), F)


def heat_solve_pp3d(path):
    import potpourri3d as pp3d

    V, F = _mesh(path)
    solver = pp3d.MeshHeatMethodDistanceSolver(V, F, t_coef=1.0, use_robust=False)
    return lambda: solver.compute_distance(0)


def heat_solve_igl(path):
    import igl

    V, F = _mesh(path)
    data = _igl_data(V, F)
    src = np.array([0], dtype=np.int64)
    return lambda: igl.heat_geodesics_solve(data, src)


def _sources(n):
    return [i * n // N_SOURCES for i in range(N_SOURCES)]


def heat_100_pp3d(path):
    import potpourri3d as pp3d

    V, F = _mesh(path)
    solver = pp3d.MeshHeatMethodDistanceSolver(V, F, t_coef=1.0, use_robust=False)
    src = _sources(len(V))
    return lambda: [solver.compute_distance(s) for s in src]


def heat_100_igl(path):
    import igl

    V, F = _mesh(path)
    data = _igl_data(V, F)
    src = [np.array([s], dtype=np.int64) for s in _sources(len(V))]
    return lambda: [igl.heat_geodesics_solve(data, s) for s in src]


def exact_pygeodesic(_path):
    import pygeodesic.geodesic as geodesic

    V, F = _mesh(os.path.join(ROOT, "target", "bench-input", "icosphere6.off"))
    alg = geodesic.PyGeodesicAlgorithmExact(V, F.astype(np.int32))
    src = np.array([0], dtype=np.int32)
    return lambda: alg.geodesicDistances(src, None)


def main(argv):
    name, path, runs = argv[0], argv[1], int(argv[2])
    timed = globals()[name](path)
    if getattr(timed, "single", False):
        runs = 1
    else:
        timed()  # warm-up
    times = []
    for _ in range(runs):
        t0 = time.perf_counter()
        timed()
        times.append(time.perf_counter() - t0)
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    print(json.dumps({"times": times, "peak_rss_kib": peak}))


if __name__ == "__main__":
    main(sys.argv[1:])
