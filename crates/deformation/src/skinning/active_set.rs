//! A box-constrained quadratic program by libigl's active-set method (`igl::active_set`
//! without linear constraints): minimise `½ zᵀ Q z` subject to `z[known] = y` and
//! `lower ≤ z ≤ upper`.
//!
//! Each iteration (1) adds every free row outside its bounds to the active set, (2) stops when
//! the solution moved less than `solution_diff_threshold` (squared norm) since the previous
//! iteration, (3) solves the fixed-value problem with the active rows held at their bounds
//! through [`FixedSystem`], and (4) frees the active rows whose Lagrange multiplier says the
//! energy would drop by leaving the bound: `½ ∂E/∂z` below `inactive_threshold` at a lower
//! bound, `−½ ∂E/∂z` at an upper one. Why this method: it is the one libigl's `bbw` uses, so
//! our weights match its answers to the QP tolerance, and every step is an ordinary
//! fixed-value solve of the one solver layer. Its cost is one factorisation per iteration (the
//! free rows change each time); the iterations are few (5–10 on the validation cases), because
//! the biharmonic weights leave their bounds only in thin bands.

use faer::Mat;
use meridian_operators::SparseMatrix;
use meridian_operators::solver::FixedSystem;

use crate::error::Result;

/// Options of the active-set iterations (libigl's `active_set_params`, same defaults).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ActiveSetParams {
    /// Most iterations (libigl: 100; its `bbw` counts the unconstrained first solve as one).
    pub max_iterations: usize,
    /// A bound is released when its multiplier falls below this (libigl: `DOUBLE_EPS`, 1e-14).
    pub inactive_threshold: f64,
    /// Converged when the squared change of the solution between iterations is below this
    /// (libigl: 1e-14).
    pub solution_diff_threshold: f64,
}

impl Default for ActiveSetParams {
    fn default() -> Self {
        Self { max_iterations: 100, inactive_threshold: 1e-14, solution_diff_threshold: 1e-14 }
    }
}

/// How the iterations ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ActiveSetStatus {
    /// Iterations run (fixed-value solves).
    pub iterations: usize,
    /// Whether the solution stopped moving before the iteration cap.
    pub converged: bool,
}

/// Runs the iterations from the initial guess `z` (overwritten with the answer). `known` and
/// `y` are the fixed rows and their values; `q` is symmetric positive semi-definite with a
/// positive-definite free block for every superset of `known`.
pub(crate) fn box_qp(
    q: &SparseMatrix,
    known: &[u32],
    y: &[f64],
    (lower, upper): (f64, f64),
    z: &mut [f64],
    params: &ActiveSetParams,
) -> Result<ActiveSetStatus> {
    let n = z.len();
    let mut is_known = vec![false; n];
    for &k in known {
        is_known[k as usize] = true;
    }
    // 0: free, -1: held at the lower bound, +1: at the upper bound.
    let mut active = vec![0i8; n];
    let mut old: Option<Vec<f64>> = None;
    let mut iterations = 0;
    loop {
        for i in 0..n {
            if is_known[i] {
                continue;
            }
            if z[i] < lower {
                active[i] = -1;
            } else if z[i] > upper {
                active[i] = 1;
            }
        }
        if let Some(prev) = &old {
            let diff: f64 = z.iter().zip(prev).map(|(a, b)| (a - b) * (a - b)).sum();
            if diff < params.solution_diff_threshold {
                return Ok(ActiveSetStatus { iterations, converged: true });
            }
        }
        if iterations >= params.max_iterations {
            return Ok(ActiveSetStatus { iterations, converged: false });
        }
        old = Some(z.to_vec());
        let mut known_i = known.to_vec();
        let mut y_i = y.to_vec();
        for side in [-1i8, 1] {
            for (i, &a) in active.iter().enumerate() {
                if a == side {
                    known_i.push(i as u32);
                    y_i.push(if side < 0 { lower } else { upper });
                }
            }
        }
        if known_i.len() == n {
            for (&k, &v) in known_i.iter().zip(&y_i) {
                z[k as usize] = v;
            }
        } else {
            let system = FixedSystem::new(q, &known_i)?;
            let yv = Mat::from_fn(y_i.len(), 1, |r, _| y_i[r]);
            let x = system.solve(Mat::<f64>::zeros(n, 1).as_ref(), yv.as_ref())?;
            for (i, zi) in z.iter_mut().enumerate() {
                *zi = x[(i, 0)];
            }
        }
        // Multipliers of the active bounds from the energy's gradient Q z.
        let zm = Mat::from_fn(n, 1, |i, _| z[i]);
        let g = q * &zm;
        for (i, a) in active.iter_mut().enumerate() {
            let lambda = match *a {
                -1 => 0.5 * g[(i, 0)],
                1 => -0.5 * g[(i, 0)],
                _ => continue,
            };
            if lambda < params.inactive_threshold {
                *a = 0;
            }
        }
        iterations += 1;
    }
}
