//! Barrier edges: the sharp creases the hybrid cuts along.
//!
//! The hybrid picks them with [`Barriers::creases`], which judges each edge by its angle and by
//! its neighbourhood (see [`super::CreaseRule`]). [`Barriers::detect`] is the angle test alone:
//! an interior edge with exactly two faces is a barrier when the angle between the two face
//! normals exceeds the crease angle (0° for coplanar faces, 90° along a cube's edges). Boundary
//! edges are never barriers. Edges shared by three or more faces are always barriers: cutting
//! there keeps every patch edge-manifold. A face with zero area has no normal and makes no
//! barrier. The test assumes consistent orientation; a flipped face looks like a 180° crease
//! (the hybrid then cuts there too, which costs time, not correctness).

use meridian_mesh_core::TriMesh;
use meridian_mesh_core::nalgebra::Vector3;

use crate::error::{GeodesicsError, Result};

/// The barrier edges of a mesh and the vertices they touch.
#[derive(Clone, Debug)]
pub struct Barriers {
    edges: Vec<u32>,
    is_edge: Vec<bool>,
    is_vertex: Vec<bool>,
}

impl Barriers {
    /// Detects the edges whose dihedral angle exceeds `crease_angle_deg` degrees.
    ///
    /// # Errors
    /// [`GeodesicsError::InvalidParameter`] unless `0 ≤ crease_angle_deg < 180`.
    pub fn detect(mesh: &TriMesh, crease_angle_deg: f64) -> Result<Self> {
        if !(0.0..180.0).contains(&crease_angle_deg) {
            return Err(GeodesicsError::InvalidParameter {
                name: "crease_angle",
                reason: format!("must be in [0°, 180°), got {crease_angle_deg}°"),
            });
        }
        let cos_max = crease_angle_deg.to_radians().cos();
        let normals: Vec<Option<Vector3<f64>>> = (0..mesh.n_faces())
            .map(|f| {
                let [a, b, c] = mesh.triangle(f);
                let n = (b - a).cross(&(c - a));
                let len = n.norm();
                (len > 0.0 && len.is_finite()).then(|| n / len)
            })
            .collect();
        let edges = mesh.edges();
        let mut is_edge = vec![false; edges.len()];
        let mut is_vertex = vec![false; mesh.n_vertices()];
        let mut list = Vec::new();
        for (e, flag) in is_edge.iter_mut().enumerate() {
            let faces = edges.faces_of(e);
            let barrier = match faces {
                [f, g] => match (normals[*f as usize], normals[*g as usize]) {
                    // cos of the normals' angle below cos of the threshold: sharper than it.
                    (Some(n), Some(m)) => n.dot(&m) < cos_max,
                    _ => false,
                },
                [_] | [] => false,
                _ => true,
            };
            if barrier {
                *flag = true;
                list.push(e as u32);
                for v in edges.vertices()[e] {
                    is_vertex[v as usize] = true;
                }
            }
        }
        Ok(Self { edges: list, is_edge, is_vertex })
    }

    /// Drops the barrier chains (sets of barrier edges connected through shared vertices) with
    /// fewer than `min_edges` edges: isolated sharp edges of a coarse organic tessellation cut no
    /// patch off, yet each would widen the band. Edges shared by three or more faces are kept
    /// whatever their chain.
    pub fn without_short_chains(self, mesh: &TriMesh, min_edges: usize) -> Self {
        if min_edges <= 1 || self.edges.is_empty() {
            return self;
        }
        let edges = mesh.edges();
        let list: Vec<usize> = self.edges.iter().map(|&e| e as usize).collect();
        let count = super::crease::edge_counts(mesh, &list, |_| true);
        let kept = list
            .into_iter()
            .filter(|&e| count[e] >= min_edges || edges.faces_of(e).len() > 2)
            .map(|e| e as u32)
            .collect();
        Self::from_edges(mesh, kept)
    }

    /// The barriers made of `list` (ascending edge indices of `mesh`).
    pub(super) fn from_edges(mesh: &TriMesh, list: Vec<u32>) -> Self {
        let edges = mesh.edges();
        let mut is_edge = vec![false; edges.len()];
        let mut is_vertex = vec![false; mesh.n_vertices()];
        for &e in &list {
            is_edge[e as usize] = true;
            for v in edges.vertices()[e as usize] {
                is_vertex[v as usize] = true;
            }
        }
        Self { edges: list, is_edge, is_vertex }
    }

    /// Barrier edge indices (into [`meridian_mesh_core::Edges`]), ascending.
    pub fn edges(&self) -> &[u32] {
        &self.edges
    }

    /// Whether edge `e` is a barrier.
    pub fn is_barrier_edge(&self, e: usize) -> bool {
        self.is_edge[e]
    }

    /// Whether vertex `v` is an end of a barrier edge.
    pub fn is_barrier_vertex(&self, v: usize) -> bool {
        self.is_vertex[v]
    }

    /// Number of barrier edges.
    pub fn len(&self) -> usize {
        self.edges.len()
    }

    /// No barrier at all (the hybrid is then the plain heat method).
    pub fn is_empty(&self) -> bool {
        self.edges.is_empty()
    }
}

/// Barrier edges of `mesh` for a crease angle in degrees (see [`Barriers`]).
///
/// ```
/// let cube = meridian_mesh_core::shapes::cube()?;
/// // The 12 cube edges are 90° creases; the 6 face diagonals are flat.
/// assert_eq!(meridian_geodesics::hybrid::barrier_edges(&cube, 30.0)?.len(), 12);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
/// As [`Barriers::detect`].
pub fn barrier_edges(mesh: &TriMesh, crease_angle_deg: f64) -> Result<Vec<u32>> {
    Ok(Barriers::detect(mesh, crease_angle_deg)?.edges)
}
