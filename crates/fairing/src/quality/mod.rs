//! Quality measures: triangle shape, enclosed volume, distances to a reference surface.

mod distance;
mod grid;
mod triangles;

pub use distance::{Distances, vertex_distances};
pub use triangles::{TriangleQuality, triangle_quality, volume};
