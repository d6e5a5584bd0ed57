//! Ordered boundary loops.

use crate::edges::Edges;

/// One boundary loop: a cycle of boundary edges (edges with exactly one face).
///
/// The loop runs in the direction its faces traverse their boundary edges, so for outward (CCW)
/// faces it turns counter-clockwise around the surface seen from outside, as libigl's
/// `boundary_loop`. `vertices[i] → vertices[i + 1]` is `edges[i]`; the last edge returns to
/// `vertices[0]` when the loop is closed.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct BoundaryLoop {
    /// Vertices in order (the first is not repeated at the end).
    pub vertices: Vec<u32>,
    /// Edge indices (into [`Edges`]) in order.
    pub edges: Vec<u32>,
    /// False only on non-manifold input, where a walk can end at a vertex with no unused
    /// boundary edge left (e.g. three faces on one edge leave odd-degree boundary vertices).
    pub closed: bool,
}

/// Direction `(tail, head)` in which the single face of boundary edge `e` traverses it.
fn directed(faces: &[[u32; 3]], edges: &Edges, e: usize) -> (u32, u32) {
    let (f, k) = edges.first_corner(e);
    let t = faces[f];
    (t[(k + 1) % 3], t[(k + 2) % 3])
}

/// The boundary loops of a mesh, in the order of their lowest boundary edge; each starts at the
/// tail of that edge.
///
/// At a vertex with several boundary edges (a pinch), the walk takes the unused edge leaving the
/// vertex in face direction with the lowest index, so loops stay consistently directed; on
/// non-orientable input it may have to walk an edge against its face direction.
///
/// ```
/// let disk = meridian_mesh_core::shapes::disk(1.0, 4, 16)?;
/// let loops = disk.topology().boundary_loops();
/// assert_eq!(loops.len(), 1);
/// assert_eq!(loops[0].vertices.len(), 16);
/// # Ok::<(), meridian_mesh_core::MeshError>(())
/// ```
pub fn boundary_loops(faces: &[[u32; 3]], edges: &Edges, n_vertices: usize) -> Vec<BoundaryLoop> {
    let boundary: Vec<usize> = edges.boundary().collect();
    let dir: Vec<(u32, u32)> = boundary.iter().map(|&e| directed(faces, edges, e)).collect();
    // CSR of boundary edges per vertex: (not_outgoing, local index) so that sorting puts the
    // edges leaving the vertex in face direction first, then by edge order.
    let mut offsets = vec![0u32; n_vertices + 1];
    for &(a, b) in &dir {
        offsets[a as usize + 1] += 1;
        offsets[b as usize + 1] += 1;
    }
    for v in 0..n_vertices {
        offsets[v + 1] += offsets[v];
    }
    let mut fill = offsets.clone();
    let mut incident = vec![(false, 0u32); dir.len() * 2];
    for (i, &(a, b)) in dir.iter().enumerate() {
        incident[fill[a as usize] as usize] = (false, i as u32);
        fill[a as usize] += 1;
        incident[fill[b as usize] as usize] = (true, i as u32);
        fill[b as usize] += 1;
    }
    for v in 0..n_vertices {
        incident[offsets[v] as usize..offsets[v + 1] as usize].sort_unstable();
    }

    let mut used = vec![false; dir.len()];
    let mut loops = Vec::new();
    for start in 0..dir.len() {
        if used[start] {
            continue;
        }
        used[start] = true;
        let (v0, mut cur) = dir[start];
        let mut vertices = vec![v0];
        let mut loop_edges = vec![boundary[start] as u32];
        let mut closed = true;
        while cur != v0 {
            vertices.push(cur);
            let around =
                &incident[offsets[cur as usize] as usize..offsets[cur as usize + 1] as usize];
            let Some(&(_, i)) = around.iter().find(|&&(_, i)| !used[i as usize]) else {
                closed = false;
                break;
            };
            used[i as usize] = true;
            loop_edges.push(boundary[i as usize] as u32);
            let (a, b) = dir[i as usize];
            cur = if a == cur { b } else { a };
        }
        loops.push(BoundaryLoop { vertices, edges: loop_edges, closed });
    }
    loops
}
