//! Vertex → face-corner incidence.

/// For each vertex, the face corners that use it, in increasing face order (CSR storage).
///
/// A corner is encoded as `3·f + k` (corner `k` of face `f`). Built once per connectivity and
/// cached by [`crate::TriMesh::vertex_faces`].
///
/// ```
/// let s = meridian_mesh_core::shapes::icosphere(0)?;
/// let vf = s.vertex_faces();
/// assert_eq!(vf.degree(0), 5);
/// assert!(vf.faces_of(0).all(|f| s.faces()[f as usize].contains(&0)));
/// # Ok::<(), meridian_mesh_core::MeshError>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct VertexFaces {
    offsets: Vec<u32>,
    corners: Vec<u32>,
}

impl VertexFaces {
    /// Builds the incidence of `faces` over `n_vertices` vertices (indices must be valid).
    pub fn build(faces: &[[u32; 3]], n_vertices: usize) -> Self {
        // Counting sort: one pass to count, one to place. Placing in face order makes the
        // per-vertex lists sorted by face without a sort.
        let mut offsets = vec![0u32; n_vertices + 1];
        for t in faces {
            for &v in t {
                offsets[v as usize + 1] += 1;
            }
        }
        for v in 0..n_vertices {
            offsets[v + 1] += offsets[v];
        }
        let mut fill = offsets.clone();
        let mut corners = vec![0u32; faces.len() * 3];
        for (f, t) in faces.iter().enumerate() {
            for (k, &v) in t.iter().enumerate() {
                let slot = &mut fill[v as usize];
                corners[*slot as usize] = (3 * f + k) as u32;
                *slot += 1;
            }
        }
        Self { offsets, corners }
    }

    /// Number of vertices covered.
    pub fn n_vertices(&self) -> usize {
        self.offsets.len() - 1
    }

    /// Corners `3·f + k` at vertex `v`, in increasing face order.
    pub fn corners_of(&self, v: usize) -> &[u32] {
        &self.corners[self.offsets[v] as usize..self.offsets[v + 1] as usize]
    }

    /// Faces incident to vertex `v`, in increasing order.
    pub fn faces_of(&self, v: usize) -> impl Iterator<Item = u32> + '_ {
        self.corners_of(v).iter().map(|c| c / 3)
    }

    /// Number of faces incident to vertex `v` (0 for an unreferenced vertex).
    pub fn degree(&self, v: usize) -> usize {
        (self.offsets[v + 1] - self.offsets[v]) as usize
    }
}
