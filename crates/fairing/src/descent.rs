//! Energy fairing by gradient descent: `x ← x − t ∇E(x)` on the weighted energy of
//! [`crate::energy`], with a fixed step or a backtracking (Armijo) line search.
//!
//! Stopping: after `max_iterations` steps, when the relative change of the total energy falls
//! below `energy_tolerance`, when the gradient norm (over the free vertices) falls below
//! `gradient_tolerance`, or when a step cannot decrease the energy (a fixed step that made the
//! energy grow is rejected; a line search that backtracked `max_backtracks` times gives up). The
//! positions returned are always those of the last accepted step, so they never hold NaN.
//!
//! With [`Linearisation::Differentiated`] and the line search the total energy is non-increasing
//! from one recorded iteration to the next. With [`Linearisation::Frozen`] the line search
//! decreases the energy frozen at the start of each step (the classic flow), and the recorded
//! true energy usually, but not provably, decreases too.

use meridian_mesh_core::TriMesh;
use nalgebra::{Point3, Vector3};

use crate::energy::{Energies, Evaluator, Laplacian, Linearisation, TermWeights, coords};
use crate::error::{FairingError, Result};

/// How the step length `t` is chosen.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StepRule {
    /// A fixed `t` (in units of length² per unit of energy gradient). A step that makes the
    /// energy grow is rejected and the descent stops with [`StopReason::EnergyIncreased`].
    Fixed(f64),
    /// Backtracking line search: try `t`, accept when `E(x − t g) ≤ E(x) − c t ‖g‖²`, else
    /// multiply `t` by `shrink`. The first trial moves the fastest vertex by a tenth of the mean
    /// edge length; later ones start at twice the last accepted step.
    Armijo {
        /// Factor in (0, 1) applied after a rejected trial.
        shrink: f64,
        /// Sufficient-decrease constant `c` in (0, 1).
        sufficient_decrease: f64,
        /// Trials per iteration before giving up.
        max_backtracks: u32,
    },
}

impl Default for StepRule {
    fn default() -> Self {
        Self::Armijo { shrink: 0.5, sufficient_decrease: 1e-4, max_backtracks: 40 }
    }
}

/// Which vertices move.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Boundary {
    /// Every vertex moves.
    Free,
    /// Vertices on boundary edges stay where they are.
    #[default]
    Fixed,
}

/// When to stop.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StopCriteria {
    /// Iteration cap.
    pub max_iterations: usize,
    /// Stop when `|E_k − E_{k+1}| ≤ energy_tolerance · |E_k|`.
    pub energy_tolerance: f64,
    /// Stop when `‖∇E‖ ≤ gradient_tolerance` (Euclidean norm over all free coordinates).
    pub gradient_tolerance: f64,
}

impl Default for StopCriteria {
    fn default() -> Self {
        Self { max_iterations: 100, energy_tolerance: 1e-9, gradient_tolerance: 1e-12 }
    }
}

/// Parameters of [`fair_energy`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EnergyFairingParams {
    /// Weight of each term.
    pub weights: TermWeights,
    /// Edge weights of the membrane and bending terms.
    pub laplacian: Laplacian,
    /// Exact gradient, or weights and areas frozen per step.
    pub linearisation: Linearisation,
    /// Step rule.
    pub step: StepRule,
    /// Stopping criteria.
    pub stop: StopCriteria,
    /// Whether boundary vertices move.
    pub boundary: Boundary,
}

impl EnergyFairingParams {
    fn check(&self) -> Result<()> {
        self.weights.check()?;
        match self.step {
            StepRule::Fixed(t) if !(t > 0.0 && t.is_finite()) => {
                return Err(FairingError::InvalidParameter {
                    name: "step",
                    reason: format!("the descent step must be positive and finite, got {t}"),
                });
            }
            StepRule::Armijo { shrink, sufficient_decrease, .. }
                if !(shrink > 0.0
                    && shrink < 1.0
                    && sufficient_decrease > 0.0
                    && sufficient_decrease < 1.0) =>
            {
                return Err(FairingError::InvalidParameter {
                    name: "step",
                    reason: format!(
                        "the line search needs shrink and sufficient_decrease in (0, 1), got \
                         {shrink} and {sufficient_decrease}"
                    ),
                });
            }
            _ => {}
        }
        if !(self.stop.energy_tolerance >= 0.0 && self.stop.gradient_tolerance >= 0.0) {
            return Err(FairingError::InvalidParameter {
                name: "stop",
                reason: "the energy and gradient tolerances must be non-negative".into(),
            });
        }
        Ok(())
    }
}

