//! Connectivity the fairing passes need, built once per run: vertex → face-corner incidence (for
//! deterministic parallel gathers), per-corner edge valences and the boundary.

use meridian_mesh_core::TriMesh;
use nalgebra::Vector3;
use rayon::prelude::*;

use crate::error::{FairingError, Result};

/// Vertex → corner incidence (corner `3f + k` is corner `k` of face `f`) and the boundary.
#[derive(Clone, Debug)]
pub(crate) struct Corners {
    /// CSR offsets: the corners of vertex `v` are `corners[offsets[v]..offsets[v + 1]]`.
    offsets: Vec<u32>,
    /// Corners in increasing order per vertex, so gathers sum in a fixed order.
    corners: Vec<u32>,
    /// `1 / valence` of the edge opposite each corner: the share of each face in an edge weight of
    /// one (the uniform Laplacian's weight, split over the edge's faces).
    pub(crate) inv_valence: Vec<[f64; 3]>,
    /// Vertices on a boundary edge (an edge with exactly one face).
    pub(crate) boundary: Vec<bool>,
    /// Vertices used by at least one face.
    pub(crate) referenced: Vec<bool>,
}

impl Corners {
    pub(crate) fn new(mesh: &TriMesh) -> Self {
        let n = mesh.n_vertices();
        let faces = mesh.faces();
        let mut counts = vec![0u32; n + 1];
        for t in faces {
            for &v in t {
                counts[v as usize + 1] += 1;
            }
        }
        for i in 0..n {
            counts[i + 1] += counts[i];
        }
        let offsets = counts.clone();
        let mut fill = counts;
        let mut corners = vec![0u32; 3 * faces.len()];
        for (f, t) in faces.iter().enumerate() {
            for (k, &v) in t.iter().enumerate() {
                corners[fill[v as usize] as usize] = (3 * f + k) as u32;
                fill[v as usize] += 1;
            }
        }
        let edges = mesh.edges();
        let inv_valence = edges
            .face_edges()
            .par_iter()
            .map(|fe| fe.map(|e| 1.0 / edges.valence(e as usize) as f64))
            .collect();
        let mut boundary = vec![false; n];
        for e in edges.boundary() {
            let [a, b] = edges.vertices()[e];
            boundary[a as usize] = true;
            boundary[b as usize] = true;
        }
        let referenced = (0..n).map(|v| offsets[v + 1] > offsets[v]).collect();
        Self { offsets, corners, inv_valence, boundary, referenced }
    }

    /// Corners of vertex `v`.
    #[inline]
    pub(crate) fn of(&self, v: usize) -> &[u32] {
        &self.corners[self.offsets[v] as usize..self.offsets[v + 1] as usize]
    }

    /// Per-vertex sums of per-corner vectors (`per_face[f][k]` for corner `k` of face `f`), in a
    /// fixed order for any thread count.
    pub(crate) fn gather_vectors<S: Sync>(
        &self,
        per_face: &[S],
        get: impl Fn(&S, usize) -> Vector3<f64> + Sync,
        out: &mut [Vector3<f64>],
    ) {
        out.par_iter_mut().enumerate().for_each(|(v, o)| {
            let mut s = Vector3::zeros();
            for &c in self.of(v) {
                s += get(&per_face[c as usize / 3], c as usize % 3);
            }
            *o = s;
        });
    }

    /// Per-vertex sums of per-corner scalars, as [`Corners::gather_vectors`].
    pub(crate) fn gather_scalars<S: Sync>(
        &self,
        per_face: &[S],
        get: impl Fn(&S, usize) -> f64 + Sync,
        out: &mut [f64],
    ) {
        out.par_iter_mut().enumerate().for_each(|(v, o)| {
            let mut s = 0.0;
            for &c in self.of(v) {
                s += get(&per_face[c as usize / 3], c as usize % 3);
            }
            *o = s;
        });
    }
}

/// Fails with [`FairingError::NonManifold`] when some edge has more than two faces.
pub(crate) fn require_manifold(mesh: &TriMesh, what: &'static str) -> Result<()> {
    let edges = mesh.edges();
    let bad: Vec<[u32; 2]> = edges.non_manifold().map(|e| edges.vertices()[e]).collect();
    if bad.is_empty() { Ok(()) } else { Err(FairingError::NonManifold { what, edges: bad }) }
}

/// Sum of `f(item)` over fixed-size chunks combined in order: the same bits for any thread count.
pub(crate) fn ordered_sum<T: Sync>(items: &[T], f: impl Fn(&T) -> f64 + Sync) -> f64 {
    let partial: Vec<f64> = items
        .par_chunks(meridian_mesh_core::par::CHUNK)
        .map(|c| c.iter().map(&f).sum::<f64>())
        .collect();
    partial.iter().sum()
}
