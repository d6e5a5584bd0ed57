"""Shared fixtures of the pytest suite of `meridian` (the Python bindings).

Dev meshes are read from $MERIDIAN_DATA or ../shared/meshes beside the repository (tests
that need them skip cleanly when absent); procedural meshes are built here with NumPy.
"""

import os
import pathlib

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]


def data_dir():
    """The dev mesh folder, or None."""
    for cand in (os.environ.get("MERIDIAN_DATA"), ROOT.parent / "shared" / "meshes",
                 ROOT.parent.parent / "shared" / "meshes"):
        if cand and pathlib.Path(cand, "spot.obj").is_file():
            return pathlib.Path(cand)
    return None


def dev_mesh_path(name):
    d = data_dir()
    if d is None:
        pytest.skip("dev meshes absent (set MERIDIAN_DATA)")
    return d / name


def icosphere(level):
    """Unit icosphere by midpoint subdivision of the icosahedron (closed, genus 0)."""
    t = (1.0 + 5.0 ** 0.5) / 2.0
    v = [[-1, t, 0], [1, t, 0], [-1, -t, 0], [1, -t, 0], [0, -1, t], [0, 1, t],
         [0, -1, -t], [0, 1, -t], [t, 0, -1], [t, 0, 1], [-t, 0, -1], [-t, 0, 1]]
    f = [[0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11], [1, 5, 9], [5, 11, 4],
         [11, 10, 2], [10, 7, 6], [7, 1, 8], [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8],
         [3, 8, 9], [4, 9, 5], [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1]]
    verts = [np.array(p, float) / np.linalg.norm(p) for p in v]
    faces = f
    for _ in range(level):
        cache = {}

        def mid(a, b):
            key = (min(a, b), max(a, b))
            if key not in cache:
                m = verts[a] + verts[b]
                verts.append(m / np.linalg.norm(m))
                cache[key] = len(verts) - 1
            return cache[key]

        nf = []
        for a, b, c in faces:
            ab, bc, ca = mid(a, b), mid(b, c), mid(c, a)
            nf += [[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]
        faces = nf
    return np.array(verts), np.array(faces, dtype=np.int64)


def grid(n, m=None, size=1.0):
    """A flat (n+1)×(m+1) grid of the square [0, size]², triangulated (a disk)."""
    m = n if m is None else m
    xs, ys = np.meshgrid(np.linspace(0, size, n + 1), np.linspace(0, size, m + 1), indexing="ij")
    v = np.stack([xs.ravel(), ys.ravel(), np.zeros(xs.size)], axis=1)
    idx = np.arange((n + 1) * (m + 1)).reshape(n + 1, m + 1)
    a, b, c, d = idx[:-1, :-1].ravel(), idx[1:, :-1].ravel(), idx[1:, 1:].ravel(), idx[:-1, 1:].ravel()
    f = np.concatenate([np.stack([a, b, c], 1), np.stack([a, c, d], 1)])
    return v, f.astype(np.int64)


def torus(n=48, m=24, r_major=1.0, r_minor=0.35):
    """A closed genus-1 torus."""
    u, w = np.meshgrid(np.arange(n) * 2 * np.pi / n, np.arange(m) * 2 * np.pi / m, indexing="ij")
    x = (r_major + r_minor * np.cos(w)) * np.cos(u)
    y = (r_major + r_minor * np.cos(w)) * np.sin(u)
    z = r_minor * np.sin(w)
    v = np.stack([x.ravel(), y.ravel(), z.ravel()], 1)
    i, j = np.meshgrid(np.arange(n), np.arange(m), indexing="ij")
    a = i * m + j
    b = ((i + 1) % n) * m + j
    c = ((i + 1) % n) * m + (j + 1) % m
    d = i * m + (j + 1) % m
    f = np.concatenate([np.stack([a.ravel(), b.ravel(), c.ravel()], 1),
                        np.stack([a.ravel(), c.ravel(), d.ravel()], 1)])
    return v, f.astype(np.int64)


def rel(a, b):
    """Relative error ‖a − b‖ / ‖b‖ (Frobenius for matrices, dense or sparse), as the
    `cargo xtask validate` tolerances are stated."""
    import scipy.sparse as sp

    if sp.issparse(a) or sp.issparse(b):
        d = sp.csc_matrix(a) - sp.csc_matrix(b)
        nb = sp.linalg.norm(sp.csc_matrix(b))
        return sp.linalg.norm(d) / max(nb, 1e-300)
    a, b = np.asarray(a, float), np.asarray(b, float)
    assert a.shape == b.shape, (a.shape, b.shape)
    return np.linalg.norm(a - b) / max(np.linalg.norm(b), 1e-300)


@pytest.fixture(scope="session")
def sphere():
    return icosphere(3)


@pytest.fixture(scope="session")
def spot():
    import meridian

    return meridian.read_triangle_mesh(dev_mesh_path("spot.obj"))


@pytest.fixture(scope="session")
def camelhead():
    import meridian

    return meridian.read_triangle_mesh(dev_mesh_path("camelhead.off"))
