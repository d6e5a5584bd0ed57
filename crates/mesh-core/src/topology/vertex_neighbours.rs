//! Vertex → vertex adjacency along edges.

use crate::edges::Edges;

/// For each vertex, its neighbours along edges in increasing index order, with the edge that
/// joins them (CSR storage). Built once per connectivity and cached by
/// [`crate::TriMesh::vertex_neighbours`].
///
/// ```
/// let s = meridian_mesh_core::shapes::icosphere(0)?;
/// let nb = s.vertex_neighbours();
/// assert_eq!(nb.of(0).len(), 5);
/// assert!(nb.of(0).windows(2).all(|w| w[0] < w[1]));
/// let e = nb.edges_of(0)[0] as usize;
/// assert!(s.edges().vertices()[e].contains(&0));
/// # Ok::<(), meridian_mesh_core::MeshError>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct VertexNeighbours {
    offsets: Vec<u32>,
    neighbours: Vec<u32>,
    edges: Vec<u32>,
}

impl VertexNeighbours {
    /// Builds the adjacency of `edges` over `n_vertices` vertices.
    pub fn build(edges: &Edges, n_vertices: usize) -> Self {
        let ev = edges.vertices();
        let mut offsets = vec![0u32; n_vertices + 1];
        for &[a, b] in ev {
            offsets[a as usize + 1] += 1;
            offsets[b as usize + 1] += 1;
        }
        for v in 0..n_vertices {
            offsets[v + 1] += offsets[v];
        }
        // Edges are sorted `[a < b]`: placing them in edge order lists, for every vertex, its
        // lower neighbours (ascending) before its upper ones (ascending), so no sort is needed.
        let mut fill = offsets.clone();
        let mut neighbours = vec![0u32; 2 * ev.len()];
        let mut edge_ids = vec![0u32; 2 * ev.len()];
        for (e, &[a, b]) in ev.iter().enumerate() {
            for (v, other) in [(a, b), (b, a)] {
                let slot = &mut fill[v as usize];
                neighbours[*slot as usize] = other;
                edge_ids[*slot as usize] = e as u32;
                *slot += 1;
            }
        }
        Self { offsets, neighbours, edges: edge_ids }
    }

    /// Number of vertices covered.
    pub fn n_vertices(&self) -> usize {
        self.offsets.len() - 1
    }

    /// Neighbours of vertex `v`, increasing.
    pub fn of(&self, v: usize) -> &[u32] {
        &self.neighbours[self.offsets[v] as usize..self.offsets[v + 1] as usize]
    }

    /// Edge indices (into [`Edges::vertices`]) joining `v` to each of [`Self::of`]`(v)`.
    pub fn edges_of(&self, v: usize) -> &[u32] {
        &self.edges[self.offsets[v] as usize..self.offsets[v + 1] as usize]
    }

    /// CSR offsets: the neighbours of `v` are entries `offsets()[v]..offsets()[v + 1]`.
    pub fn offsets(&self) -> &[u32] {
        &self.offsets
    }

    /// All neighbour lists, concatenated in vertex order.
    pub fn neighbours(&self) -> &[u32] {
        &self.neighbours
    }
}
