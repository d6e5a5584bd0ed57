"""The GIL is released during computations, and every bad input is a Python exception."""

import threading
import time

import numpy as np
import pytest

import meridian
from conftest import icosphere


def test_two_threads_run_rust_calls_at_once():
    """While one thread is inside a long factorisation, another thread's solves run and finish.
    With the GIL held across the Rust call, the second thread could not start until the first
    returned: this checks the order of events, not a speed."""
    v, f = icosphere(6)
    small = icosphere(2)
    started = threading.Event()
    big = []

    def factor():
        started.set()
        big.append(meridian.HeatMethodDistanceSolver(v, f))

    t = threading.Thread(target=factor)
    t.start()
    started.wait()
    time.sleep(0.02)
    solver = meridian.HeatMethodDistanceSolver(*small)
    for s in range(3):
        solver.compute_distance(s)
    still_running = t.is_alive()
    t.join()
    assert still_running and len(big) == 1


def test_gil_is_released_while_computing():
    """A pure-Python thread keeps running while a long Rust call is in progress."""
    v, f = icosphere(6)
    ticks = []
    done = threading.Event()

    def ticker():
        while not done.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    t = threading.Thread(target=ticker)
    t.start()
    time.sleep(0.01)
    before = len(ticks)
    t0 = time.perf_counter()
    meridian.HeatMethodDistanceSolver(v, f)  # factorisation, GIL released
    elapsed = time.perf_counter() - t0
    during = len(ticks) - before
    done.set()
    t.join()
    assert elapsed > 0.02 and during >= 5, (elapsed, during)


@pytest.mark.parametrize("call", [
    lambda v, f: meridian.HeatMethodDistanceSolver(v, f).compute_distance(len(v)),
    lambda v, f: meridian.HeatMethodDistanceSolver(v, f).compute_distance([]),
    lambda v, f: meridian.HeatMethodDistanceSolver(v, f, t_coef=-1.0),
    lambda v, f: meridian.HeatMethodDistanceSolver(v, f, boundary="robin"),
    lambda v, f: meridian.exact_geodesic(v, f, [0], fs=[1]),
    lambda v, f: meridian.winding_number(v, f, np.full((2, 3), np.nan)),
    lambda v, f: meridian.fast_winding_number(v, f, v, expansion_order=3),
    lambda v, f: meridian.sample_surface(v, f, 0, blue_noise=True),
    lambda v, f: meridian.harmonic(v, f, [0, 1], np.zeros((3, 3)), 2),
    lambda v, f: meridian.harmonic(v, f, [0, 1], np.zeros((2, 3)), 7),
    lambda v, f: meridian.lscm(v, f),
    lambda v, f: meridian.tutte(v, f, weights="random"),
    lambda v, f: meridian.fair(v, f, method="magic"),
    lambda v, f: meridian.smooth(v, f, lamb=5.0),
    lambda v, f: meridian.ARAP(v, f, [0], energy="bending"),
    lambda v, f: meridian.ARAP(v, f, [0]).solve(np.zeros((2, 3))),
    lambda v, f: meridian.estimate_normals(v, k=1),
    lambda v, f: meridian.orient_normals(v, v[:3]),
    lambda v, f: meridian.poisson_reconstruction(v, v, depth=0),
    lambda v, f: meridian.decimate(v, f, 0),
    lambda v, f: meridian.fill_holes(v, f, max_edges=2),
    lambda v, f: meridian.icp(v, v, method="ransac"),
])
def test_bad_arguments_raise_value_error(call):
    v, f = icosphere(2)
    with pytest.raises(ValueError):
        call(v, f)


def test_memory_refusals_name_the_python_knob():
    from conftest import icosphere

    v, f = icosphere(1)
    try:
        meridian.set_max_memory(1 << 20)
        assert meridian.max_memory() == (1 << 20, "set")
        with pytest.raises(ValueError, match=r"meridian\.set_max_memory") as e:
            meridian.sample_surface(v, f, 10_000_000)
        assert "--max-memory" not in str(e.value)
    finally:
        meridian.set_max_memory(0)
    assert meridian.max_memory()[1] in ("available", "fallback")
