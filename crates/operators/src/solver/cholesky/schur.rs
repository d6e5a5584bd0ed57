//! The trailing Schur complement of a real factor, and solves with it replaced.

use faer::sparse::linalg::cholesky::SymbolicCholesky;
use faer::{Mat, MatMut, MatRef};

use super::*;
use crate::error::{OperatorsError, Result};

impl SupernodalNumeric {
    /// The Schur complement `S = A₂₂ − A₂₁ A₁₁⁻¹ A₁₂` of the last `t` unknowns of the permuted
    /// matrix `P A Pᵀ = [A₁₁ A₁₂; A₂₁ A₂₂]` (`A₂₂` is `t × t`; its rows are the original rows
    /// `fwd[n − t..n]` of `symbolic.perm()`), from the real factor `l`: `S = L₂₂ L₂₂ᵀ`. Dense,
    /// both triangles. With [`SupernodalNumeric::solve_in_place_with_schur`] it lets a caller
    /// replace `S` (a real factor with a complex or low-rank trailing correction).
    ///
    /// # Errors
    /// [`OperatorsError::LengthMismatch`] for a factor of the wrong size or `t > n`.
    pub fn trailing_schur(
        &self,
        symbolic: &SymbolicCholesky<u32>,
        l: &[f64],
        t: usize,
    ) -> Result<Mat<f64>> {
        let l22 = self.trailing_factor(symbolic, l, t)?;
        Ok(&l22 * l22.transpose())
    }

    /// Solves `M X = B` in place (`rhs` is `n × k`), where `M` is the factored matrix `A` with
    /// its trailing Schur complement (see [`SupernodalNumeric::trailing_schur`]) replaced by a
    /// matrix `S'` that `schur` inverts: `schur` receives `W` (`t × k`, rows in the factor's
    /// trailing order) and overwrites it with `S'⁻¹ W`. In block form `M = A + Pᵀ [0 0; 0 S' − S] P`:
    /// the leading block is eliminated with the factor, the trailing unknowns solved by
    /// `schur`, and the leading ones recovered with the factor again. `schur` solving with `S`
    /// itself gives [`SupernodalNumeric::solve_in_place`]'s solution.
    ///
    /// # Errors
    /// [`OperatorsError::LengthMismatch`] for a factor or right-hand side of the wrong size
    /// or `t > n`; an error of `schur`.
    pub fn solve_in_place_with_schur(
        &self,
        symbolic: &SymbolicCholesky<u32>,
        l: &[f64],
        rhs: MatMut<'_, f64>,
        t: usize,
        schur: impl FnOnce(MatMut<'_, f64>) -> Result<()>,
    ) -> Result<()> {
        check_length("right-hand side rows", self.n, rhs.nrows())?;
        let l22 = self.trailing_factor(symbolic, l, t)?;
        let f = self.structure(symbolic, l, l.len())?;
        let perm = symbolic.perm().map(|p| p.arrays());
        let n = self.n;
        let factor = super::sweeps_real::Factor { symbolic: f.sym, values: l };
        super::sweeps_real::solve_with(&factor, perm, &self.plan, rhs, |x, k| {
            // After the forward sweep the trailing rows hold L₂₂⁻¹ W; the backward sweep
            // starts by applying L₂₂⁻ᵀ to them.
            let tail = &mut x[(n - t) * k..];
            let y = MatRef::from_row_major_slice(&*tail, t, k);
            let mut w = &l22 * y;
            schur(w.as_mut())?;
            let back = l22.transpose() * &w;
            for (i, row) in tail.chunks_exact_mut(k).enumerate() {
                for (j, v) in row.iter_mut().enumerate() {
                    *v = back[(i, j)];
                }
            }
            Ok(())
        })
    }

    /// Rows and columns `n − t..n` of the real factor `l`, dense lower-triangular.
    pub(super) fn trailing_factor(
        &self,
        symbolic: &SymbolicCholesky<u32>,
        l: &[f64],
        t: usize,
    ) -> Result<Mat<f64>> {
        let f = self.structure(symbolic, l, l.len())?;
        if t > self.n {
            return Err(OperatorsError::LengthMismatch {
                what: "trailing block size",
                expected: self.n,
                got: t,
            });
        }
        Ok(super::sweeps_real::trailing_block(f.sym, l, t))
    }
}
