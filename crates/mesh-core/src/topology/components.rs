//! Connected components: faces joined through shared edges.

use super::union_find::UnionFind;
use super::vertex_faces::VertexFaces;
use crate::edges::Edges;

/// Face-connected components: two faces are in the same component when a chain of faces joins
/// them, consecutive faces sharing an edge (sharing only a vertex does not connect; trimesh's
/// `split` and libigl's `facet_components` use the same rule).
///
/// Components are numbered in the order of their lowest face, so face 0 is in component 0.
///
/// ```
/// let t = meridian_mesh_core::shapes::torus(1.0, 0.3, 12, 6)?;
/// let c = t.topology().components();
/// assert_eq!(c.len(), 1);
/// assert_eq!(c.faces_in(0), t.n_faces());
/// # Ok::<(), meridian_mesh_core::MeshError>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Components {
    face_component: Vec<u32>,
    vertex_component: Vec<Option<u32>>,
    face_counts: Vec<usize>,
}

impl Components {
    /// Labels the faces of a mesh from its edges and vertex–face incidence.
    pub fn build(edges: &Edges, vf: &VertexFaces, n_faces: usize) -> Self {
        let mut uf = UnionFind::new(n_faces);
        for e in 0..edges.len() {
            let fs = edges.faces_of(e);
            for &g in &fs[1..] {
                uf.union(fs[0], g);
            }
        }
        let mut label = vec![u32::MAX; n_faces];
        let mut face_component = Vec::with_capacity(n_faces);
        let mut face_counts = Vec::new();
        for f in 0..n_faces as u32 {
            let root = uf.find(f) as usize;
            if label[root] == u32::MAX {
                label[root] = face_counts.len() as u32;
                face_counts.push(0);
            }
            face_component.push(label[root]);
            face_counts[label[root] as usize] += 1;
        }
        // A vertex pinching two components belongs to both; we report the lowest label.
        let vertex_component = (0..vf.n_vertices())
            .map(|v| vf.faces_of(v).map(|f| face_component[f as usize]).min())
            .collect();
        Self { face_component, vertex_component, face_counts }
    }

    /// From labels already computed (the oriented-manifold fast path).
    pub(crate) fn from_labels(
        face_component: Vec<u32>,
        vertex_component: Vec<Option<u32>>,
        face_counts: Vec<usize>,
    ) -> Self {
        Self { face_component, vertex_component, face_counts }
    }

    /// Number of components.
    pub fn len(&self) -> usize {
        self.face_counts.len()
    }

    /// True when there is no component (never for a valid mesh).
    pub fn is_empty(&self) -> bool {
        self.face_counts.is_empty()
    }

    /// Component of every face.
    pub fn face_component(&self) -> &[u32] {
        &self.face_component
    }

    /// Component of every vertex: `None` for unreferenced vertices; for a vertex shared by
    /// several components (a pinch), the lowest of them.
    pub fn vertex_component(&self) -> &[Option<u32>] {
        &self.vertex_component
    }

    /// Number of faces in component `c`.
    pub fn faces_in(&self, c: usize) -> usize {
        self.face_counts[c]
    }
}
