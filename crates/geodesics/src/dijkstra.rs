//! Dijkstra's algorithm on the edge graph (edge weights = Euclidean edge lengths).
//!
//! The cheapest baseline: exact for paths constrained to edges, so an upper bound of the geodesic
//! distance that does not converge under refinement (on a regular grid it overestimates diagonal
//! directions by up to about 8%). Works on any mesh, manifold or not.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use meridian_mesh_core::TriMesh;

use crate::error::{GeodesicsError, Result};

/// Edge-graph distances from vertex `sources`; unreachable vertices get `f64::INFINITY`.
///
/// ```
/// let mesh = meridian_mesh_core::shapes::icosphere(1)?;
/// let d = meridian_geodesics::dijkstra_distance(&mesh, &[0])?;
/// assert_eq!(d[0], 0.0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
/// [`GeodesicsError::EmptySources`], [`GeodesicsError::SourceOutOfRange`].
pub fn dijkstra_distance(mesh: &TriMesh, sources: &[u32]) -> Result<Vec<f64>> {
    let n = mesh.n_vertices();
    if sources.is_empty() {
        return Err(GeodesicsError::EmptySources);
    }
    if let Some(&s) = sources.iter().find(|&&s| s as usize >= n) {
        return Err(GeodesicsError::SourceOutOfRange { index: s, n_vertices: n });
    }
    let pos = mesh.positions();
    let nb = mesh.vertex_neighbours();
    let mut dist = vec![f64::INFINITY; n];
    let mut heap = BinaryHeap::new();
    for &s in sources {
        dist[s as usize] = 0.0;
        heap.push(Reverse((Key(0.0), s)));
    }
    while let Some(Reverse((Key(d), v))) = heap.pop() {
        if d > dist[v as usize] {
            continue;
        }
        let pv = pos[v as usize];
        for &w in nb.of(v as usize) {
            let nd = d + (pv - pos[w as usize]).norm();
            if nd < dist[w as usize] {
                dist[w as usize] = nd;
                heap.push(Reverse((Key(nd), w)));
            }
        }
    }
    Ok(dist)
}

/// A totally ordered `f64` for heaps (distances are never NaN).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Key(pub f64);
impl Eq for Key {}
impl PartialOrd for Key {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Key {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&other.0)
    }
}
