//! # meridian-parameterization
//!
//! Flattening disk-like surfaces onto the plane, for texture mapping above all.
//!
//! - [`fixed_boundary`]: Tutte's barycentric map ([`Weights::Uniform`]), the harmonic map
//!   ([`Weights::Cotangent`], libigl's `harmonic`) and Floater's mean-value map
//!   ([`Weights::MeanValue`]), with each component's boundary on the unit circle by arc length
//!   (libigl's `boundary_loop` + `map_vertices_to_circle`), the unit square or a convex polygon;
//! - [`lscm`] / [`lscm_with_pins`]: least-squares conformal maps (Lévy et al. 2002), libigl's
//!   coupled `2n × 2n` energy ([`conformal_energy`]) solved exactly as its `n × n` complex
//!   Hermitian form, two pins per component, one factorisation (libigl's `lscm`);
//! - [`spectral_conformal`]: Mullen et al.'s (2008) pin-free conformal map;
//! - [`distortion`]: per-face angle and area distortion, Sander's stretch, flipped triangles.
//!
//! Closed components, non-manifold meshes, boundaries that touch themselves, unreferenced
//! vertices and coincident pins give a [`ParameterizationError`]. Closed meshes must be cut open
//! along seams the caller gives ([`cut_along`]); choosing seams automatically is future work.
//!
//! The first program to write with this crate is `examples/getting_started.rs`
//! (`cargo run -p meridian-parameterization --example parameterization_getting_started -- MESH`).
//!
//! ```
//! use meridian_parameterization::{fixed_boundary, lscm, summarize, BoundaryShape, Weights};
//! let disk = meridian_mesh_core::shapes::disk(1.0, 8, 32)?;
//! let tutte = fixed_boundary(&disk, Weights::Uniform, &BoundaryShape::Circle)?;
//! assert_eq!(summarize(&disk, &tutte)?.flipped, 0);
//! let conformal = lscm(&disk)?;
//! assert!(summarize(&disk, &conformal)?.angle_max < 1e-8);
//! # Ok::<(), meridian_parameterization::ParameterizationError>(())
//! ```

mod boundary;
mod check;
pub mod cut;
pub mod distortion;
pub mod error;
mod fixed;
mod lscm;
mod lscm_solve;
mod spectral;
#[cfg(any(test, feature = "testing"))]
pub mod testing;

pub use boundary::{BoundaryShape, map_to_shape};
pub use check::flattening_loops;
pub use cut::{CutMesh, cut_along};
pub use distortion::{DistortionSummary, FaceDistortion, face_distortion, summarize};
pub use error::{ParameterizationError, Result};
pub use fixed::{Weights, fixed_boundary, fixed_boundary_with};
pub use lscm::{conformal_energy, default_pins, lscm, lscm_with_pins};
pub use spectral::{MAX_ITERATIONS, spectral_conformal};

/// The parameterisation methods by name (the CLI's `--method`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Tutte, uniform weights, circle boundary.
    Tutte,
    /// Harmonic, cotangent weights, circle boundary.
    Harmonic,
    /// Mean-value weights, circle boundary.
    MeanValue,
    /// LSCM (default or given pins).
    Lscm,
    /// Spectral conformal.
    Spectral,
}

/// Runs `method` (`pins` only for LSCM; `None` = default pins).
///
/// # Errors
/// As the method's function; [`ParameterizationError::InvalidPins`] for pins with another method.
pub fn parameterize(
    mesh: &meridian_mesh_core::TriMesh,
    method: Method,
    pins: Option<&[(u32, [f64; 2])]>,
) -> Result<Vec<[f64; 2]>> {
    if pins.is_some() && method != Method::Lscm {
        return Err(ParameterizationError::InvalidPins("pins apply to LSCM only".into()));
    }
    match method {
        Method::Tutte => fixed_boundary(mesh, Weights::Uniform, &BoundaryShape::Circle),
        Method::Harmonic => fixed_boundary(mesh, Weights::Cotangent, &BoundaryShape::Circle),
        Method::MeanValue => fixed_boundary(mesh, Weights::MeanValue, &BoundaryShape::Circle),
        Method::Lscm => match pins {
            Some(p) => lscm_with_pins(mesh, p),
            None => lscm(mesh),
        },
        Method::Spectral => spectral_conformal(mesh),
    }
}
