"""Operators and curvature against libigl (tolerances of xtask/src/validate/operators.rs)."""

import igl
import numpy as np
import pytest

import meridian
from conftest import grid, icosphere, rel, torus

# xtask/src/validate/operators.rs: MATRIX, PER_VERTEX, PRINCIPAL.
MATRIX = 1e-10
PER_VERTEX = 1e-10
PRINCIPAL = 1e-6


@pytest.fixture(params=["sphere", "torus", "spot", "camelhead"])
def any_mesh(request):
    if request.param == "sphere":
        return icosphere(3)
    if request.param == "torus":
        return torus()
    import conftest

    return meridian.read_triangle_mesh(conftest.dev_mesh_path(
        {"spot": "spot.obj", "camelhead": "camelhead.off"}[request.param]))


def test_cotmatrix_matches_libigl(any_mesh):
    v, f = any_mesh
    ours = meridian.cotmatrix(v, f)
    assert ours.format == "csc" and ours.shape == (len(v), len(v))
    assert rel(ours, igl.cotmatrix(v, f)) < MATRIX


@pytest.mark.parametrize("kind,igl_kind", [
    (None, igl.MASSMATRIX_TYPE_VORONOI),
    ("voronoi", igl.MASSMATRIX_TYPE_VORONOI),
    ("barycentric", igl.MASSMATRIX_TYPE_BARYCENTRIC),
    ("full", igl.MASSMATRIX_TYPE_FULL),
])
def test_massmatrix_matches_libigl(any_mesh, kind, igl_kind):
    v, f = any_mesh
    ours = meridian.massmatrix(v, f) if kind is None else meridian.massmatrix(v, f, type=kind)
    assert rel(ours, igl.massmatrix(v, f, igl_kind)) < MATRIX


def test_massmatrix_accepts_libigl_enum(sphere):
    v, f = sphere
    a = meridian.massmatrix(v, f, type=igl.MASSMATRIX_TYPE_BARYCENTRIC)
    b = meridian.massmatrix(v, f, type="barycentric")
    assert rel(a, b) == 0.0


def test_grad_matches_libigl(any_mesh):
    v, f = any_mesh
    ours = meridian.grad(v, f)
    assert ours.shape == (3 * len(f), len(v))
    assert rel(ours, igl.grad(v, f)) < MATRIX
    # The gradient of a piecewise-linear function lies in each face's plane, and its
    # component along each edge is the function's difference along it.
    g = (ours @ v[:, 0]).reshape(3, -1).T
    e = v[f[:, 1]] - v[f[:, 0]]
    assert np.allclose(np.einsum("ij,ij->i", g, e), e[:, 0], atol=1e-9)


def test_grad_of_a_linear_function_on_a_plane_is_constant():
    v, f = grid(6, 4)
    g = (meridian.grad(v, f) @ (2.0 * v[:, 0] - v[:, 1])).reshape(3, -1).T
    assert np.allclose(g, [2.0, -1.0, 0.0], atol=1e-12)


def test_gaussian_curvature_matches_libigl(any_mesh):
    v, f = any_mesh
    ours = meridian.gaussian_curvature(v, f)
    assert ours.shape == (len(v),) and ours.dtype == np.float64
    assert rel(ours, igl.gaussian_curvature(v, f)) < PER_VERTEX


def test_gauss_bonnet_on_closed_meshes():
    for (v, f), chi in ((icosphere(3), 2), (torus(), 0)):
        assert abs(meridian.gaussian_curvature(v, f).sum() - 2 * np.pi * chi) < 1e-9


def test_principal_curvature_matches_libigl(any_mesh):
    v, f = any_mesh
    pd1, pd2, pv1, pv2 = meridian.principal_curvature(v, f)
    assert pd1.shape == (len(v), 3) and pv1.shape == (len(v),)
    assert np.all(pv1 >= pv2)
    rd1, rd2, rv1, rv2 = igl.principal_curvature(v, f)[:4]
    assert rel(pv1, rv1) < PRINCIPAL
    assert rel(pv2, rv2) < PRINCIPAL


def test_principal_curvature_of_the_unit_sphere():
    v, f = icosphere(4)
    _, _, k1, k2 = meridian.principal_curvature(v, f)
    assert np.all(np.abs(k1 - 1) < 0.05) and np.all(np.abs(k2 - 1) < 0.05)


def test_principal_curvature_radius_option(sphere):
    v, f = sphere
    a = meridian.principal_curvature(v, f, radius=2)
    b = igl.principal_curvature(v, f, radius=2)
    assert rel(a[2], b[2]) < PRINCIPAL
    with pytest.raises(ValueError, match="use_k_ring"):
        meridian.principal_curvature(v, f, use_k_ring=False)
