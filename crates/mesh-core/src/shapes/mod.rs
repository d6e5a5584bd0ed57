//! Procedural shapes for tests, demos and benchmarks.
//!
//! Every generator returns a valid, consistently oriented [`TriMesh`] with outward normals.

mod icosphere;
mod torus;

pub use icosphere::icosphere;
pub use torus::torus;
