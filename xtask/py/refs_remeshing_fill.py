"""Reference dumps of hole filling (issue 25 item 4): PyMeshLab's `meshing_close_holes` on the
scans with holes, as `meridian fill-holes` runs with its defaults (holes of up to 1000 boundary
edges).

Per mesh: the boundary edges before (numpy: edges with one face), and the boundary edges left
by PyMeshLab `meshing_close_holes(maxholesize=1000)` on the same V, F (its other settings at
their defaults). The validation fills the same mesh with Meridian and compares what is left
("watertight after hole filling": ours must leave none, and no more than PyMeshLab).
"""

import numpy as np

import refs_common as rc

FILL_MESHES = {"stanford-bunny", "beetle"}
MAX_HOLE = 1000


def boundary_edges(F):
    e = np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1)
    _, counts = np.unique(e, axis=0, return_counts=True)
    return int((counts == 1).sum())


def filling(mesh, out):
    import pymeshlab

    V, F = np.asarray(mesh.V, dtype=np.float64), mesh.F.astype(np.int32)
    d = rc.Dump("remeshing_fill", mesh, out)
    d.count("fill_boundary_edges_before", boundary_edges(F), peer="numpy: edges with one face")
    ms = pymeshlab.MeshSet()
    ms.add_mesh(pymeshlab.Mesh(V, F))
    ms.meshing_close_holes(maxholesize=MAX_HOLE)
    G = ms.current_mesh().face_matrix()
    left = boundary_edges(G)
    d.count("pymeshlab_fill_boundary_edges_after", left,
            peer=f"pymeshlab meshing_close_holes(maxholesize={MAX_HOLE}); numpy: edges with one face")
    print(f"    pymeshlab: {len(F)} -> {len(G)} F, boundary edges {boundary_edges(F)} -> {left}", flush=True)
    d.close()


def main():
    rc.run("remeshing_fill", filling, ["pymeshlab", "numpy"], only=FILL_MESHES)


if __name__ == "__main__":
    main()
