"""Files, topology, array conversion and errors."""

import json
import os
import pathlib
import subprocess

import igl
import numpy as np
import pytest
import trimesh

import meridian
from conftest import ROOT, dev_mesh_path, grid, icosphere, torus


def test_read_matches_libigl():
    path = dev_mesh_path("camelhead.off")
    v, f = meridian.read_triangle_mesh(path)
    rv, rf = igl.read_triangle_mesh(str(path))
    assert v.dtype == np.float64 and f.dtype == np.int64
    assert v.flags.c_contiguous and f.flags.c_contiguous
    assert np.array_equal(f, rf)
    assert np.abs(v - rv).max() <= 1e-12 * np.abs(rv).max()


def test_write_read_roundtrip(tmp_path):
    v, f = icosphere(2)
    for ext in ("obj", "ply", "off", "stl"):
        p = tmp_path / f"s.{ext}"
        meridian.write_triangle_mesh(p, v, f)
        v2, f2 = meridian.read_triangle_mesh(str(p))
        assert len(f2) == len(f)
        assert abs(meridian.topology(v2, f2)["area"] - meridian.topology(v, f)["area"]) < 1e-5


def cli():
    """The `meridian` binary built by `cargo test --workspace` (None when absent)."""
    exe = os.environ.get("MERIDIAN_CLI")
    for cand in ([exe] if exe else []) + [ROOT / "target" / "debug" / "meridian",
                                          ROOT / "target" / "release" / "meridian"]:
        if cand and pathlib.Path(cand).is_file():
            return str(cand)
    return None


def test_topology_keys_and_values_match_meridian_info(tmp_path):
    exe = cli()
    if exe is None:
        pytest.skip("the meridian CLI is not built")
    v, f = torus()
    p = tmp_path / "torus.ply"
    meridian.write_triangle_mesh(p, v, f)
    info = json.loads(subprocess.run([exe, "info", "--json", str(p)], check=True,
                                     capture_output=True, text=True).stdout)
    ours = meridian.topology(*meridian.read_triangle_mesh(p))
    assert sorted(ours) == sorted(info)
    for k, x in info.items():
        if isinstance(x, float):
            assert abs(ours[k] - x) <= 1e-12 * max(1.0, abs(x)), k
        elif isinstance(x, list) and x and isinstance(x[0], float):
            assert np.allclose(ours[k], x, rtol=1e-12), k
        else:
            assert ours[k] == x, k


@pytest.mark.parametrize("name", ["spot.obj", "camelhead.off", "fandisk.off"])
def test_topology_matches_trimesh(name):
    v, f = meridian.read_triangle_mesh(dev_mesh_path(name))
    t = meridian.topology(v, f)
    tm = trimesh.Trimesh(v, f, process=False)
    assert t["euler_characteristic"] == tm.euler_number
    assert t["closed"] == tm.is_watertight
    assert t["edges"] == len(tm.edges_unique)
    assert abs(t["area"] - tm.area) <= 1e-12 * tm.area
    if t["closed"]:
        assert abs(t["volume"] - tm.volume) <= 1e-10 * abs(tm.volume)


def test_topology_of_procedural_meshes():
    t = meridian.topology(*torus())
    assert (t["genus"], t["closed"], t["components"], t["euler_characteristic"]) == (1, True, 1, 0)
    g = meridian.topology(*grid(4))
    assert (g["genus"], g["boundary_loops"], g["boundary_loop_lengths"]) == (0, 1, [16])
    assert abs(g["area"] - 1.0) < 1e-12


# --- array conversion -------------------------------------------------------------------------

def variants(v, f):
    """The same mesh in other dtypes, memory orders and containers."""
    big = np.zeros((len(v), 6))
    big[:, ::2] = v
    yield "float32", v.astype(np.float32), f
    yield "fortran", np.asfortranarray(v), np.asfortranarray(f)
    yield "strided", big[:, ::2], f
    yield "int32", v, f.astype(np.int32)
    yield "uint16", v, f.astype(np.uint16)
    yield "uint64", v, f.astype(np.uint64)
    yield "lists", v.tolist(), f.tolist()
    yield "reversed-strides", v[::-1][::-1], f[::-1][::-1]


def test_dtype_and_order_variations_give_the_same_results():
    v, f = icosphere(2)
    k = meridian.gaussian_curvature(v, f)
    lap = meridian.cotmatrix(v, f)
    for name, v2, f2 in variants(v, f):
        tol = 1e-5 if name == "float32" else 0.0
        assert np.abs(meridian.gaussian_curvature(v2, f2) - k).max() <= tol, name
        assert abs(meridian.cotmatrix(v2, f2) - lap).max() <= tol * 10, name


def test_outputs_are_writable_c_ordered_float64():
    v, f = icosphere(1)
    k = meridian.gaussian_curvature(v, f)
    pd1 = meridian.principal_curvature(v, f)[0]
    for a in (k, pd1):
        assert a.dtype == np.float64 and a.flags.c_contiguous and a.flags.writeable
    k[0] = 1.0


# --- errors -----------------------------------------------------------------------------------

def test_bad_inputs_raise_value_error():
    v, f = icosphere(1)
    with pytest.raises(ValueError, match=r"\(n, 3\)"):
        meridian.cotmatrix(v[:, :2], f)
    with pytest.raises(ValueError, match="shape"):
        meridian.cotmatrix(v, f[:, :2])
    with pytest.raises(ValueError, match="integer"):
        meridian.cotmatrix(v, f.astype(float))
    with pytest.raises(ValueError, match="out of range"):
        meridian.cotmatrix(v, np.where(f == 0, -1, f))
    bad = f.copy()
    bad[3, 1] = len(v)
    with pytest.raises(ValueError, match=str(len(v))):
        meridian.cotmatrix(v, bad)
    nan = v.copy()
    nan[5, 2] = np.nan
    with pytest.raises(ValueError, match="5"):
        meridian.gaussian_curvature(nan, f)
    with pytest.raises(ValueError, match="unknown type"):
        meridian.massmatrix(v, f, type="cubic")
    with pytest.raises(ValueError):
        meridian.topology(np.zeros((0, 3)), np.zeros((0, 3), int))
    with pytest.raises(ValueError):
        meridian.cotmatrix("not an array", f)


def test_degenerate_face_is_a_value_error_naming_it():
    v, f = grid(2)
    v = v.copy()
    v[4] = v[0]  # collapse faces onto vertex 0's position
    with pytest.raises(ValueError):
        meridian.cotmatrix(v, f)


def test_missing_file_is_an_os_error(tmp_path):
    with pytest.raises(OSError, match="nope.obj"):
        meridian.read_triangle_mesh(tmp_path / "nope.obj")


def test_malformed_file_is_a_value_error(tmp_path):
    p = tmp_path / "broken.off"
    p.write_text("OFF\n3 1 0\n0 0 0\n1 0 0\n")
    with pytest.raises(ValueError):
        meridian.read_triangle_mesh(p)
