//! Per-element geometry: areas, normals, angles, lengths, and whole-mesh measures.

mod faces;

pub use faces::{face_areas, face_normals, total_area};
