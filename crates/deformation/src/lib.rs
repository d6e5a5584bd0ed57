//! # meridian-deformation
//!
//! Shape deformation with handles: the user moves a few vertices and the rest of the shape
//! follows.
//!
//! - [`KHarmonic`]: the displacement minimising `∫‖Δᵏd‖²` (k = 1 harmonic, 2 biharmonic, 3
//!   triharmonic; libigl's `harmonic`), factored once per handle set, one back-substitution per
//!   pose; [`KHarmonic::coordinates`] gives the per-handle weights.
//! - [`BiharmonicCoordinates`]: libigl's `biharmonic_coordinates` (Wang et al. 2015), weights of
//!   point and region (affine) handles with linear precision on flat meshes.
//! - [`ArapSolver`]: as-rigid-as-possible (spokes, spokes-and-rims, elements), local-global
//!   iterations with Anderson acceleration and an energy safeguard, stopped on the relative
//!   energy change; every iteration's energy is returned.
//! - [`handles`]: checking handles, reading `vertex x y z` handle files, and what happens to
//!   components without a handle ([`Unhandled`]: they stay in place, or are refused).
//! - [`skinning`]: skeletons (libigl's `.tgf`), bounded biharmonic weights (libigl's `bbw`, an
//!   active-set QP on the fixed-value solver), linear blend and dual quaternion skinning.
//! - [`cage`]: mean value (Ju et al. 2005) and harmonic (Joshi et al. 2007, on a grid inside
//!   the cage) coordinates of a closed triangle cage and the cage deformation they give.
//!
//! The fixtures of the tests, the benches and `meridian demo` (the validation's handle rule, the
//! bent bar) are in the `testing` module behind the `testing` feature; they are not part of the
//! library API.
//!
//! Issue 20's Anderson target (50 plain iterations' energy within 10) is not met yet, by
//! Anderson (13-16 iterations) nor by the L-BFGS mode ([`Acceleration::Lbfgs`], 11-13); see
//! `examples/anderson_target.rs`.
//!
//! ```
//! use meridian_deformation::{ArapParams, ArapSolver, KHarmonic, KHarmonicParams};
//! use meridian_mesh_core::nalgebra::Vector3;
//! let disk = meridian_mesh_core::shapes::disk(1.0, 8, 32)?;
//! // Pin the centre, lift one boundary vertex.
//! let far = (0..disk.n_vertices()).max_by(|&a, &b| {
//!     disk.positions()[a].x.total_cmp(&disk.positions()[b].x)
//! }).unwrap() as u32;
//! let handles = [0, far];
//! let targets = [disk.positions()[0], disk.positions()[far as usize] + Vector3::z() * 0.5];
//! let smooth = KHarmonic::new(&disk, &handles, &KHarmonicParams::with_k(2))?.deform(&targets)?;
//! let rigid = ArapSolver::new(&disk, &handles, &ArapParams::default())?.deform(&targets)?;
//! assert!((smooth[far as usize].z - 0.5).abs() < 1e-12);
//! assert!((rigid.positions[far as usize].z - 0.5).abs() < 1e-12);
//! # Ok::<(), meridian_deformation::DeformError>(())
//! ```

// `!(x > tol)` is deliberate: it is true for NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod arap;
pub mod biharmonic_coordinates;
pub mod cage;
pub mod error;
pub mod handles;
pub mod harmonic;
pub mod skinning;
#[cfg(any(test, feature = "testing"))]
pub mod testing;

pub use arap::{Acceleration, ArapEnergy, ArapParams, ArapResult, ArapSolver};
pub use biharmonic_coordinates::{BiharmonicCoordinates, HandleMotion};
pub use error::{DeformError, Result};
pub use handles::Unhandled;
pub use harmonic::{KHarmonic, KHarmonicParams};
