//! # meridian-fairing
//!
//! Surface fairing: ironing the folds, slivers and noise out of a triangle mesh, and measuring how
//! well it worked.
//!
//! - [`method`]: one entry point, [`method::fair`], for every method below as the CLI chooses
//!   them;
//! - [`energy`] and [`descent`]: **energy fairing by gradient descent** on a weighted sum of a
//!   membrane (spring) term, a bending (Laplacian) term and an angle term that pulls triangles
//!   towards equilateral, with exact gradients, a fixed step or an Armijo line search, and the
//!   energy of each term recorded per iteration;
//! - [`implicit`]: implicit fairing (Desbrun et al. 1999), backward-Euler steps of the
//!   diffusion, optionally rescaled to keep the volume;
//! - [`smoothing`]: the explicit methods, Laplacian (umbrella) and Taubin λ|μ smoothing (Taubin
//!   with its defaults is `meridian fair`'s default: it keeps the volume and the features of
//!   noisy scans best, `docs/fairing.md`);
//! - [`bilaplacian`]: bi-Laplacian (thin-plate) fairing of a selected region with the rest held
//!   fixed;
//! - [`signal`]: smoothing of per-vertex signals with one factorisation reused for any number of
//!   them;
//! - [`quality`]: triangle quality (angles, aspect ratios), enclosed volume, RMS and Hausdorff
//!   distances to a reference surface;
//! - [`noise`]: seeded Gaussian noise on procedural shapes.
//!
//! The fixtures of the tests, the benches and `meridian demo` (the demo's shapes and methods, its
//! fairing step) are in the `testing` module behind the `testing` feature; they are not part of
//! the library API.
//!
//! The first program to write with this crate is `examples/getting_started.rs`
//! (`cargo run -p meridian-fairing --example fairing_getting_started -- MESH`).
//!
//! Conventions: libigl's Laplacian sign (the cotangent matrix `L` is negative semi-definite),
//! barycentric vertex areas, angles in radians inside the energies and in degrees in reports.
//!
//! ```
//! use meridian_fairing::{descent::{fair_energy, EnergyFairingParams}, energy::TermWeights, noise, quality};
//! let clean = meridian_mesh_core::shapes::icosphere(3)?;
//! let noisy = noise::gaussian_noise(&clean, 0.01, 7)?;
//! let params = EnergyFairingParams {
//!     weights: TermWeights { membrane: 1.0, bending: 0.0, angle: 0.1 },
//!     ..Default::default()
//! };
//! let faired = fair_energy(&noisy, &params)?;
//! // The line search never lets the energy grow.
//! assert!(faired.history.windows(2).all(|w| w[1].total <= w[0].total));
//! // Triangles come out closer to equilateral.
//! let (before, after) = (quality::triangle_quality(&noisy), quality::triangle_quality(&faired.mesh));
//! assert!(after.mean_angle_deviation < before.mean_angle_deviation);
//! // How far the vertices went from the clean sphere's.
//! let d = quality::vertex_distances(&faired.mesh, &clean)?;
//! assert!(d.rms.is_finite());
//! # Ok::<(), meridian_fairing::FairingError>(())
//! ```

pub mod bilaplacian;
pub mod descent;
pub mod energy;
pub mod error;
mod geom;
pub mod implicit;
pub mod method;
pub mod noise;
pub mod quality;
pub mod signal;
pub mod smoothing;
#[cfg(any(test, feature = "testing"))]
pub mod testing;
mod topology;

pub use error::{FairingError, Result};
