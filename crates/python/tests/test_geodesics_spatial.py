"""Geodesics, winding numbers, signed distances and sampling against potpourri3d and libigl
(tolerances of xtask/src/validate/geodesics.rs, inside.rs and spatial.rs)."""

import igl
import numpy as np
import potpourri3d as pp3d
import pytest
import scipy.sparse as sp
import scipy.sparse.linalg as spla

import meridian
from conftest import dev_mesh_path, grid, icosphere, rel, torus

HEAT = 1e-6        # validate/geodesics.rs HEAT (after reproducing potpourri3d's Poisson shift)
EXACT_IGL = 1e-8   # validate/geodesics.rs EXACT_IGL
WINDING = 1e-10    # validate/inside.rs EXACT (absolute)
FAST = 2e-2        # validate/inside.rs FAST (absolute)
DIST = 1e-10       # validate/spatial.rs DIST


def gc_shifted(v, f, d, src):
    """Our heat distances as geometry-central would return them: its Poisson step solves
    (L + 1e-6·I) φ = ∇·X (validate/geodesics.rs explains), then shifts the source to 0."""
    lap = meridian.cotmatrix(v, f)
    phi = spla.spsolve(sp.identity(len(v), format="csc") * 1e-6 - lap, -(lap @ d))
    return phi - phi[src]


@pytest.fixture(params=["sphere", "torus", "spot"])
def closed_mesh(request):
    if request.param == "sphere":
        return icosphere(3)
    if request.param == "torus":
        return torus()
    return meridian.read_triangle_mesh(dev_mesh_path("spot.obj"))


def test_heat_matches_potpourri3d(closed_mesh):
    v, f = closed_mesh
    ours = meridian.HeatMethodDistanceSolver(v, f, boundary="neumann").compute_distance(0)
    theirs = pp3d.MeshHeatMethodDistanceSolver(v, f, use_robust=False).compute_distance(0)
    assert ours.shape == (len(v),) and ours[0] == 0.0
    assert rel(gc_shifted(v, f, ours, 0), theirs) < HEAT
    assert rel(ours, theirs) < 1e-2  # the shift's own effect (validate's raw row)


def test_heat_multisource_is_the_nearest_source():
    v, f = icosphere(3)
    s = meridian.MeshHeatMethodDistanceSolver(v, f)
    both = s.compute_distance([0, 5])
    assert abs(both[0]) < 1e-12 and abs(both[5]) < 1e-12
    assert np.array_equal(both, s.compute_distance_multisource(np.array([0, 5], np.int32)))
    far = np.minimum(s.compute_distance(0), s.compute_distance(5))
    assert np.abs(both - far).max() < 0.05 * far.max()
    assert s.time_step > 0


def test_heat_robust_laplacian_runs():
    v, f = icosphere(2)
    d = meridian.HeatMethodDistanceSolver(v, f, use_robust=True).compute_distance(0)
    assert abs(d.max() - np.pi) < 0.1


def test_exact_geodesic_matches_libigl(closed_mesh):
    v, f = closed_mesh
    empty = np.array([], dtype=np.int64)
    theirs = igl.exact_geodesic(v, f, np.array([0]), empty, np.arange(len(v)), empty)
    assert rel(meridian.exact_geodesic(v, f, np.array([0])), theirs) < EXACT_IGL
    some = np.array([3, 1, 4])
    assert np.array_equal(meridian.exact_geodesic(v, f, [0], vt=some),
                          meridian.exact_geodesic(v, f, [0])[some])


def queries(v, n=2000, seed=7):
    lo, hi = v.min(0), v.max(0)
    pad = 0.1 * (hi - lo)
    return np.random.default_rng(seed).uniform(lo - pad, hi + pad, size=(n, 3))


def test_winding_numbers_match_libigl(closed_mesh):
    v, f = closed_mesh
    q = queries(v)
    exact = igl.winding_number(v, f, q)
    assert np.abs(meridian.winding_number(v, f, q) - exact).max() < WINDING
    assert np.abs(meridian.fast_winding_number(v, f, q) - exact).max() < FAST


def test_winding_number_of_an_open_mesh_is_fractional():
    v, f = grid(4)
    w = meridian.winding_number(v, f, np.array([[0.5, 0.5, 0.01], [0.5, 0.5, -0.01]]))
    assert np.abs(w - igl.winding_number(v, f, np.array([[0.5, 0.5, 0.01], [0.5, 0.5, -0.01]]))).max() < WINDING
    assert abs(abs(w[0]) - 0.5) < 0.05


def test_signed_distance_matches_libigl(closed_mesh):
    v, f = closed_mesh
    q = queries(v)
    s, i, c = meridian.signed_distance(q, v, f)
    rs, ri, rc = igl.signed_distance(q, v, f)[:3]
    assert rel(s, rs) < DIST
    assert np.abs(c - rc).max() < 1e-10 * np.abs(v).max()
    # The closest face may differ where two faces tie (a vertex or edge is closest); their
    # closest points agree, checked above.
    assert i.shape == (len(q),) and i.dtype == np.int64


def test_signed_distance_of_an_open_mesh_uses_the_winding_number():
    v, f = icosphere(3)
    f = f[3:]  # a small hole: not closed, so the sign is the winding number's
    q = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 2.0]])
    s, _, _ = meridian.signed_distance(q, v, f)
    assert s[0] < -0.9 and s[1] > 0.9
    # Magnitude: the exact distance (libigl's point_mesh_squared_distance); sign: libigl's
    # exact winding number. (libigl's signed_distance itself reports 0.9911 here, not the
    # 0.9955 its own point_mesh_squared_distance gives.)
    d2 = igl.point_mesh_squared_distance(q, v, f)[0]
    assert np.allclose(np.abs(s), np.sqrt(d2), rtol=1e-10)
    assert np.array_equal(s < 0, igl.winding_number(v, f, q) > 0.5)


def test_sample_surface_is_on_the_surface_and_deterministic():
    v, f = icosphere(3)
    p, fi = meridian.sample_surface(v, f, 5000, seed=3)
    assert p.shape == (5000, 3) and fi.shape == (5000,) and fi.max() < len(f)
    # On the faces they name: distance to that face's plane is zero.
    a, b, c = v[f[fi, 0]], v[f[fi, 1]], v[f[fi, 2]]
    n = np.cross(b - a, c - a)
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    assert np.abs(np.einsum("ij,ij->i", p - a, n)).max() < 1e-12
    p2, _ = meridian.sample_surface(v, f, 5000, seed=3)
    assert np.array_equal(p, p2)
    # Area-uniform: each octant of the sphere gets about an eighth.
    oct_counts = np.bincount((p > 0) @ [1, 2, 4], minlength=8)
    assert np.all(np.abs(oct_counts / 5000 - 0.125) < 0.03)
    bn, _ = meridian.sample_surface(v, f, 500, blue_noise=True)
    d = np.linalg.norm(bn[:, None] - bn[None], axis=2) + np.eye(500) * 9
    assert d.min() > 0.5 * np.sqrt(4 * np.pi / 500 / np.sqrt(12))  # evenly spread
