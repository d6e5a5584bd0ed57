//! Patches: the connected components of faces across non-barrier edges, i.e. the mesh cut along
//! its barriers, and the cut vertices where patches meet.

use meridian_mesh_core::TriMesh;
use meridian_mesh_core::topology::UnionFind;

use super::barrier::Barriers;

/// One patch: its faces and vertices (global indices, ascending) and which of its vertices are
/// cut vertices.
#[derive(Clone, Debug)]
pub struct Patch {
    /// Faces of the input mesh in this patch, ascending.
    pub faces: Vec<u32>,
    /// Vertices of the input mesh used by the patch, ascending; a vertex's local index in the
    /// patch is its position here.
    pub vertices: Vec<u32>,
}

impl Patch {
    /// Local index of global vertex `v`, if the patch uses it.
    pub fn local(&self, v: u32) -> Option<usize> {
        self.vertices.binary_search(&v).ok()
    }
}

/// The patch decomposition of a mesh.
#[derive(Clone, Debug)]
pub struct Patches {
    /// The patches, ordered by their smallest face.
    pub patches: Vec<Patch>,
    /// Patch of every face.
    pub face_patch: Vec<u32>,
    /// Cut vertices: ends of barrier edges, and vertices shared by several patches (a pinched
    /// vertex joining two sheets counts even without a barrier).
    pub is_cut: Vec<bool>,
}

impl Patches {
    /// Cuts `mesh` along `barriers`.
    pub fn new(mesh: &TriMesh, barriers: &Barriers) -> Self {
        let edges = mesh.edges();
        let nf = mesh.n_faces();
        let mut uf = UnionFind::new(nf);
        for e in 0..edges.len() {
            if let [f, g] = edges.faces_of(e) {
                if !barriers.is_barrier_edge(e) {
                    uf.union(*f, *g);
                }
            }
        }
        let mut id = vec![u32::MAX; nf];
        let mut face_patch = vec![0u32; nf];
        let mut patches: Vec<Patch> = Vec::new();
        for (f, fp) in face_patch.iter_mut().enumerate() {
            let r = uf.find(f as u32) as usize;
            if id[r] == u32::MAX {
                id[r] = patches.len() as u32;
                patches.push(Patch { faces: Vec::new(), vertices: Vec::new() });
            }
            *fp = id[r];
            patches[id[r] as usize].faces.push(f as u32);
        }
        let nv = mesh.n_vertices();
        // Patches per vertex: the first one seen, or "several".
        let mut seen = vec![u32::MAX; nv];
        let mut is_cut: Vec<bool> = (0..nv).map(|v| barriers.is_barrier_vertex(v)).collect();
        for (p, patch) in patches.iter_mut().enumerate() {
            for &f in &patch.faces {
                for v in mesh.faces()[f as usize] {
                    patch.vertices.push(v);
                    let s = &mut seen[v as usize];
                    if *s == u32::MAX {
                        *s = p as u32;
                    } else if *s != p as u32 {
                        is_cut[v as usize] = true;
                    }
                }
            }
            patch.vertices.sort_unstable();
            patch.vertices.dedup();
        }
        Self { patches, face_patch, is_cut }
    }
}
