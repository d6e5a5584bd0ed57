//! One entry point for every fairing method, as the CLI and the demo choose them.

use meridian_mesh_core::TriMesh;

use crate::descent::{EnergyFairingParams, EnergyRecord, StopReason, fair_energy_with};
use crate::error::Result;
use crate::implicit::{ImplicitParams, implicit_fairing};
use crate::smoothing::{
    LaplacianSmoothingParams, TaubinParams, laplacian_smoothing_with, taubin_smoothing_with,
};

/// A fairing method with its parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Method {
    /// Energy fairing by gradient descent ([`crate::descent`]).
    Energy(EnergyFairingParams),
    /// Implicit fairing ([`crate::implicit`]).
    Implicit(ImplicitParams),
    /// Explicit umbrella smoothing ([`crate::smoothing::laplacian_smoothing`]).
    Laplacian(LaplacianSmoothingParams),
    /// Taubin λ|μ smoothing ([`crate::smoothing::taubin_smoothing`]).
    Taubin(TaubinParams),
}

/// Output of [`fair`].
#[derive(Clone, Debug)]
pub struct Faired {
    /// The faired mesh.
    pub mesh: TriMesh,
    /// Energy history (energy fairing only).
    pub history: Option<Vec<EnergyRecord>>,
    /// Why the iteration stopped (energy fairing only).
    pub stop: Option<StopReason>,
}

/// Runs `method` on `mesh`.
///
/// ```
/// use meridian_fairing::{method::{fair, Method}, smoothing::TaubinParams};
/// let s = meridian_mesh_core::shapes::icosphere(2)?;
/// let out = fair(&s, &Method::Taubin(TaubinParams::default()))?;
/// assert_eq!(out.mesh.n_vertices(), s.n_vertices());
/// # Ok::<(), meridian_fairing::FairingError>(())
/// ```
///
/// # Errors
/// Those of the method.
pub fn fair(mesh: &TriMesh, method: &Method) -> Result<Faired> {
    fair_with(mesh, method, |_| {})
}

/// [`fair`] with an observer called after every energy-fairing iteration.
///
/// # Errors
/// Those of the method.
pub fn fair_with(
    mesh: &TriMesh,
    method: &Method,
    observe: impl FnMut(&EnergyRecord),
) -> Result<Faired> {
    fair_with_progress(mesh, method, observe, |_| {})
}

/// [`fair_with`] that also reports the passes done by the explicit smoothers (Taubin,
/// Laplacian) to `progress`, every [`crate::smoothing::PROGRESS_EVERY`] passes, for long runs.
///
/// # Errors
/// Those of the method.
pub fn fair_with_progress(
    mesh: &TriMesh,
    method: &Method,
    observe: impl FnMut(&EnergyRecord),
    progress: impl FnMut(usize),
) -> Result<Faired> {
    Ok(match method {
        Method::Energy(p) => {
            let out = fair_energy_with(mesh, p, observe)?;
            Faired { mesh: out.mesh, history: Some(out.history), stop: Some(out.stop) }
        }
        Method::Implicit(p) => {
            Faired { mesh: implicit_fairing(mesh, p)?, history: None, stop: None }
        }
        Method::Laplacian(p) => {
            Faired { mesh: laplacian_smoothing_with(mesh, p, progress)?, history: None, stop: None }
        }
        Method::Taubin(p) => {
            Faired { mesh: taubin_smoothing_with(mesh, p, progress)?, history: None, stop: None }
        }
    })
}
