"""Normals, Poisson reconstruction, decimation, remeshing and hole filling: invariants, and
libigl's decimate at the same face count."""

import igl
import numpy as np
import pytest

import meridian
from conftest import dev_mesh_path, grid, icosphere


def test_normals_of_a_sphere_point_outwards_after_orientation():
    v, _ = icosphere(3)
    n = meridian.estimate_normals(v, k=10)
    assert n.shape == v.shape and np.allclose(np.linalg.norm(n, axis=1), 1)
    scrambled = n * np.where(np.arange(len(n)) % 3 == 0, -1.0, 1.0)[:, None]
    oriented, flipped = meridian.orient_normals(v, scrambled, k=10)
    assert np.all(np.einsum("ij,ij->i", oriented, v) > 0.9)
    assert flipped == np.count_nonzero(np.arange(len(n)) % 3 == 0)


def test_poisson_reconstructs_a_closed_sphere():
    v, f = icosphere(4)
    p, _ = meridian.sample_surface(v, f, 20000, seed=1)
    n = p / np.linalg.norm(p, axis=1, keepdims=True)
    rv, rf, density = meridian.poisson_reconstruction(p, n, depth=6)
    t = meridian.topology(rv, rf)
    assert t["closed"] and t["genus"] == 0 and t["components"] == 1
    assert np.abs(np.linalg.norm(rv, axis=1) - 1).max() < 0.05
    assert density.shape == (len(rv),) and (density > 0).all()


def test_poisson_lowers_the_depth_under_a_memory_bound():
    v, f = icosphere(3)
    p, _ = meridian.sample_surface(v, f, 5000, seed=1)
    n = p / np.linalg.norm(p, axis=1, keepdims=True)
    with pytest.warns(UserWarning, match="depth"):
        meridian.poisson_reconstruction(p, n, depth=10, max_memory=40_000_000)


@pytest.mark.parametrize("name", ["spot.obj", "camelhead.off"])
def test_decimate_reaches_the_target_and_stays_manifold(name):
    v, f = meridian.read_triangle_mesh(dev_mesh_path(name))
    target = len(f) // 4
    u, g = meridian.decimate(v, f, target)
    assert len(g) <= target and len(g) >= target - 2
    t = meridian.topology(u, g)
    t0 = meridian.topology(v, f)
    assert t["edge_manifold"] and t["consistently_oriented"]
    assert t["euler_characteristic"] == t0["euler_characteristic"]
    # As close to the input as libigl's decimate at the same count (mean distance of the
    # input's vertices to each result), within 50%.
    iu, ig = igl.decimate(v, f.astype(np.int32), target)[:2]
    iu, ig = np.ascontiguousarray(iu), np.ascontiguousarray(ig, dtype=np.int64)
    ours = np.abs(igl.signed_distance(v, u, g)[0]).mean() if t["closed"] else None
    if ours is not None:
        theirs = np.abs(igl.signed_distance(v, iu, ig)[0]).mean()
        assert ours <= 1.5 * theirs


def test_remesh_to_a_face_count():
    v, f = icosphere(4)
    u, g = meridian.remesh(v, f, faces=1000)
    assert 700 < len(g) < 1400
    assert meridian.topology(u, g)["closed"]
    assert np.abs(np.linalg.norm(u, axis=1) - 1).max() < 0.01
    with pytest.raises(ValueError, match="exactly one"):
        meridian.remesh(v, f)
    with pytest.raises(ValueError):
        meridian.remesh(v, f, edge_length=0.0)


def test_fill_holes_closes_a_punched_sphere():
    v, f = icosphere(3)
    keep = np.ones(len(f), bool)
    keep[:3] = False
    u, g, filled = meridian.fill_holes(v, f[keep])
    assert filled >= 1 and meridian.topology(u, g)["closed"]
    # A loop longer than max_edges stays open.
    gv, gf = grid(6)
    _, g2, n2 = meridian.fill_holes(gv, gf, max_edges=10)
    assert n2 == 0 and len(g2) == len(gf)


def test_trim_by_density_opens_the_sparse_side():
    v, f = icosphere(3)
    density = np.where(v[:, 2] > 0.5, 0.1, 1.0)
    tv, tf, td = meridian.trim_by_density(v, f, density, quantile=0.3, island_fraction=0.0)
    assert len(tf) < len(f) and len(td) == len(tv)
    assert meridian.topology(tv, tf)["boundary_loops"] == 1
    assert td.min() == 1.0 and np.all(tv[:, 2] <= 0.5 + 1e-9)
    kv, kf, _ = meridian.trim_by_density(v, f, density, quantile=0.0, island_fraction=0.0)
    assert len(kf) == len(f) and len(kv) == len(v)
    with pytest.raises(ValueError, match="quantile"):
        meridian.trim_by_density(v, f, density, quantile=2.0)
    with pytest.raises(ValueError, match="densit"):
        meridian.trim_by_density(v, f, density[1:])


def test_progressive_mesh_levels_and_file_roundtrip(tmp_path):
    v, f = icosphere(4)
    pm = meridian.ProgressiveMesh(v, f, base_faces=200)
    assert pm.n_base_faces <= 200 and pm.n_full_faces == len(f) and pm.n_splits > 0
    fv, ff = pm.mesh_at(len(f))
    assert len(ff) == len(f) and meridian.topology(fv, ff)["genus"] == 0
    mv, mf = pm.mesh_at(1000)
    assert 990 <= len(mf) <= 1000
    path = tmp_path / "sphere.pm"
    pm.save(path)
    again = meridian.ProgressiveMesh.load(path)
    av, af = again.mesh_at(1000)
    assert np.array_equal(av, mv) and np.array_equal(af, mf)
    with pytest.raises(ValueError, match="faces"):
        pm.mesh_at(10)
    path.write_bytes(path.read_bytes()[:40])
    with pytest.raises(ValueError):
        meridian.ProgressiveMesh.load(path)
