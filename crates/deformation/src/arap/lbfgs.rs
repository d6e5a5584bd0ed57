//! L-BFGS on the ARAP energy (Liu, Bouaziz & Kavan 2017, "Quasi-Newton methods for real-time
//! simulation of hyperelastic materials"), preconditioned by the prefactored global system.
//!
//! With the rotations at their best for the positions `u`, the energy's gradient is that of the
//! quadratic energy with those rotations held (the rotations are a minimiser: envelope
//! theorem), `g = 2·mult·((−L) u − rhs(R))` on the free vertices. The global step is therefore
//! `G(u) = u − H⁻¹ g` with `H = 2·mult·(−L)_ff`: plain local-global iteration is gradient descent
//! in the metric of `H` with step 1. L-BFGS keeps the last `window` pairs
//! `(s, y) = (Δu, Δg)` and takes `H` as its initial Hessian; its two-loop recursion needs `H⁻¹`
//! of `g` and of the `y`s only, and `H⁻¹ g = u − G(u) =: p` is what the iteration's one
//! back-substitution gives, `H⁻¹ y_i = Δp_i`: each iteration is one solve, one sparse product
//! (`g = H p`) and the local step at the new point (its energy and rotations), plus one local
//! step per backtracking halving of the step (Armijo). Without history the direction is `−γ p`
//! (`γ` = [`INITIAL_SCALE`]): the first iteration is the plain one, over-relaxed.

use std::collections::VecDeque;

use meridian_operators::SparseMatrix;
use rayon::prelude::*;

/// Pairs whose curvature `sᵀy` is below this fraction of `‖s‖‖y‖` are not kept (the energy is
/// not convex: a pair of negative curvature would make the inverse Hessian indefinite).
const MIN_CURVATURE: f64 = 1e-10;

/// The scale `γ` of the initial inverse Hessian `γ H⁻¹`: 2, for the reason the Anderson step
/// is over-relaxed (`super::MIXING`): `H` majorises the energy's Hessian, most along the soft
/// bending modes. Measured on `testing::anderson_cases` (spokes and rims; disk, capsule, bar:
/// the iteration at which the energy of 50 plain iterations is reached): `γ = 1` (Liu et al.)
/// 16, 18, 19; the usual L-BFGS scaling `sᵀy / yᵀH⁻¹y` 13, 14, 15; 1.5: 12, 14, 13; 2: 12, 11,
/// 13; 2.5: 11, 13, 14; 3: 12, 14, 13; 4: 13, 13, 14.
const INITIAL_SCALE: f64 = 2.0;

/// The L-BFGS history over flattened free-and-fixed vectors (zero on the handles).
pub(crate) struct Lbfgs {
    window: usize,
    prev: Option<(Vec<f64>, Vec<f64>, Vec<f64>)>,
    /// Newest last.
    pairs: VecDeque<Pair>,
}

/// One curvature pair: `s = Δu`, `y = Δg`, `Δp = H⁻¹ y` and `ρ = 1 / sᵀy`.
struct Pair {
    s: Vec<f64>,
    y: Vec<f64>,
    dp: Vec<f64>,
    rho: f64,
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    meridian_mesh_core::par::dot_in_order(a, b)
}

impl Lbfgs {
    pub fn new(window: usize) -> Self {
        Self { window, prev: None, pairs: VecDeque::new() }
    }

    /// Records the point `x` with gradient `g` and preconditioned gradient `p = H⁻¹ g`, and
    /// returns the search direction `−H̃⁻¹ g` of the updated history.
    pub fn direction(&mut self, x: &[f64], g: &[f64], p: &[f64]) -> Vec<f64> {
        if let Some((px, pg, pp)) = self.prev.take() {
            let s: Vec<f64> = x.par_iter().zip(&px).map(|(a, b)| a - b).collect();
            let y: Vec<f64> = g.par_iter().zip(&pg).map(|(a, b)| a - b).collect();
            let sy = dot(&s, &y);
            if sy > MIN_CURVATURE * (dot(&s, &s) * dot(&y, &y)).sqrt() {
                let dp: Vec<f64> = p.par_iter().zip(&pp).map(|(a, b)| a - b).collect();
                if self.pairs.len() == self.window {
                    self.pairs.pop_front();
                }
                self.pairs.push_back(Pair { s, y, dp, rho: 1.0 / sy });
            }
        }
        self.prev = Some((x.to_vec(), g.to_vec(), p.to_vec()));
        // Two-loop recursion: q = g − Σ αᵢ yᵢ, so H⁻¹ q = p − Σ αᵢ Δpᵢ.
        let mut q = g.to_vec();
        let mut r = p.to_vec();
        let mut alpha = vec![0.0; self.pairs.len()];
        for (k, Pair { s, y, dp, rho }) in self.pairs.iter().enumerate().rev() {
            let a = rho * dot(s, &q);
            alpha[k] = a;
            q.par_iter_mut().zip(y).for_each(|(o, v)| *o -= a * v);
            r.par_iter_mut().zip(dp).for_each(|(o, v)| *o -= a * v);
        }
        // The initial inverse Hessian γ H⁻¹ (see `INITIAL_SCALE`).
        r.par_iter_mut().for_each(|v| *v *= INITIAL_SCALE);
        for (k, Pair { s, y, rho, .. }) in self.pairs.iter().enumerate() {
            let b = rho * dot(y, &r);
            let c = alpha[k] - b;
            r.par_iter_mut().zip(s).for_each(|(o, v)| *o += c * v);
        }
        r.par_iter_mut().for_each(|v| *v = -*v);
        r
    }
}

/// `scale · A x` for a symmetric `A` and `n × 3` row-major `x`, rows in `zero` set to 0.
pub(crate) fn sym_product(a: &SparseMatrix, x: &[f64], scale: f64, zero: &[u32]) -> Vec<f64> {
    let sym = a.symbolic();
    let (rows, vals) = (sym.row_idx(), a.val());
    let mut out: Vec<f64> = (0..a.ncols())
        .into_par_iter()
        .flat_map_iter(|j| {
            // Column j of a symmetric matrix is its row j.
            let mut acc = [0.0; 3];
            for p in sym.col_range(j) {
                let i = rows[p] as usize;
                for c in 0..3 {
                    acc[c] += vals[p] * x[3 * i + c];
                }
            }
            acc.map(|v| v * scale)
        })
        .collect();
    for &v in zero {
        out[3 * v as usize..3 * v as usize + 3].fill(0.0);
    }
    out
}
