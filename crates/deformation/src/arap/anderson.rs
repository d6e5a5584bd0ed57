//! Anderson acceleration of a fixed-point iteration `x ← G(x)` (Walker & Ni 2011; Peng et al.
//! 2018 for geometry): the coefficients `θ` combine the last `m + 1` iterates so that the
//! combined residual `f̄ = f − Σ θ_j Δf_j` (`f = G(x) − x`) is smallest in the least-squares
//! sense, and the next point is `x̄ + β f̄` with `x̄ = x − Σ θ_j Δx_j` and mixing `β` (Walker &
//! Ni's general form; `β = 1` is the combination of images `G(x) − Σ θ_j ΔG_j`).

use meridian_mesh_core::nalgebra::{DMatrix, DVector};

/// Singular values of the residual-difference Gram matrix below this fraction of the largest
/// are dropped: near-parallel differences (a stalled iteration) would otherwise blow the
/// coefficients up.
const RCOND: f64 = 1e-10;

/// The history of an Anderson iteration over vectors of one length.
pub(crate) struct Anderson {
    window: usize,
    /// The mixing `β` of the next point `x̄ + β f̄`.
    mixing: f64,
    prev_x: Vec<f64>,
    prev_f: Vec<f64>,
    /// Differences of points, newest last.
    dx: Vec<Vec<f64>>,
    /// Differences of residuals, newest last.
    df: Vec<Vec<f64>>,
}

impl Anderson {
    /// An empty history keeping `window` differences, next points `x̄ + mixing · f̄`.
    pub fn new(window: usize, mixing: f64) -> Self {
        Self {
            window,
            mixing,
            prev_x: Vec::new(),
            prev_f: Vec::new(),
            dx: Vec::new(),
            df: Vec::new(),
        }
    }

    /// Records the image `g = G(x)` of the current point `x` and returns the accelerated next
    /// point, `None` while the history is empty (the next point is then `g` itself).
    pub fn step(&mut self, x: &[f64], g: &[f64]) -> Option<Vec<f64>> {
        let f: Vec<f64> = g.iter().zip(x).map(|(a, b)| a - b).collect();
        if !self.prev_x.is_empty() {
            if self.dx.len() == self.window {
                self.dx.remove(0);
                self.df.remove(0);
            }
            self.dx.push(x.iter().zip(&self.prev_x).map(|(a, b)| a - b).collect());
            self.df.push(f.iter().zip(&self.prev_f).map(|(a, b)| a - b).collect());
        }
        self.prev_x = x.to_vec();
        self.prev_f = f;
        let m = self.df.len();
        if m == 0 {
            return None;
        }
        let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
        let gram = DMatrix::from_fn(m, m, |i, j| dot(&self.df[i], &self.df[j]));
        let rhs = DVector::from_fn(m, |i, _| dot(&self.df[i], &self.prev_f));
        let svd = gram.svd(true, true);
        let cut = RCOND * svd.singular_values.max();
        let theta = svd.solve(&rhs, cut).ok()?;
        // x̄ + β f̄, accumulated term by term: x + β f − Σ θ_j (Δx_j + β Δf_j).
        let beta = self.mixing;
        let mut out: Vec<f64> = x.iter().zip(&self.prev_f).map(|(a, b)| a + beta * b).collect();
        for (k, (dxk, dfk)) in self.dx.iter().zip(&self.df).enumerate() {
            let t = theta[k];
            if t.is_finite() {
                out.iter_mut()
                    .zip(dxk.iter().zip(dfk))
                    .for_each(|(o, (a, b))| *o -= t * (a + beta * b));
            }
        }
        Some(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// On a linear contraction `G(x) = A x + b` Anderson with a window as large as the
    /// dimension converges in about dimension + 1 steps, plain iteration far slower, with the
    /// plain mixing and with ARAP's over-relaxed one.
    #[test]
    fn accelerates_a_linear_contraction() {
        for beta in [1.0, crate::arap::MIXING] {
            accelerates_with(beta);
        }
    }

    fn accelerates_with(beta: f64) {
        let a = [[0.95, 0.02, 0.0], [0.0, 0.9, 0.03], [0.01, 0.0, 0.97]];
        let b = [1.0, -2.0, 0.5];
        let g = |x: &[f64]| -> Vec<f64> {
            (0..3).map(|i| (0..3).map(|j| a[i][j] * x[j]).sum::<f64>() + b[i]).collect()
        };
        let mut aa = Anderson::new(3, beta);
        let mut x = vec![0.0; 3];
        for _ in 0..6 {
            let gx = g(&x);
            x = aa.step(&x, &gx).unwrap_or(gx);
        }
        let r: f64 = g(&x).iter().zip(&x).map(|(p, q)| (p - q).abs()).sum();
        let mut y = vec![0.0; 3];
        for _ in 0..6 {
            y = g(&y);
        }
        let ry: f64 = g(&y).iter().zip(&y).map(|(p, q)| (p - q).abs()).sum();
        assert!(r < 1e-8 && ry > 1e-2, "mixing {beta}: anderson {r}, plain {ry}");
    }
}
