//! Anderson acceleration of a fixed-point iteration `x ← G(x)` (Walker & Ni 2011; Peng et al.
//! 2018 for geometry): the next point is the combination of the last `m + 1` images `G(x_j)`
//! whose combined residual `G(x) − x` is smallest in the least-squares sense.

use meridian_mesh_core::nalgebra::{DMatrix, DVector};

/// Singular values of the residual-difference Gram matrix below this fraction of the largest
/// are dropped: near-parallel differences (a stalled iteration) would otherwise blow the
/// coefficients up.
const RCOND: f64 = 1e-10;

/// The history of an Anderson iteration over vectors of one length.
pub(crate) struct Anderson {
    window: usize,
    prev_g: Vec<f64>,
    prev_f: Vec<f64>,
    /// Differences of images, newest last.
    dg: Vec<Vec<f64>>,
    /// Differences of residuals, newest last.
    df: Vec<Vec<f64>>,
}

impl Anderson {
    pub fn new(window: usize) -> Self {
        Self { window, prev_g: Vec::new(), prev_f: Vec::new(), dg: Vec::new(), df: Vec::new() }
    }

    /// Records the image `g = G(x)` of the current point `x` and returns the accelerated next
    /// point, `None` while the history is empty (the next point is then `g` itself).
    pub fn step(&mut self, x: &[f64], g: &[f64]) -> Option<Vec<f64>> {
        let f: Vec<f64> = g.iter().zip(x).map(|(a, b)| a - b).collect();
        if !self.prev_g.is_empty() {
            if self.dg.len() == self.window {
                self.dg.remove(0);
                self.df.remove(0);
            }
            self.dg.push(g.iter().zip(&self.prev_g).map(|(a, b)| a - b).collect());
            self.df.push(f.iter().zip(&self.prev_f).map(|(a, b)| a - b).collect());
        }
        self.prev_g = g.to_vec();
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
        let mut out = g.to_vec();
        for (k, dgk) in self.dg.iter().enumerate() {
            let t = theta[k];
            if t.is_finite() {
                out.iter_mut().zip(dgk).for_each(|(o, d)| *o -= t * d);
            }
        }
        Some(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// On a linear contraction `G(x) = A x + b` Anderson with a window as large as the
    /// dimension converges in about dimension + 1 steps, plain iteration far slower.
    #[test]
    fn accelerates_a_linear_contraction() {
        let a = [[0.95, 0.02, 0.0], [0.0, 0.9, 0.03], [0.01, 0.0, 0.97]];
        let b = [1.0, -2.0, 0.5];
        let g = |x: &[f64]| -> Vec<f64> {
            (0..3).map(|i| (0..3).map(|j| a[i][j] * x[j]).sum::<f64>() + b[i]).collect()
        };
        let mut aa = Anderson::new(3);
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
        assert!(r < 1e-8 && ry > 1e-2, "anderson {r}, plain {ry}");
    }
}
