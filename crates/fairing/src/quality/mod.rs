//! Quality measures: triangle shape, enclosed volume, distances to a reference surface.

mod analytic;
mod distance;
mod grid;
mod triangles;

pub use analytic::{AnalyticSurface, analytic_distances};
pub use distance::{
    Distances, SampledDistances, sampled_distances, surface_distances, vertex_distances,
};
pub use triangles::{TriangleQuality, triangle_quality, volume};
