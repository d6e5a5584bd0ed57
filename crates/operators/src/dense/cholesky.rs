//! Cholesky factor of a small dense symmetric or Hermitian positive-definite matrix.

use faer::linalg::cholesky::llt::factor::LltError;
use faer::linalg::solvers::{Llt, Solve};
use faer::traits::ComplexField;
use faer::{Mat, MatRef, Side};

use crate::error::{OperatorsError, Result};

/// `A = LLᴴ` of a dense `n × n` Hermitian positive-definite matrix (real symmetric for `f64`),
/// factored once and solved for any number of right-hand sides. Only the lower triangle of `A`
/// is read.
///
/// For blocks of a few hundred unknowns (a Schur complement, a small Gram matrix); sparse
/// systems go through [`crate::solver::SpdSolver`].
///
/// ```
/// use meridian_operators::dense::DenseCholesky;
/// use meridian_operators::faer::{Mat, c64};
/// let a = Mat::<c64>::from_fn(2, 2, |i, j| match (i, j) {
///     (0, 0) => c64::new(4.0, 0.0),
///     (1, 1) => c64::new(3.0, 0.0),
///     (1, 0) => c64::new(1.0, 1.0),
///     _ => c64::new(1.0, -1.0),
/// });
/// let chol = DenseCholesky::new(a.as_ref())?;
/// let b = Mat::<c64>::from_fn(2, 1, |i, _| c64::new(i as f64, 1.0));
/// let x = chol.solve(b.as_ref())?;
/// let r = &a * &x - &b;
/// assert!(r.norm_l2() < 1e-12);
/// # Ok::<(), meridian_operators::OperatorsError>(())
/// ```
pub struct DenseCholesky<T: ComplexField> {
    llt: Llt<T>,
    n: usize,
}

impl<T: ComplexField> DenseCholesky<T> {
    /// Factors `a`.
    ///
    /// # Errors
    /// [`OperatorsError::LengthMismatch`] for a matrix that is not square,
    /// [`OperatorsError::NonFinite`] for a non-finite entry of the lower triangle,
    /// [`OperatorsError::NotPositiveDefinite`] (with the failing row) when it is not positive
    /// definite.
    pub fn new(a: MatRef<'_, T>) -> Result<Self> {
        let n = a.nrows();
        if a.ncols() != n {
            return Err(OperatorsError::LengthMismatch {
                what: "columns of the dense Hermitian matrix",
                expected: n,
                got: a.ncols(),
            });
        }
        let finite = (0..n).all(|j| (j..n).all(|i| T::is_finite_impl(&a[(i, j)])));
        if !finite {
            return Err(OperatorsError::NonFinite { what: "dense Hermitian matrix" });
        }
        let llt = a.llt(Side::Lower).map_err(|e| match e {
            LltError::NonPositivePivot { index } => {
                OperatorsError::NotPositiveDefinite { pivot: index }
            }
        })?;
        Ok(Self { llt, n })
    }

    /// Order of the factored matrix.
    pub fn dim(&self) -> usize {
        self.n
    }

    /// `A⁻¹ B` for an `n × k` right-hand side.
    ///
    /// # Errors
    /// [`OperatorsError::LengthMismatch`] when `b` does not have `n` rows.
    pub fn solve(&self, b: MatRef<'_, T>) -> Result<Mat<T>> {
        if b.nrows() != self.n {
            return Err(OperatorsError::LengthMismatch {
                what: "rows of the right-hand side",
                expected: self.n,
                got: b.nrows(),
            });
        }
        Ok(self.llt.solve(b))
    }
}

#[cfg(test)]
mod tests {
    use faer::{Mat, c64};

    use super::*;

    #[test]
    fn solves_a_real_spd_system_and_refuses_bad_ones() {
        // A = MᵀM + I is SPD.
        let m = Mat::<f64>::from_fn(5, 5, |i, j| ((i * 7 + j * 3) % 5) as f64 - 2.0);
        let a = m.transpose() * &m + Mat::<f64>::identity(5, 5);
        let b = Mat::<f64>::from_fn(5, 2, |i, j| (i + 2 * j) as f64);
        let x = DenseCholesky::new(a.as_ref()).unwrap().solve(b.as_ref()).unwrap();
        assert!((&a * &x - &b).norm_l2() < 1e-10);

        let indefinite = Mat::<f64>::from_fn(2, 2, |i, j| if i == j { 1.0 } else { 2.0 });
        assert!(matches!(
            DenseCholesky::new(indefinite.as_ref()),
            Err(OperatorsError::NotPositiveDefinite { pivot: 1 })
        ));
        let rect = Mat::<f64>::zeros(2, 3);
        assert!(matches!(
            DenseCholesky::new(rect.as_ref()),
            Err(OperatorsError::LengthMismatch { .. })
        ));
        let mut nan = Mat::<f64>::identity(2, 2);
        nan[(1, 0)] = f64::NAN;
        assert!(matches!(DenseCholesky::new(nan.as_ref()), Err(OperatorsError::NonFinite { .. })));
        let chol = DenseCholesky::new(Mat::<f64>::identity(3, 3).as_ref()).unwrap();
        assert_eq!(chol.dim(), 3);
        assert!(matches!(
            chol.solve(Mat::<f64>::zeros(2, 1).as_ref()),
            Err(OperatorsError::LengthMismatch { expected: 3, got: 2, .. })
        ));
    }

    #[test]
    fn solves_a_complex_hermitian_system() {
        let n = 4;
        let m =
            Mat::<c64>::from_fn(n, n, |i, j| c64::new((i + j) as f64 * 0.3, i as f64 - j as f64));
        let a = m.adjoint() * &m + Mat::<c64>::identity(n, n);
        let b = Mat::<c64>::from_fn(n, 1, |i, _| c64::new(1.0, i as f64));
        let x = DenseCholesky::new(a.as_ref()).unwrap().solve(b.as_ref()).unwrap();
        assert!((&a * &x - &b).norm_l2() < 1e-10);
    }
}
