"""The prefactored k-harmonic solver, biharmonic coordinates, cages and skinning against
libigl (same tolerances as `cargo xtask validate`'s deformation area) and their invariants."""

import igl
import numpy as np
import pytest

import meridian
from conftest import grid, icosphere, rel


def cube():
    v = np.array([[x, y, z] for x in (-1.0, 1.0) for y in (-1.0, 1.0) for z in (-1.0, 1.0)])
    f = np.array([[0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
                  [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3]])
    # Outward: flip any face whose normal points inwards.
    c = v[f].mean(1)
    n = np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]])
    f[np.einsum("ij,ij->i", n, c) < 0] = f[np.einsum("ij,ij->i", n, c) < 0][:, ::-1]
    return 2.0 * v, f


@pytest.mark.parametrize("k", [1, 2, 3])
def test_kharmonic_solver_matches_libigl_harmonic(k):
    v, f = icosphere(3)
    b = np.flatnonzero(np.abs(v[:, 2]) > 0.8)
    bc = v[b].copy()
    bc[v[b, 2] > 0, 2] += 0.3
    solver = meridian.KHarmonic(v, f, b, k=k)
    assert solver.k == k
    ours = solver.solve(bc)
    theirs = v + igl.harmonic(v, f, b, bc - v[b], k)
    assert rel(ours, theirs) < 1e-8
    # A further pose reuses the factor and is linear in the handle motion.
    again = solver.solve(v[b])
    assert np.abs(again - v).max() < 1e-10


def test_kharmonic_bad_handles_raise():
    v, f = icosphere(2)
    with pytest.raises(ValueError, match="out of range"):
        meridian.KHarmonic(v, f, [0, len(v)])
    solver = meridian.KHarmonic(v, f, [0, 1, 2])
    with pytest.raises(ValueError):
        solver.solve(np.zeros((2, 3)))


def test_biharmonic_coordinates_match_libigl_on_a_flat_mesh():
    v, f = grid(12)
    c = v.mean(0)
    region = np.argsort(np.linalg.norm(v - c, axis=1), kind="stable")[:7]
    # The midpoints of the four sides (vertex i * 13 + j is at x = i / 12, y = j / 12).
    points = [6, 12 * 13 + 6, 6 * 13, 6 * 13 + 12]
    s = [[int(i) for i in region]] + [[p] for p in points]
    ours = meridian.biharmonic_coordinates(v, f, s, k=2)
    theirs = igl.biharmonic_coordinates(np.ascontiguousarray(v[:, :2]), f, s, 2)
    # Region columns: ours x, y, z, 1; libigl's (2-D input) x, y, 1. Points follow.
    keep = [0, 1, 3] + list(range(4, 4 + len(points)))
    assert ours.shape == (len(v), 4 + len(points))
    assert np.abs(ours[:, keep] - theirs).max() < 1e-8


def test_mean_value_coordinates_reproduce_linear_functions():
    cv, cf = cube()
    p = np.random.default_rng(0).uniform(-1.5, 1.5, size=(200, 3))
    w = meridian.mean_value_coordinates(p, cv, cf)
    assert w.shape == (200, 8)
    assert np.abs(w.sum(1) - 1).max() < 1e-10
    assert np.abs(w @ cv - p).max() < 1e-10
    with pytest.raises(ValueError, match="outside"):
        meridian.mean_value_coordinates(np.array([[5.0, 0, 0]]), cv, cf)
    w_out = meridian.mean_value_coordinates(np.array([[5.0, 0, 0]]), cv, cf, allow_outside=True)
    assert np.abs(w_out @ cv - [5.0, 0, 0]).max() < 1e-9
    with pytest.raises(ValueError, match="hole"):
        meridian.mean_value_coordinates(p, cv, cf[1:])


@pytest.mark.parametrize("method", ["mvc", "harmonic"])
def test_cage_deform_moves_the_points_with_the_cage(method):
    cv, cf = cube()
    p = np.random.default_rng(1).uniform(-1.5, 1.5, size=(100, 3))
    shift = np.array([0.3, -0.2, 0.5])
    u = meridian.cage_deform(p, cv, cf, cv + shift, method=method, resolution=24)
    assert np.abs(u - (p + shift)).max() < 1e-9
    if method == "harmonic":
        w = meridian.harmonic_coordinates(p, cv, cf, resolution=24)
        # Non-negative in the continuum; the grid's cut cells at the cage leave about -2e-4.
        assert np.abs(w.sum(1) - 1).max() < 1e-9 and w.min() > -1e-3
    with pytest.raises(ValueError, match="method"):
        meridian.cage_deform(p, cv, cf, cv, method="green")


