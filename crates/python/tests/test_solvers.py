"""Parameterization, harmonic deformation, ARAP, fairing and registration against libigl and
trimesh (tolerances of xtask/src/validate/param.rs, deformation.rs, fairing.rs and
registration.rs)."""

import igl
import numpy as np
import pytest
import trimesh

import meridian
from conftest import dev_mesh_path, grid, icosphere, rel, torus

UV = 1e-8                 # validate/param.rs UV (absolute)
HARMONIC = [1e-8, 1e-6]   # validate/deformation.rs HARMONIC, k = 1, 2
ARAP_IGL = 1e-4           # validate/deformation.rs ARAP_POSITIONS
EXPLICIT = 1e-12          # validate/fairing.rs EXPLICIT


@pytest.fixture(scope="module")
def camel():
    return meridian.read_triangle_mesh(dev_mesh_path("camelhead.off"))


def ends(v, share=0.04):
    """Handles: the lowest and highest 4% along the longest axis (as validate's cases)."""
    axis = np.argmax(v.max(0) - v.min(0))
    order = np.argsort(v[:, axis])
    k = max(1, int(share * len(v)))
    return np.concatenate([order[:k], order[-k:]]), k


@pytest.mark.parametrize("k", [1, 2])
def test_harmonic_matches_libigl(camel, k):
    v, f = camel
    b, _ = ends(v)
    disp = np.zeros((len(b), 3))
    disp[len(b) // 2:, 2] = 0.1 * (v.max() - v.min())
    ours = meridian.harmonic(v, f, b, disp, k)
    assert rel(ours, igl.harmonic(v, f, b, disp, k)) < HARMONIC[k - 1]
    one = meridian.harmonic(v, f, b, disp[:, 2], k)
    assert one.shape == (len(v),) and np.abs(one - ours[:, 2]).max() < 1e-12


def test_lscm_matches_libigl(camel):
    v, f = camel
    bnd = igl.boundary_loop(f)
    b = np.array([bnd[0], bnd[len(bnd) // 2]])
    bc = np.array([[0.0, 0.0], [1.0, 0.0]])
    theirs = igl.lscm(v, f, b, bc)
    theirs = theirs[0] if isinstance(theirs, tuple) else theirs
    assert np.abs(meridian.lscm(v, f, b, bc) - theirs).max() < UV


def test_tutte_matches_libigl_uniform_harmonic(camel):
    v, f = camel
    bnd = igl.boundary_loop(f)
    circle = igl.map_vertices_to_circle(v, bnd)
    ours = meridian.tutte(v, f)
    # Our loop may start elsewhere on the boundary: compare with libigl from our start vertex.
    start = int(np.argmin(np.linalg.norm(ours[bnd] - [1.0, 0.0], axis=1)))
    bnd = np.roll(bnd, -start)
    circle = igl.map_vertices_to_circle(v, bnd)
    theirs = igl.harmonic(f, bnd, circle, 1) if hasattr(igl, "harmonic_uniform") else None
    if theirs is None:
        # libigl's uniform-Laplacian harmonic map: solve (D − A) uv = 0 with the circle fixed.
        import scipy.sparse as sp
        import scipy.sparse.linalg as spla

        a = igl.adjacency_matrix(f).astype(float)
        lap = sp.diags(np.asarray(a.sum(1)).ravel()) - a
        free = np.setdiff1d(np.arange(len(v)), bnd)
        theirs = np.zeros((len(v), 2))
        theirs[bnd] = circle
        rhs = -lap[free][:, bnd] @ circle
        theirs[free] = np.column_stack([spla.spsolve(lap[free][:, free].tocsc(), rhs[:, j]) for j in range(2)])
    assert np.abs(ours - theirs).max() < 1e-6
    assert np.abs(np.linalg.norm(ours[bnd], axis=1) - 1).max() < 1e-12


def test_spectral_conformal_is_a_flattening(camel):
    v, f = camel
    uv = meridian.spectral_conformal(v, f)
    assert uv.shape == (len(v), 2) and np.isfinite(uv).all()


def test_arap_matches_libigl_after_ten_plain_iterations(camel):
    v, f = camel
    b, k = ends(v)
    targets = v[b].copy()
    targets[k:, 2] += 0.2 * (v.max() - v.min())
    ours = meridian.ARAP(v, f, b, max_iter=10, tolerance=0.0, acceleration=False)
    u, energies = ours.solve(targets, return_energies=True)
    assert len(energies) == 10 and np.all(np.diff(energies) <= 1e-12 * energies[0])
    data = igl.ARAPData()
    data.max_iter = 10
    igl.arap_precomputation(v, f.astype(np.int32), 3, b.astype(np.int32), data)
    theirs = igl.arap_solve(targets, data, v.copy())
    assert rel(u, theirs) < ARAP_IGL
    # The accelerated default ends lower than 10 plain iterations.
    u2, e2 = meridian.ARAP(v, f, b).solve(targets, return_energies=True)
    assert e2[-1] < energies[-1]
    assert np.abs(u2[b] - targets).max() == 0.0
    # L-BFGS also ends below the 10 plain iterations; an unknown mode is refused.
    u3, e3 = meridian.ARAP(v, f, b, acceleration="lbfgs").solve(targets, return_energies=True)
    assert e3[-1] < energies[-1] and np.abs(u3[b] - targets).max() == 0.0
    with pytest.raises(ValueError, match="acceleration"):
        meridian.ARAP(v, f, b, acceleration="newton")


def test_fair_and_smooth():
    v, f = icosphere(3)
    noisy = v + np.random.default_rng(1).normal(scale=0.01, size=v.shape)
    for method in ("taubin", "energy", "implicit", "laplacian"):
        out = meridian.fair(noisy, f, method=method)
        r = np.linalg.norm(out, axis=1)
        assert out.shape == v.shape and r.std() < np.linalg.norm(noisy, axis=1).std(), method


def test_smooth_matches_trimesh_without_volume_constraint():
    v, f = torus()
    noisy = v + np.random.default_rng(2).normal(scale=0.01, size=v.shape)
    ours = meridian.smooth(noisy, f, lamb=0.5, iterations=5, volume_constraint=False)
    tm = trimesh.Trimesh(noisy.copy(), f, process=False)
    trimesh.smoothing.filter_laplacian(tm, lamb=0.5, iterations=5, volume_constraint=False,
                                       implicit_time_integration=False)
    assert rel(ours, tm.vertices) < EXPLICIT


def rotation(axis, angle):
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * k @ k


@pytest.mark.parametrize("method", ["point", "plane"])
def test_icp_recovers_a_motion(method):
    v, f = meridian.read_triangle_mesh(dev_mesh_path("spot.obj"))
    r = rotation([1, 2, 3], np.radians(10))
    t = np.array([0.02, -0.01, 0.03])
    moved = v @ r.T + t
    m, out, cost = meridian.icp(moved, v, method=method, b_faces=f if method == "plane" else None)
    assert m.shape == (4, 4) and np.allclose(m[3], [0, 0, 0, 1])
    assert np.abs(m[:3, :3] - r.T).max() < 1e-4
    assert np.abs(out - v).max() < 1e-4 and cost < 1e-4


def test_icp_initial_guess_and_bad_initial():
    v, _ = icosphere(2)
    v = v * [1.0, 0.8, 0.6]
    init = np.eye(4)
    init[:3, 3] = [0.01, 0, 0]
    m, _, _ = meridian.icp(v + [0.01, 0, 0], v, initial=init)
    assert np.abs(m[:3, 3] + [0.01, 0, 0]).max() < 1e-6
    with pytest.raises(ValueError, match="rigid"):
        meridian.icp(v, v, initial=np.diag([2.0, 1, 1, 1]))
