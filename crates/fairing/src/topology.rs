//! Connectivity the fairing passes need, per run: the mesh's cached vertex → face-corner incidence (for
//! deterministic parallel gathers), per-corner edge valences and the boundary.

use meridian_mesh_core::TriMesh;
use nalgebra::Vector3;
use rayon::prelude::*;

use crate::error::{FairingError, Result};

/// Vertex → corner incidence (corner `3f + k` is corner `k` of face `f`) and the boundary.
#[derive(Clone, Debug)]
pub(crate) struct Corners {
    /// The mesh, for its cached vertex → corner incidence (corners in increasing order per
    /// vertex, so gathers sum in a fixed order).
    mesh: TriMesh,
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
        let incidence = mesh.vertex_faces();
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
        let referenced = (0..n).map(|v| !incidence.corners_of(v).is_empty()).collect();
        Self { mesh: mesh.clone(), inv_valence, boundary, referenced }
    }

    /// Per-vertex sums of per-corner vectors (`per_face[f][k]` for corner `k` of face `f`), in a
    /// fixed order for any thread count.
    pub(crate) fn gather_vectors<S: Sync>(
        &self,
        per_face: &[S],
        get: impl Fn(&S, usize) -> Vector3<f64> + Sync,
        out: &mut [Vector3<f64>],
    ) {
        let incidence = self.mesh.vertex_faces();
        out.par_iter_mut().enumerate().for_each(|(v, o)| {
            let mut s = Vector3::zeros();
            for &c in incidence.corners_of(v) {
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
        let incidence = self.mesh.vertex_faces();
        out.par_iter_mut().enumerate().for_each(|(v, o)| {
            let mut s = 0.0;
            for &c in incidence.corners_of(v) {
                s += get(&per_face[c as usize / 3], c as usize % 3);
            }
            *o = s;
        });
    }
}

/// Fails with [`FairingError::NotEdgeManifold`] when some edge has more than two faces.
pub(crate) fn require_manifold(mesh: &TriMesh, what: &'static str) -> Result<()> {
    let edges = mesh.edges();
    let bad: Vec<[u32; 2]> = edges.non_manifold().map(|e| edges.vertices()[e]).collect();
    if bad.is_empty() { Ok(()) } else { Err(FairingError::NotEdgeManifold { what, edges: bad }) }
}

/// Sum of `f(item)` over fixed-size chunks combined in order: the same bits for any thread count.
pub(crate) fn ordered_sum<T: Sync>(items: &[T], f: impl Fn(&T) -> f64 + Sync) -> f64 {
    let partial: Vec<f64> = items
        .par_chunks(meridian_mesh_core::par::CHUNK)
        .map(|c| c.iter().map(&f).sum::<f64>())
        .collect();
    partial.iter().sum()
}
