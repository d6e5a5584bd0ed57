"""Reference dumps of the core area: counts, topology, face/vertex geometry, loader facts.

Peers: libigl (counts, χ, boundary loops, components, areas, normals) and trimesh (total area,
volume, and what trimesh.load(process=False) reads from the original file).
"""

import igl
import numpy as np
import trimesh

import refs_common as rc


def loader_facts(d, path):
    """Vertex/face counts as trimesh reads the original file, for the loader check."""
    try:
        t = trimesh.load(path, process=False, force="mesh", skip_materials=True)
        nv, nref, nf = len(t.vertices), len(np.unique(t.faces)), len(t.faces)
    except Exception as e:  # a peer that cannot read the file has no answer
        print(f"  trimesh cannot load {path}: {e}")
        nv = nref = nf = None
    if nf == 0:  # e.g. PLY triangle strips: trimesh silently reads nothing
        print(f"  trimesh read no faces from {path}")
        nv = nref = nf = None
    if str(path).lower().endswith(".obj"):
        nv = None  # trimesh's OBJ loader drops unreferenced vertices
    d.count("loader_vertices", nv, peer="trimesh.load(process=False).vertices (not for OBJ)")
    d.count("loader_referenced_vertices", nref, peer="trimesh.load(process=False): unique face indices")
    d.count("loader_faces", nf, peer="trimesh.load(process=False).faces")


def boundary(d, V, F, t):
    # igl.boundary_loop_all is defined for manifold meshes; it walks faces by their winding.
    used = np.unique(F)
    manifold = bool(igl.is_edge_manifold(F)[0]) and bool(np.all(igl.is_vertex_manifold(F)[used]))
    if not (manifold and t.is_winding_consistent):
        why = "igl.boundary_loop_all needs a manifold, consistently oriented mesh"
        d.count("boundary_loops", None, peer=why)
        return
    loops = igl.boundary_loop_all(F)
    d.count("boundary_loops", len(loops), peer="igl.boundary_loop_all")
    sizes = sorted(len(l) for l in loops)
    d.small_array("boundary_loop_sizes", sizes, peer="igl.boundary_loop_all (sorted vertex counts)")
    lengths = sorted(float(np.linalg.norm(V[l] - V[np.roll(l, -1)], axis=1).sum()) for l in loops)
    d.small_array("boundary_loop_lengths", lengths, peer="igl.boundary_loop_all (sorted perimeters)")


def cancelled_vertices(V, F, tag):
    """Vertices whose weighted face-normal sum is below 1e-12 of the summed weights."""
    cross = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    dbl = np.linalg.norm(cross, axis=1)
    unit = np.divide(cross, dbl[:, None], out=np.zeros_like(cross), where=dbl[:, None] > 0)
    S, W = np.zeros_like(V), np.zeros(len(V))
    for k in range(3):
        if tag == "area":
            w = dbl / 2
        else:
            u, v = V[F[:, (k + 1) % 3]] - V[F[:, k]], V[F[:, (k + 2) % 3]] - V[F[:, k]]
            w = np.arctan2(np.linalg.norm(np.cross(u, v), axis=1), np.einsum("ij,ij->i", u, v))
        np.add.at(S, F[:, k], unit * w[:, None])
        np.add.at(W, F[:, k], w)
    return np.linalg.norm(S, axis=1) <= 1e-12 * W


def core(mesh, out):
    V, F = mesh.V, mesh.F
    d = rc.Dump("core", mesh, out)
    d.count("n_vertices", len(V), peer="numpy")
    d.count("n_faces", len(F), peer="numpy")
    d.count("n_edges", len(igl.edges(F)), peer="igl.edges")
    used = np.unique(F)
    # igl counts vertices 0..max(F); Meridian counts referenced vertices.
    chi = igl.euler_characteristic(F) - (int(F.max()) + 1 - len(used))
    d.count("euler_characteristic", chi, peer="igl.euler_characteristic − unreferenced vertices below max(F)")
    d.count("unreferenced_vertices", len(V) - len(used), peer="numpy")
    # Meridian's components are face-connected through shared edges, as igl.facet_components.
    d.count("components", igl.facet_components(F)[0], peer="igl.facet_components (edge adjacency)")
    t = trimesh.Trimesh(V, F, process=False)
    boundary(d, V, F, t)

    d.per_element("face_areas", igl.doublearea(V, F) / 2, peer="igl.doublearea/2")
    d.per_element("face_normals", igl.per_face_normals(V, F, np.zeros(3)), peer="igl.per_face_normals(Z=0)")
    W = igl.PerVertexNormalsWeightingType
    for tag, w in [
        ("area", W.PER_VERTEX_NORMALS_WEIGHTING_TYPE_AREA),
        ("angle", W.PER_VERTEX_NORMALS_WEIGHTING_TYPE_ANGLE),
    ]:
        N = igl.per_vertex_normals(V, F, w)
        # Where the weighted sum vanishes (unreferenced vertices: igl gives NaN; pinches where
        # the faces cancel: igl normalises rounding noise) the normal is undefined, and
        # Meridian's convention is the zero vector.
        N[cancelled_vertices(V, F, tag)] = 0.0
        d.per_element(f"vertex_normals_{tag}", N, peer=f"igl.per_vertex_normals({tag}); 0 where the sum vanishes")

    d.scalar("total_area", t.area, peer="trimesh.area")
    if t.is_watertight:
        d.scalar("volume", t.volume, peer="trimesh.volume (signed)")
    else:
        # On open meshes trimesh integrates about another point; Meridian's (and libigl's
        # convention) is the origin as apex: Σ a·(b×c)/6.
        a, b, c = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
        vol = np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0
        d.scalar("volume", vol, peer="numpy Σ a·(b×c)/6 about the origin (open mesh)")
    if mesh.file is not None:
        loader_facts(d, mesh.file)
    d.close()


def main():
    rc.run("core", core, ["libigl", "trimesh", "numpy", "scipy"])


if __name__ == "__main__":
    main()
