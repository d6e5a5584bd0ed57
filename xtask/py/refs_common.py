"""Shared machinery of the reference dumps (imported by every refs_<area>.py).

An area script does, per mesh:

    for mesh in refs_common.meshes(args):          # V, F exported by Meridian itself
        d = refs_common.Dump("core", mesh, args.out)
        d.count("n_faces", len(mesh.F), peer="numpy")
        d.per_element("face_areas", igl.doublearea(mesh.V, mesh.F) / 2, peer="igl.doublearea/2")
        d.sparse("cotmatrix", igl.cotmatrix(mesh.V, mesh.F), peer="igl.cotmatrix")
        d.close()
    refs_common.finish("core", args.out, ["libigl", "trimesh", "numpy"])

Dump decides full vs sampled storage from the mesh size, so the Rust side (xtask/src/validate)
only follows what <mesh>/<area>.json says.
"""

import argparse
import datetime
import importlib.metadata
import json
import os
import platform
import zlib

import numpy as np

# Per-element arrays are stored in full up to this many faces; above, summary statistics plus a
# fixed seeded sample of elements.
FULL_MAX_FACES = 30_000
SAMPLE_SIZE = 2_000
# Sparse matrices are stored in full (COO triplets) up to this many faces; above, a seeded sample
# of rows plus the Frobenius norm and nnz.
SPARSE_FULL_MAX_FACES = 5_000
SPARSE_SAMPLE_ROWS = 200
SEED = 20261212
FORMAT = 1


def parse_args():
    p = argparse.ArgumentParser()
    p.add_argument("--meshes", required=True, help="meshes.json written by `cargo xtask refs`")
    p.add_argument("--out", required=True, help="testdata/reference")
    return p.parse_args()


class Mesh:
    def __init__(self, entry):
        self.name = entry["name"]
        self.source = entry["source"]
        self.file = entry.get("file")
        self.V = np.load(os.path.join(entry["input"], "V.npy"))
        self.F = np.load(os.path.join(entry["input"], "F.npy"))


def meshes(args):
    with open(args.meshes) as f:
        for entry in json.load(f):
            yield Mesh(entry)


def sample_indices(mesh_name, n, k):
    """Sorted, fixed sample of k of n indices, seeded by the mesh name and n."""
    rng = np.random.default_rng([SEED, zlib.crc32(mesh_name.encode()), n])
    return np.sort(rng.choice(n, size=min(k, n), replace=False)).astype(np.int64)


def stats(a):
    a = np.asarray(a, dtype=np.float64).ravel()
    finite = a[np.isfinite(a)]
    if finite.size == 0:
        return {"sum": 0.0, "min": 0.0, "max": 0.0, "mean": 0.0, "l2": 0.0, "nonfinite": int(a.size)}
    return {
        "sum": float(finite.sum()),
        "min": float(finite.min()),
        "max": float(finite.max()),
        "mean": float(finite.mean()),
        "l2": float(np.linalg.norm(finite)),
        "nonfinite": int(a.size - finite.size),
    }


