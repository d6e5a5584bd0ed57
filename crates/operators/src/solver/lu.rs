//! Sparse LU for square systems that are not symmetric positive definite.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::LuError;
use faer::sparse::linalg::lu::{LuRef, NumericLu, SymbolicLu, factorize_symbolic_lu};
use faer::{Conj, Mat, MatMut, MatRef, Par};

use super::{check_solution, check_square};
use crate::error::{OperatorsError, Result};
use crate::pattern::SparseMatrix;

fn oom() -> OperatorsError {
    OperatorsError::Resource(faer::sparse::FaerError::OutOfMemory)
}

/// A sparse LU factorisation with partial pivoting (COLAMD column ordering).
///
/// ```
/// use meridian_operators::{SparseMatrix, solver::LuSolver};
/// use faer::{Mat, sparse::Triplet};
/// // [[0, 1], [1, 0]]: symmetric indefinite, Cholesky would fail.
/// let a = SparseMatrix::try_new_from_triplets(2, 2, &[Triplet::new(0, 1, 1.0), Triplet::new(1, 0, 1.0)]).unwrap();
/// let x = LuSolver::new(&a)?.solve(Mat::from_fn(2, 1, |i, _| i as f64 + 1.0).as_ref())?;
/// assert_eq!((x[(0, 0)], x[(1, 0)]), (2.0, 1.0));
/// # Ok::<(), meridian_operators::OperatorsError>(())
/// ```
pub struct LuSolver {
    symbolic: SymbolicLu<u32>,
    numeric: NumericLu<u32, f64>,
    n: usize,
}

impl std::fmt::Debug for LuSolver {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LuSolver").field("n", &self.n).finish()
    }
}

impl LuSolver {
    /// Analyses and factors `a`.
    ///
    /// # Errors
    /// [`OperatorsError::Singular`] for a structurally singular matrix,
    /// [`OperatorsError::LengthMismatch`], [`OperatorsError::NonFinite`],
    /// [`OperatorsError::Resource`].
    pub fn new(a: &SparseMatrix) -> Result<Self> {
        check_square(a)?;
        let symbolic = factorize_symbolic_lu(a.symbolic(), Default::default())?;
        let mut s = Self { symbolic, numeric: NumericLu::new(), n: a.nrows() };
        s.refactor(a)?;
        Ok(s)
    }

    /// New values on the same pattern: numeric factorisation only.
    ///
    /// # Errors
    /// As [`LuSolver::new`].
    pub fn refactor(&mut self, a: &SparseMatrix) -> Result<()> {
        check_square(a)?;
        if a.nrows() != self.n {
            return Err(OperatorsError::LengthMismatch {
                what: "matrix size",
                expected: self.n,
                got: a.nrows(),
            });
        }
        let req = self.symbolic.factorize_numeric_lu_scratch::<f64>(Par::Seq, Default::default());
        let mut mem = MemBuffer::try_new(req).map_err(|_| oom())?;
        match self.symbolic.factorize_numeric_lu::<f64>(
            &mut self.numeric,
            a.as_ref(),
            Par::Seq,
            MemStack::new(&mut mem),
            Default::default(),
        ) {
            Ok(_) => Ok(()),
            Err(LuError::SymbolicSingular { index }) => Err(OperatorsError::Singular {
                reason: format!("structurally singular at elimination step {index}"),
            }),
            Err(LuError::Generic(e)) => Err(OperatorsError::Resource(e)),
        }
    }

    /// Solves `A X = B` in place.
    ///
    /// # Errors
    /// [`OperatorsError::LengthMismatch`], [`OperatorsError::NonFinite`],
    /// [`OperatorsError::Singular`] when a zero pivot made the solution non-finite.
    pub fn solve_in_place(&self, mut rhs: MatMut<'_, f64>) -> Result<()> {
        if rhs.nrows() != self.n {
            return Err(OperatorsError::LengthMismatch {
                what: "right-hand side rows",
                expected: self.n,
                got: rhs.nrows(),
            });
        }
        super::check_finite_mat("right-hand side", rhs.as_ref())?;
        let req = self.symbolic.solve_in_place_scratch::<f64>(rhs.ncols(), Par::Seq);
        let mut mem = MemBuffer::try_new(req).map_err(|_| oom())?;
        LuRef::new_unchecked(&self.symbolic, &self.numeric).solve_in_place_with_conj(
            Conj::No,
            rhs.as_mut(),
            Par::Seq,
            MemStack::new(&mut mem),
        );
        check_solution(rhs)
    }

    /// Solves `A X = B`.
    ///
    /// # Errors
    /// As [`LuSolver::solve_in_place`].
    pub fn solve(&self, rhs: MatRef<'_, f64>) -> Result<Mat<f64>> {
        let mut x = rhs.to_owned();
        self.solve_in_place(x.as_mut())?;
        Ok(x)
    }
}
