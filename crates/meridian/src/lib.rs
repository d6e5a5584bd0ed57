//! # meridian
//!
//! The umbrella crate: `mesh_core` is always there; every algorithm crate is re-exported behind a
//! cargo feature of its name (`cargo add meridian --features geodesics`, or `full` for all), or
//! can be depended on alone (`meridian-geodesics`).
//!
//! ```
//! let torus = meridian::mesh_core::shapes::torus(1.0, 0.3, 24, 12)?;
//! assert_eq!(torus.n_faces(), 576);
//! # Ok::<(), meridian::mesh_core::MeshError>(())
//! ```

pub use meridian_mesh_core as mesh_core;

/// Laplacians, mass matrices, DEC, curvature and the sparse solver layer (feature `operators`).
#[cfg(feature = "operators")]
pub use meridian_operators as operators;

/// Inside-outside queries: ray parity, winding numbers and segmentation (feature `inside-outside`).
#[cfg(feature = "inside-outside")]
pub use meridian_inside_outside as inside_outside;

/// Geodesic distances: exact (MMP), heat method, fast marching, Dijkstra (feature `geodesics`).
#[cfg(feature = "geodesics")]
pub use meridian_geodesics as geodesics;

/// Fairing and smoothing of surfaces and signals (feature `fairing`).
#[cfg(feature = "fairing")]
pub use meridian_fairing as fairing;

/// Rigid registration: ICP point-to-point and point-to-plane (feature `registration`).
#[cfg(feature = "registration")]
pub use meridian_registration as registration;

/// Parameterization: Tutte, harmonic, mean-value, LSCM, spectral conformal (feature `parameterization`).
#[cfg(feature = "parameterization")]
pub use meridian_parameterization as parameterization;

/// Deformation: k-harmonic handles and as-rigid-as-possible (feature `deformation`).
#[cfg(feature = "deformation")]
pub use meridian_deformation as deformation;
/// DeepSDF on the CPU: auto-decoder training, extraction, interpolation with the genus of every
/// step, genus-keeping latent paths (feature `neural-sdf`).
#[cfg(feature = "neural-sdf")]
pub use meridian_neural_sdf as neural_sdf;
/// Surface reconstruction: normal orientation, screened Poisson on an adaptive octree, density
/// trimming (feature `reconstruction`).
#[cfg(feature = "reconstruction")]
pub use meridian_reconstruction as reconstruction;
/// Pictures without a GPU: the software renderer (scalars, isolines, edges, UV checkerboards to
/// PNG) (feature `render`).
#[cfg(feature = "render")]
pub use meridian_render as render;