class Dump:
    """Reference quantities of one area on one mesh: <out>/<mesh>/<quantity>.npy + <area>.json."""

    def __init__(self, area, mesh, out):
        self.area = area
        self.mesh = mesh
        self.dir = os.path.join(out, mesh.name)
        os.makedirs(self.dir, exist_ok=True)
        self.full = len(mesh.F) <= FULL_MAX_FACES
        self.sparse_full = len(mesh.F) <= SPARSE_FULL_MAX_FACES
        self.q = {}

    def _save(self, fname, a):
        np.save(os.path.join(self.dir, fname), np.ascontiguousarray(a))
        return fname

    def count(self, name, value, peer):
        """An exact integer (counts, χ, ...). None records that the peer has no answer."""
        self.q[name] = {"kind": "count", "value": None if value is None else int(value), "peer": peer}

    def scalar(self, name, value, peer):
        self.q[name] = {"kind": "scalar", "value": float(value), "peer": peer}

    def small_array(self, name, values, peer):
        """A short array always kept whole in the json (e.g. sorted boundary loop lengths)."""
        self.q[name] = {"kind": "array", "values": [float(v) for v in np.asarray(values).ravel()], "peer": peer}

    def per_element(self, name, values, peer, sampled=False):
        """One row per element (vertex, face, edge, query point...): full or sampled by size
        (always sampled with `sampled=True`, for bulky secondary quantities)."""
        a = np.asarray(values, dtype=np.float64)
        if a.ndim == 1:
            a = a[:, None]
        n = a.shape[0]
        e = {"kind": "per_element", "n": n, "width": a.shape[1], "peer": peer, "stats": stats(a)}
        if self.full and not (sampled and n > SAMPLE_SIZE):
            e["form"] = "full"
            e["file"] = self._save(f"{name}.npy", a)
        else:
            idx = sample_indices(self.mesh.name, n, SAMPLE_SIZE)
            e["form"] = "sampled"
            e["index_file"] = self._save(f"sample_{n}.idx.npy", idx)
            e["file"] = self._save(f"{name}.npy", a[idx])
        self.q[name] = e

    def sparse(self, name, m, peer, full_max_faces=None):
        """A sparse matrix (scipy): COO triplets (nnz×3 f8: row, col, value) in full for small
        meshes; else the triplets of a seeded sample of rows, plus nnz and the Frobenius norm.
        `full_max_faces` lowers the full-storage threshold for a bulky matrix (e.g. 3F × V)."""
        import scipy.sparse as sp

        m = sp.csr_matrix(m)
        m.sum_duplicates()
        e = {
            "kind": "sparse",
            "shape": list(m.shape),
            "nnz": int(m.nnz),
            "frobenius": float(sp.linalg.norm(m)),
            "peer": peer,
        }
        full = self.sparse_full if full_max_faces is None else len(self.mesh.F) <= full_max_faces
        if full:
            rows = np.arange(m.shape[0])
            e["form"] = "full"
        else:
            rows = sample_indices(self.mesh.name, m.shape[0], SPARSE_SAMPLE_ROWS)
            e["form"] = "sampled"
            e["rows"] = [int(r) for r in rows]
        sub = sp.coo_matrix(m[rows])
        trip = np.column_stack([rows[sub.row], sub.col, sub.data]).astype(np.float64)
        e["file"] = self._save(f"{name}.coo.npy", trip)
        self.q[name] = e

    def close(self):
        with open(os.path.join(self.dir, f"{self.area}.json"), "w") as f:
            json.dump(
                {"area": self.area, "mesh": self.mesh.name, "source": self.mesh.source, "quantities": self.q},
                f,
                indent=1,
                sort_keys=True,
            )
            f.write("\n")


def run(area, dump, packages, only=None):
    """The main of a refs_<area>.py script: `dump(mesh, out)` for every selected mesh (those in
    `only`, when given), then the manifest entry naming `packages`."""
    args = parse_args()
    done = []
    for mesh in meshes(args):
        if only is not None and mesh.name not in only:
            continue
        print(f"  {area}: {mesh.name} ({len(mesh.V)} V, {len(mesh.F)} F)", flush=True)
        dump(mesh, args.out)
        done.append(mesh)
    finish(area, args.out, packages, done)


def finish(area, out, packages, meshes_done):
    """Merges this area's section into <out>/manifest.json."""
    path = os.path.join(out, "manifest.json")
    manifest = {}
    if os.path.exists(path):
        with open(path) as f:
            manifest = json.load(f)
    manifest["format"] = FORMAT
    manifest["sampling"] = {
        "full_max_faces": FULL_MAX_FACES,
        "sample_size": SAMPLE_SIZE,
        "sparse_full_max_faces": SPARSE_FULL_MAX_FACES,
        "sparse_sample_rows": SPARSE_SAMPLE_ROWS,
        "seed": SEED,
    }
    manifest.setdefault("areas", {})[area] = {
        "date": datetime.date.today().isoformat(),
        "python": platform.python_version(),
        "packages": {p: importlib.metadata.version(p) for p in packages},
    }
    mm = manifest.setdefault("meshes", {})
    for m in meshes_done:
        full = len(m.F) <= FULL_MAX_FACES
        mm[m.name] = {
            "source": m.source,
            "n_vertices": int(len(m.V)),
            "n_faces": int(len(m.F)),
            "per_element": "full" if full else "sampled",
            "sparse": "full" if len(m.F) <= SPARSE_FULL_MAX_FACES else "sampled",
        }
    with open(path, "w") as f:
        json.dump(manifest, f, indent=1, sort_keys=True)
        f.write("\n")