def test_bbw_matches_libigl_and_is_a_partition_of_unity():
    v, f = grid(16)
    corners = [0, 16, 16 * 17, 17 * 17 - 1]
    bc = np.eye(4)
    ours = meridian.bbw(v, f, corners, bc)
    theirs = igl.bbw(v, f, np.array(corners), bc)
    assert np.abs(ours - theirs).max() < 1e-4
    w = meridian.bbw(v, f, corners, bc, partition_unity=True)
    assert np.abs(w.sum(1) - 1).max() < 1e-12 and w.min() >= 0 and w.max() <= 1
    with pytest.raises(ValueError, match="bc"):
        meridian.bbw(v, f, corners, np.eye(3))


def test_boundary_conditions_match_libigl():
    v, f = grid(8)
    # A bone along y = 0.5 from x = 0 to x = 1, through grid vertices; a second to the corner.
    c = np.array([[0.0, 0.5, 0.0], [1.0, 0.5, 0.0], [1.0, 1.0, 0.0]])
    be = np.array([[0, 1], [1, 2]])
    b, bc = meridian.boundary_conditions(v, f, c, be)
    tb, tbc = igl.boundary_conditions(v, f, c, np.array([], dtype=np.int64), be)
    assert np.array_equal(np.sort(b), np.sort(tb))
    order, torder = np.argsort(b), np.argsort(tb)
    assert np.abs(bc[order] - tbc[torder]).max() < 1e-12
    with pytest.raises(ValueError, match="bone"):
        meridian.boundary_conditions(v, f, c + [0, 0, 1.0], be)


def test_lbs_matrix_matches_libigl_and_skin_agrees():
    v, f = icosphere(2)
    s = (v[:, 0] - v[:, 0].min()) / np.ptp(v[:, 0])
    w = np.stack([1 - s, s], 1)
    assert rel(meridian.lbs_matrix(v, w), igl.lbs_matrix(v, w)) < 1e-14
    t = np.stack([np.eye(4), np.eye(4)])
    t[1, :3, :3] = [[0, -1, 0], [1, 0, 0], [0, 0, 1]]
    t[1, :3, 3] = [0.1, 0.2, 0.3]
    stacked = np.concatenate([t[i, :3, :].T for i in range(2)])
    assert np.abs(meridian.skin(v, w, t) - igl.lbs_matrix(v, w) @ stacked).max() < 1e-12
    assert np.abs(meridian.skin(v, w, t[:, :3, :]) - meridian.skin(v, w, t)).max() == 0
    # Quaternion rows: a rigid motion of every bone moves the mesh rigidly under DQS too.
    q = np.array([[np.cos(0.3), 0, 0, np.sin(0.3)]] * 2)
    rows = np.concatenate([q, np.tile([0.5, 0, 0], (2, 1))], 1)
    u = meridian.skin(v, w, rows, dqs=True)
    assert np.abs(np.linalg.norm(u - [0.5, 0, 0], axis=1) - 1).max() < 1e-12
    shear = t.copy()
    shear[0, 0, 1] = 0.5
    with pytest.raises(ValueError, match="T\\[0\\]|rigid|bone 0"):
        meridian.skin(v, w, shear, dqs=True)
    with pytest.raises(ValueError, match="shape"):
        meridian.skin(v, w, np.zeros((2, 5)))


def test_read_tgf(tmp_path):
    path = tmp_path / "s.tgf"
    path.write_text("1 0 0 0\n2 0 1 0\n3 0 2 0\n#\n1 2 1 0 0 0\n2 3 1 0 0 0\n#\n")
    c, be = meridian.read_tgf(path)
    assert c.shape == (3, 3) and be.tolist() == [[0, 1], [1, 2]]
    path.write_text("1 0 0\n")
    with pytest.raises(ValueError, match="line 1"):
        meridian.read_tgf(path)
    with pytest.raises(OSError):
        meridian.read_tgf(tmp_path / "missing.tgf")
