//! # meridian
//!
//! The umbrella crate: `mesh_core` is always there; every algorithm crate is re-exported behind a
//! cargo feature of its name (`cargo add meridian --features geodesics`), or can be depended on
//! alone (`meridian-geodesics`).
//!
//! ```
//! let torus = meridian::mesh_core::shapes::torus(1.0, 0.3, 24, 12)?;
//! assert_eq!(torus.n_faces(), 576);
//! # Ok::<(), meridian::mesh_core::MeshError>(())
//! ```

pub use meridian_mesh_core as mesh_core;
#[cfg(feature = "operators")]
pub use meridian_operators as operators;

/// Rigid registration (ICP): the `registration` feature.
#[cfg(feature = "registration")]
pub use meridian_registration as registration;
