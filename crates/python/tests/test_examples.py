"""The examples, end to end: getting_started.py, and batch_dask.py over dev meshes with two
local Dask workers (a broken file among them is a failed row, not a failed batch)."""

import csv
import pathlib
import shutil
import subprocess
import sys

import pytest

from conftest import data_dir

EXAMPLES = pathlib.Path(__file__).resolve().parents[1] / "examples"


def test_getting_started_runs():
    out = subprocess.run([sys.executable, str(EXAMPLES / "getting_started.py")], check=True,
                         capture_output=True, text=True, timeout=120).stdout
    assert "genus 0" in out and "ValueError" in out


def test_batch_dask_two_local_workers(tmp_path):
    meshes = data_dir()
    if meshes is None:
        pytest.skip("dev meshes absent (set MERIDIAN_DATA)")
    folder = tmp_path / "meshes"
    folder.mkdir()
    for name in ("spot.obj", "fandisk.off", "torus.obj"):
        shutil.copy(meshes / name, folder / name)
    (folder / "broken.off").write_text("OFF\n3 1 0\n0 0 0\n")
    out = tmp_path / "table.csv"
    sdf = tmp_path / "sdf"
    run = subprocess.run([sys.executable, str(EXAMPLES / "batch_dask.py"), str(folder),
                          "--workers", "2", "--out", str(out), "--sdf-dir", str(sdf),
                          "--sdf-radius", "0.05"],
                         capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stderr
    rows = {r["file"]: r for r in csv.DictReader(out.open())}
    assert sorted(rows) == ["broken.off", "fandisk.off", "spot.obj", "torus.obj"]
    assert rows["broken.off"]["error"].startswith("ValueError")
    assert rows["torus.obj"]["genus"] == "1" and rows["spot.obj"]["genus"] == "0"
    for name in ("spot.obj", "fandisk.off", "torus.obj"):
        r = rows[name]
        assert r["error"] == ""
        assert abs(float(r["total_gaussian_curvature"]) - 2 * 3.141592653589793 *
                   (2 - 2 * int(r["genus"]))) < 1e-6
        assert float(r["geodesic_max"]) > 0 and int(r["sdf_samples"]) > 0
        assert (sdf / (pathlib.Path(name).stem + ".npz")).is_file()
    assert "3 of 4 meshes processed, 1 failed" in run.stderr