/// The state after one iteration (the first record is the input).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EnergyRecord {
    /// Iteration number (0 = input).
    pub iteration: usize,
    /// Unweighted energy of each term.
    pub energies: Energies,
    /// Weighted total.
    pub total: f64,
    /// Norm of the gradient of the total over the free vertices, at these positions.
    pub gradient_norm: f64,
    /// Step length that led here (0 for the input).
    pub step: f64,
}

/// Why the descent stopped.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StopReason {
    /// The iteration cap was reached.
    MaxIterations,
    /// The relative energy change fell below the tolerance.
    EnergyConverged,
    /// The gradient norm fell below the tolerance.
    GradientConverged,
    /// A fixed step made the total energy grow; the step was rejected.
    EnergyIncreased {
        /// Iteration whose step was rejected.
        iteration: usize,
        /// Energy before the step.
        before: f64,
        /// Energy the step would have reached.
        after: f64,
    },
    /// The line search found no decrease within its backtracking budget (a stationary point up
    /// to rounding, or a gradient that is not a descent direction of the frozen energy).
    LineSearchFailed {
        /// Iteration at which it gave up.
        iteration: usize,
    },
    /// Every vertex is fixed.
    NothingToMove,
}

impl std::fmt::Display for StopReason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::MaxIterations => write!(f, "reached the iteration cap"),
            Self::EnergyConverged => write!(f, "energy change below tolerance"),
            Self::GradientConverged => write!(f, "gradient norm below tolerance"),
            Self::EnergyIncreased { iteration, before, after } => write!(
                f,
                "stopped at iteration {iteration}: the fixed step would raise the energy from {before:.6e} to {after:.6e}; lower the step or use the line search"
            ),
            Self::LineSearchFailed { iteration } => write!(
                f,
                "stopped at iteration {iteration}: the line search found no decrease (converged to rounding)"
            ),
            Self::NothingToMove => write!(f, "every vertex is fixed"),
        }
    }
}

/// Result of [`fair_energy`].
#[derive(Clone, Debug)]
pub struct EnergyFairing {
    /// The faired mesh (same connectivity).
    pub mesh: TriMesh,
    /// One record per accepted iteration, the input first.
    pub history: Vec<EnergyRecord>,
    /// Why it stopped.
    pub stop: StopReason,
}

/// Fairs `mesh` by gradient descent on the weighted energy.
///
/// ```
/// use meridian_fairing::descent::{fair_energy, EnergyFairingParams};
/// let sphere = meridian_mesh_core::shapes::icosphere(2)?;
/// let out = fair_energy(&sphere, &EnergyFairingParams::default())?;
/// // Membrane fairing of a closed surface shrinks it: the energy goes down.
/// assert!(out.history.last().unwrap().total < out.history[0].total);
/// # Ok::<(), meridian_fairing::FairingError>(())
/// ```
///
/// # Errors
/// [`FairingError::InvalidParameter`], [`FairingError::NotEdgeManifold`] and
/// [`FairingError::Degenerate`] (bending term only), [`FairingError::NonFinite`] if the energy of
/// the input is not finite.
pub fn fair_energy(mesh: &TriMesh, params: &EnergyFairingParams) -> Result<EnergyFairing> {
    fair_energy_with(mesh, params, |_| {})
}

