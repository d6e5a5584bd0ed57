//! Per-element geometry: areas, normals, angles, lengths, and whole-mesh measures; the
//! coordinate range every crate computes in ([`range`]).
//!
//! Every function is parallel over faces, edges or vertices and deterministic: per-element
//! results are independent, and reductions go over fixed chunks combined in order
//! ([`crate::par::sum_in_order`]).

mod angles;
mod faces;
mod lengths;
mod measures;
mod normals;
pub mod range;
mod transform;

pub use angles::{corner_angles, dihedral_angles};
pub use faces::{face_areas, face_normals, total_area};
pub use lengths::{corner_edge_lengths, edge_lengths, mean_edge_length};
pub use measures::{BoundingBox, bounding_box, signed_volume, surface_centroid, vertex_centroid};
pub(crate) use measures::{points_bounding_box, points_centroid};
pub use normals::{NormalWeighting, vertex_normals};
pub use transform::{
    normalize_to_unit_box, normalize_to_volume, transform, transform_isometry, transform_similarity,
};

#[cfg(test)]
mod tests;
