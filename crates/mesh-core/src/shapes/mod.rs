//! Procedural shapes for tests, demos and benchmarks.
//!
//! Every generator returns a valid, consistently oriented [`crate::TriMesh`] with outward
//! normals (planar shapes face +z).
//!
//! | shape | χ | boundary loops | genus |
//! |---|---|---|---|
//! | [`icosphere`], [`uv_sphere`], [`cube`], [`bevelled_cube`] | 2 | 0 | 0 |
//! | [`torus`] | 0 | 0 | 1 |
//! | [`double_torus`], [`bracket`] | −2 | 0 | 2 |
//! | [`cylinder`] | 0 | 2 | 0 |
//! | [`grid`], [`disk`] | 1 | 1 | 0 |
//! | [`pants`] | −1 | 3 | 0 |

mod bevelled_cube;
mod bracket;
mod cube;
mod cylinder;
mod double_torus;
mod icosphere;
mod noise;
mod pants;
mod planar;
mod torus;
mod uv_sphere;

pub use bevelled_cube::bevelled_cube;
pub use bracket::bracket;
pub use cube::cube;
pub use cylinder::cylinder;
pub use double_torus::double_torus;
pub use icosphere::icosphere;
pub use noise::{NoiseDirection, add_noise};
pub use pants::pants;
pub use planar::{disk, grid};
pub use torus::{textured_torus, torus};
pub use uv_sphere::uv_sphere;

#[cfg(test)]
mod tests;