/// [`fair_energy`], calling `observe` after every accepted iteration (for progress bars and live
/// plots).
///
/// # Errors
/// As [`fair_energy`].
pub fn fair_energy_with(
    mesh: &TriMesh,
    params: &EnergyFairingParams,
    mut observe: impl FnMut(&EnergyRecord),
) -> Result<EnergyFairing> {
    params.check()?;
    let mut ev = Evaluator::new(mesh, params.weights, params.laplacian)?;
    let weights = params.weights;
    let free: Vec<bool> = (0..mesh.n_vertices())
        .map(|v| {
            ev.corners.referenced[v]
                && !(params.boundary == Boundary::Fixed && ev.corners.boundary[v])
        })
        .collect();
    let mut x = coords(mesh);
    let mut trial = x.clone();
    let mut g = vec![Vector3::zeros(); x.len()];
    let frozen_mode = params.linearisation == Linearisation::Frozen;

    let mut e = gradient_at(&mut ev, &x, frozen_mode, &free, &mut g);
    if !e.0.is_finite() {
        return Err(FairingError::NonFinite { what: "the input energy", iteration: 0 });
    }
    let mut record = EnergyRecord {
        iteration: 0,
        energies: e.0,
        total: e.0.weighted(&weights),
        gradient_norm: norm(&g),
        step: 0.0,
    };
    let mut history = vec![record];
    observe(&record);
    if !free.iter().any(|&f| f) {
        return finish(mesh, &x, history, StopReason::NothingToMove);
    }
    let mean_edge = mean_edge_length(mesh);
    let mut last_step: Option<f64> = None;
    let mut stop = StopReason::MaxIterations;

    for it in 1..=params.stop.max_iterations {
        if record.gradient_norm <= params.stop.gradient_tolerance {
            stop = StopReason::GradientConverged;
            break;
        }
        // The energy the step must decrease: the true one, or the one frozen at x.
        let (frozen, e_start) = (e.1.take(), e.2);
        let g2 = record.gradient_norm * record.gradient_norm;
        let step = match params.step {
            StepRule::Fixed(t) => {
                axpy(&x, -t, &g, &mut trial);
                let after = ev.energy(&trial, frozen.as_ref()).weighted(&weights);
                if after.is_nan() || after > e_start {
                    stop = StopReason::EnergyIncreased { iteration: it, before: e_start, after };
                    break;
                }
                t
            }
            StepRule::Armijo { shrink, sufficient_decrease, max_backtracks } => {
                let gmax = g.iter().map(|v| v.norm()).fold(0.0, f64::max);
                let mut t = last_step.map_or(0.1 * mean_edge / gmax, |s| 2.0 * s);
                let mut accepted = None;
                for _ in 0..=max_backtracks {
                    axpy(&x, -t, &g, &mut trial);
                    let after = ev.energy(&trial, frozen.as_ref()).weighted(&weights);
                    if after <= e_start - sufficient_decrease * t * g2 {
                        accepted = Some(t);
                        break;
                    }
                    t *= shrink;
                }
                match accepted {
                    Some(t) => t,
                    None => {
                        stop = StopReason::LineSearchFailed { iteration: it };
                        break;
                    }
                }
            }
        };
        std::mem::swap(&mut x, &mut trial);
        last_step = Some(step);
        e = gradient_at(&mut ev, &x, frozen_mode, &free, &mut g);
        let gradient_norm = norm(&g);
        if !e.0.is_finite() || !gradient_norm.is_finite() {
            return Err(FairingError::NonFinite { what: "the energy", iteration: it });
        }
        let previous = record.total;
        record = EnergyRecord {
            iteration: it,
            energies: e.0,
            total: e.0.weighted(&weights),
            gradient_norm,
            step,
        };
        history.push(record);
        observe(&record);
        if (previous - record.total).abs() <= params.stop.energy_tolerance * previous.abs() {
            stop = StopReason::EnergyConverged;
            break;
        }
    }
    finish(mesh, &x, history, stop)
}

/// True energies at `x`, the frozen state (frozen mode), the energy the next step decreases, and
/// the gradient with fixed vertices zeroed.
fn gradient_at(
    ev: &mut Evaluator,
    x: &[Vector3<f64>],
    frozen_mode: bool,
    free: &[bool],
    g: &mut [Vector3<f64>],
) -> (Energies, Option<crate::energy::Frozen>, f64) {
    let w = *ev.weights();
    let (e, frozen) = if frozen_mode {
        // At the freezing point the frozen energies are the true ones (same weights and areas).
        let fr = ev.freeze(x);
        (ev.energy_gradient(x, Some(&fr), g), Some(fr))
    } else {
        (ev.energy_gradient(x, None, g), None)
    };
    for (gi, &f) in g.iter_mut().zip(free) {
        if !f {
            *gi = Vector3::zeros();
        }
    }
    (e, frozen, e.weighted(&w))
}

fn finish(
    mesh: &TriMesh,
    x: &[Vector3<f64>],
    history: Vec<EnergyRecord>,
    stop: StopReason,
) -> Result<EnergyFairing> {
    let mesh = mesh.with_positions(x.iter().map(|v| Point3::from(*v)).collect())?;
    Ok(EnergyFairing { mesh, history, stop })
}

fn axpy(x: &[Vector3<f64>], a: f64, g: &[Vector3<f64>], out: &mut [Vector3<f64>]) {
    use rayon::prelude::*;
    out.par_iter_mut().zip(x.par_iter().zip(g.par_iter())).for_each(|(o, (x, g))| *o = x + a * g);
}

fn norm(g: &[Vector3<f64>]) -> f64 {
    crate::topology::ordered_sum(g, |v| v.norm_squared()).sqrt()
}

pub(crate) fn mean_edge_length(mesh: &TriMesh) -> f64 {
    let p = mesh.positions();
    let edges = mesh.edges().vertices();
    crate::topology::ordered_sum(edges, |[a, b]| (p[*a as usize] - p[*b as usize]).norm())
        / edges.len().max(1) as f64
}

#[cfg(test)]
mod tests;
