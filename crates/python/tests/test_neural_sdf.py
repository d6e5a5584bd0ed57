"""DeepSDF from Python: training samples, a small model trained, saved, loaded, evaluated and
extracted (the full-size run is `meridian sdf` and `cargo xtask validate --area neural-sdf`)."""

import numpy as np
import pytest

import meridian
from conftest import icosphere, torus


def test_sdf_samples_are_signed_and_in_the_cube():
    v, f = icosphere(3)
    p, s = meridian.sdf_samples(v, f, radius=0.1, seed=1)
    assert p.dtype == np.float32 and s.dtype == np.float32 and p.shape == (len(s), 3)
    assert np.abs(p).max() <= 1.0 + 1e-6
    # The unit sphere is scaled to radius 0.9 in the cube: sdf = |p| − 0.9 up to the facets.
    assert np.abs(s - (np.linalg.norm(p, axis=1) - 0.9)).max() < 0.01
    p2, s2 = meridian.sdf_samples(v, f, radius=0.1, seed=1)
    assert np.array_equal(p, p2) and np.array_equal(s, s2)
    with pytest.raises(ValueError, match="radius"):
        meridian.sdf_samples(v, f, radius=-1.0)
    with pytest.raises(ValueError):
        meridian.sdf_samples(v, f, radius=1e-4, max_samples=1000)


@pytest.fixture(scope="module")
def small_model():
    return meridian.SdfModel.train([icosphere(2), torus(24, 12)], epochs=8, latent=4, hidden=24,
                                   layers=4, batch_size=2048, radius=0.1, seed=3)


def test_training_lowers_the_loss(small_model):
    losses = small_model.losses
    assert len(losses) == 8 and losses[-1] < losses[0]
    assert small_model.n_shapes == 2 and small_model.latent_dim == 4


def test_save_load_roundtrip(small_model, tmp_path):
    path = tmp_path / "model.safetensors"
    small_model.save(path)
    again = meridian.SdfModel.load(path)
    q = np.random.default_rng(0).uniform(-1, 1, size=(500, 3))
    for shape in (0, 1):
        assert np.array_equal(again.evaluate(q, shape=shape), small_model.evaluate(q, shape=shape))
    z = small_model.latent(1)
    assert np.array_equal(small_model.evaluate(q, z=z), small_model.evaluate(q, shape=1))


def test_extract_and_bad_codes(small_model):
    # Few epochs: the level set may be rough, but it exists and lies in the cube.
    try:
        v, f = small_model.extract(shape=0, resolution=32)
        assert v.shape[1] == 3 and f.shape[1] == 3 and np.abs(v).max() <= 1.0 + 1e-9
    except RuntimeError as e:  # no surface yet: a numerical outcome, reported as such
        assert "surface" in str(e)
    with pytest.raises(ValueError):
        small_model.evaluate(np.zeros((1, 3)), shape=2)
    with pytest.raises(ValueError, match="latent"):
        small_model.evaluate(np.zeros((1, 3)), z=np.zeros(5))
    with pytest.raises(ValueError):
        small_model.extract(shape=0, resolution=1)


def test_loading_a_missing_or_foreign_file_raises(tmp_path):
    with pytest.raises((OSError, ValueError)):
        meridian.SdfModel.load(tmp_path / "absent.safetensors")
    bad = tmp_path / "bad.safetensors"
    bad.write_bytes(b"not a tensor file")
    with pytest.raises((OSError, ValueError)):
        meridian.SdfModel.load(bad)


@pytest.fixture(scope="module")
def sphere_model():
    # Two spheres of different radius (both genus 0), trained long enough to have surfaces.
    v, f = icosphere(3)
    return meridian.SdfModel.train([(v, f), (0.6 * v, f)], epochs=40, latent=4, hidden=32,
                                   layers=4, batch_size=4096, radius=0.08, seed=1)


def test_interpolate_measures_every_step(sphere_model):
    table, meshes = sphere_model.interpolate(0, 1, steps=5, resolution=32)
    assert [row["t"] for row in table] == [0.0, 0.25, 0.5, 0.75, 1.0]
    assert len(meshes) == 5
    for row, mesh in zip(table, meshes):
        assert set(row) >= {"t", "chi", "genus", "components", "boundary_loops", "faces",
                            "genus_changed"}
        if mesh is None:
            assert row["faces"] == 0 and row["genus"] is None
        else:
            v, f = mesh
            t = meridian.topology(v, f)
            assert row["faces"] == len(f) and row["genus"] == t["genus"]
    assert table[0]["genus"] == 0 and table[-1]["genus"] == 0
    # Codes as arrays give the same table.
    same, _ = sphere_model.interpolate(sphere_model.latent(0), sphere_model.latent(1), steps=5,
                                       resolution=32)
    assert same == table
    with pytest.raises(ValueError, match="steps"):
        sphere_model.interpolate(0, 1, steps=1)


def test_keep_genus_path_between_two_spheres(sphere_model):
    path = sphere_model.keep_genus_path(0, 1, resolution=32, budget=60)
    assert set(path) >= {"found", "reason", "waypoints", "steps", "length", "straight_length",
                         "extractions", "target"}
    assert path["target"]["genus"] == 0
    assert path["waypoints"].shape[1] == 4 and path["waypoints"].dtype == np.float32
    assert path["length"] >= path["straight_length"] - 1e-9
    if path["found"]:
        assert path["reason"] is None
        assert all(s["genus"] == 0 for s in path["steps"])
    else:
        assert path["reason"]


def test_training_needs_an_epoch():
    with pytest.raises(ValueError, match="epoch"):
        meridian.SdfModel.train([icosphere(1)], epochs=0)
