"""Reference dumps for meridian-fairing's peer tests (run with a venv holding trimesh, libigl,
numpy and scipy): `python make_refs.py` rewrites the JSON files beside it.

Inputs are built here (a trimesh icosphere and torus with a deterministic perturbation), so the
Rust tests read vertices, faces and the expected outputs from the same file.
"""
import json
import os

import numpy as np
import trimesh

HERE = os.path.dirname(os.path.abspath(__file__))


def perturbed(mesh, amp):
    v = mesh.vertices.copy()
    i = np.arange(len(v))[:, None]
    v += amp * np.sin(12.9898 * i + np.array([0.0, 1.7, 3.1])[None, :] * (i % 7 + 1))
    return trimesh.Trimesh(v, mesh.faces, process=False)


def meshes():
    ico = perturbed(trimesh.creation.icosphere(subdivisions=2), 0.02)
    tor = perturbed(trimesh.creation.torus(major_radius=1.0, minor_radius=0.3,
                                           major_sections=24, minor_sections=12), 0.01)
    return {"icosphere": ico, "torus": tor}


def smoothing_refs():
    out = {}
    for name, m in meshes().items():
        entry = {"vertices": m.vertices.tolist(), "faces": m.faces.tolist()}
        a = m.copy()
        trimesh.smoothing.filter_laplacian(a, lamb=0.5, iterations=10, volume_constraint=True)
        entry["laplacian_volume"] = a.vertices.tolist()
        a = m.copy()
        trimesh.smoothing.filter_laplacian(a, lamb=0.5, iterations=10, volume_constraint=False)
        entry["laplacian_plain"] = a.vertices.tolist()
        a = m.copy()
        trimesh.smoothing.filter_taubin(a, lamb=0.5, nu=0.5, iterations=10)
        entry["taubin"] = a.vertices.tolist()
        out[name] = entry
    with open(os.path.join(HERE, "trimesh_smoothing.json"), "w") as f:
        json.dump(out, f)


def implicit_refs():
    """One backward-Euler step (M - lam L) x' = M x with igl.cotmatrix / igl.massmatrix and
    scipy's spsolve, for both mass types; plus trimesh's implicit umbrella step."""
    import igl
    import scipy.sparse as sp
    from scipy.sparse.linalg import spsolve

    out = {}
    for name, m in meshes().items():
        v, f = np.asarray(m.vertices, dtype=np.float64), np.asarray(m.faces, dtype=np.int64)
        entry = {"vertices": v.tolist(), "faces": f.tolist()}
        L = igl.cotmatrix(v, f)
        h = np.mean(np.linalg.norm(v[m.edges_unique[:, 0]] - v[m.edges_unique[:, 1]], axis=1))
        lam = 1.0 * h * h
        entry["lambda"] = lam
        for kind, t in (("barycentric", igl.MASSMATRIX_TYPE_BARYCENTRIC), ("voronoi", igl.MASSMATRIX_TYPE_VORONOI)):
            M = igl.massmatrix(v, f, t)
            A = (M - lam * L).tocsc()
            entry["step_" + kind] = spsolve(A, M @ v).tolist()
        a = m.copy()
        trimesh.smoothing.filter_laplacian(a, lamb=0.5, iterations=3, implicit_time_integration=True,
                                           volume_constraint=False)
        entry["trimesh_implicit"] = a.vertices.tolist()
        out[name] = entry
    with open(os.path.join(HERE, "igl_implicit.json"), "w") as f:
        json.dump(out, f)


if __name__ == "__main__":
    smoothing_refs()
    implicit_refs()
