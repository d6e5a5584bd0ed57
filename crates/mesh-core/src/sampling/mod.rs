//! Random points on a surface: uniform by area ([`uniform`]) and blue noise by sample elimination
//! ([`blue_noise`]). Every sampler takes a seed and is reproducible for any thread count; every
//! sample carries its face and barycentric coordinates.
//!
//! ```
//! use meridian_mesh_core::{shapes, sampling};
//! let mesh = shapes::torus(1.0, 0.3, 32, 16)?;
//! let white = sampling::sample_uniform(&mesh, 500, 7)?;
//! let blue = sampling::sample_blue_noise(&mesh, sampling::BlueNoiseTarget::Count(500), 7)?;
//! assert_eq!((white.len(), blue.len()), (500, 500));
//! # Ok::<(), meridian_mesh_core::MeshError>(())
//! ```

pub mod blue_noise;
mod max_heap;
pub mod uniform;

pub use blue_noise::{BlueNoiseTarget, sample_blue_noise};
pub use uniform::{AreaSampler, SurfaceSample, sample_uniform};
