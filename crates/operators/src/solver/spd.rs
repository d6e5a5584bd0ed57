//! Sparse Cholesky with a shared symbolic analysis and cheap refactorisation.

use std::sync::{Arc, Mutex};

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::LltError;
use faer::perm::PermRef;
use faer::sparse::SymbolicSparseColMat;
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::linalg::cholesky::{
    CholeskySymbolicParams, LltRef, SymbolicCholesky, SymbolicCholeskyRaw, SymmetricOrdering,
    factorize_symbolic_cholesky,
};
use faer::{Conj, Mat, MatMut, MatRef, Par, Side};

use super::numeric::{FactorScratch, SupernodalNumeric};
use super::sweep_plan::SweepPlan;
use super::{check_solution, check_square, nested_dissection};
use crate::error::{OperatorsError, Result};
use crate::pattern::SparseMatrix;

/// From this many unknowns on, the factorisation is always supernodal.
pub const SUPERNODAL_MIN_N: usize = 2_000;

/// Right-hand sides up to which a supernodal factor is solved by the plain column sweep.
const SWEEP_MAX_COLUMNS: usize = 8;

/// From this many unknowns on, [`FillOrdering::Auto`] is nested dissection.
pub const ND_MIN_N: usize = 200_000;

/// The fill-reducing ordering of a symbolic analysis.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum FillOrdering {
    /// Nested dissection from [`ND_MIN_N`] unknowns, AMD below.
    #[default]
    Auto,
    /// faer's approximate minimum degree.
    Amd,
    /// [`super::nested_dissection`].
    NestedDissection,
}

/// A symbolic Cholesky analysis of one sparsity pattern, cheap to clone and share across threads
/// and solvers.
#[derive(Clone, Debug)]
pub struct SpdSymbolic {
    inner: Arc<SymbolicCholesky<u32>>,
    /// The schedule of the supernodal solve's sweeps (`None` for a simplicial factor).
    plan: Option<Arc<SweepPlan>>,
    /// The supernodal numeric factorisation's scatter map and schedule.
    numeric: Option<Arc<SupernodalNumeric>>,
    pattern: Arc<SymbolicSparseColMat<u32>>,
}

impl SpdSymbolic {
    /// Analyses the pattern of `a` (AMD ordering; supernodal above [`SUPERNODAL_MIN_N`] unknowns,
    /// simplicial below). Only the lower triangle is read.
    ///
    /// # Errors
    /// [`OperatorsError::DimensionMismatch`] for a non-square matrix,
    /// [`OperatorsError::Resource`] on allocation failure.
    pub fn new(a: &SparseMatrix) -> Result<Self> {
        Self::with_ordering(a, FillOrdering::default())
    }

    /// As [`SpdSymbolic::new`], with a chosen fill-reducing ordering.
    ///
    /// # Errors
    /// As [`SpdSymbolic::new`].
    pub fn with_ordering(a: &SparseMatrix, ordering: FillOrdering) -> Result<Self> {
        check_square(a)?;
        // faer's own choice keeps mesh Laplacians of ~40k vertices simplicial, but there the
        // supernodal numeric factorisation is about 1.5× faster and, with the solve below,
        // so are solves.
        let threshold = if a.nrows() >= SUPERNODAL_MIN_N {
            SupernodalThreshold::FORCE_SUPERNODAL
        } else {
            SupernodalThreshold::AUTO
        };
        // Nested dissection halves the factorisation flops of a 537k-vertex mesh Laplacian
        // (19 G instead of 36 G) but AMD has less fill below ~150k vertices.
        let nd = match ordering {
            FillOrdering::Amd => None,
            FillOrdering::NestedDissection => Some(nested_dissection(a.symbolic().as_ref())?),
            FillOrdering::Auto => (a.nrows() >= ND_MIN_N)
                .then(|| nested_dissection(a.symbolic().as_ref()))
                .transpose()?,
        };
        let ord = match &nd {
            Some((fwd, inv)) => {
                SymmetricOrdering::Custom(PermRef::new_checked(fwd, inv, a.nrows()))
            }
            None => SymmetricOrdering::Amd,
        };
        let inner = factorize_symbolic_cholesky(
            a.symbolic(),
            Side::Lower,
            ord,
            CholeskySymbolicParams {
                supernodal_flop_ratio_threshold: threshold,
                ..Default::default()
            },
        )?;
        let plan = match inner.raw() {
            SymbolicCholeskyRaw::Supernodal(sym) => Some(Arc::new(SweepPlan::new(sym))),
            SymbolicCholeskyRaw::Simplicial(_) => None,
        };
        let numeric = SupernodalNumeric::new(&inner, a.symbolic()).map(Arc::new);
        Ok(Self {
            inner: Arc::new(inner),
            plan,
            numeric,
            pattern: Arc::new(a.symbolic().to_owned()?),
        })
    }

    /// Matrix size.
    pub fn n(&self) -> usize {
        self.inner.nrows()
    }

    /// Whether solves sweep independent subtrees of the elimination tree in parallel.
    pub fn parallel_solve(&self) -> bool {
        self.plan.as_ref().is_some_and(|p| p.parallel())
    }

    /// Multiply-adds of the numeric factorisation (`Σ c²` over the factor's column counts `c`,
    /// supernodes counted as stored).
    pub fn factor_flops(&self) -> f64 {
        match self.inner.raw() {
            SymbolicCholeskyRaw::Supernodal(s) => {
                let (b, e) = (s.supernode_begin(), s.supernode_end());
                let cp = s.col_ptr_for_val();
                (0..s.n_supernodes())
                    .map(|k| {
                        let m = (e[k] - b[k]) as usize;
                        let nr = (cp[k + 1] - cp[k]) as usize / m;
                        (0..m).map(|c| ((nr - c) as f64).powi(2)).sum::<f64>()
                    })
                    .sum()
            }
            SymbolicCholeskyRaw::Simplicial(s) => {
                let cp = s.col_ptr();
                cp.windows(2).map(|w| ((w[1] - w[0]) as f64).powi(2)).sum()
            }
        }
    }

    /// Non-zeros of the Cholesky factor.
    pub fn factor_nnz(&self) -> usize {
        self.inner.len_val()
    }

    /// Whether `a` has exactly the analysed pattern (then [`SpdSolver::with_symbolic`] accepts
    /// it).
    pub fn matches(&self, a: &SparseMatrix) -> bool {
        let s = a.symbolic();
        s.nrows() == self.pattern.nrows()
            && s.col_ptr() == self.pattern.col_ptr()
            && s.row_idx() == self.pattern.row_idx()
    }
}

/// A numeric sparse Cholesky factorisation `A = LLᵀ` of a symmetric positive-definite matrix.
///
/// `Send + Sync`: solves take `&self` and may run from several threads at once.
///
/// ```
/// use meridian_operators::{laplacian::cotan_laplacian, mass, solver::{add_scaled, SpdSolver}};
/// use faer::Mat;
/// let s = meridian_mesh_core::shapes::icosphere(2)?;
/// let (l, m) = (cotan_laplacian(&s)?, mass::full_mass_matrix(&s)?);
/// let mut solver = SpdSolver::new(&add_scaled(&m, &l, -0.1)?)?;
/// let b = Mat::<f64>::from_fn(s.n_vertices(), 3, |i, j| (i + j) as f64);
/// let x = solver.solve(b.as_ref())?;
/// // New values, same pattern: numeric refactorisation only.
/// solver.refactor(&add_scaled(&m, &l, -0.2)?)?;
/// let y = solver.solve(b.as_ref())?;
/// assert!((x[(0, 0)] - y[(0, 0)]).abs() > 0.0);
/// # Ok::<(), meridian_operators::OperatorsError>(())
/// ```
pub struct SpdSolver {
    symbolic: SpdSymbolic,
    l_values: Vec<f64>,
    factor_mem: MemBuffer,
    /// Scratch of our supernodal numeric factorisation, kept across refactorisations.
    factor_scratch: FactorScratch<f64>,
    /// Scratch of the last solve, reused when not contended.
    solve_mem: Mutex<Option<(usize, MemBuffer)>>,
}

impl std::fmt::Debug for SpdSolver {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SpdSolver")
            .field("n", &self.symbolic.n())
            .field("factor_nnz", &self.l_values.len())
            .finish()
    }
}

impl SpdSolver {
    /// Analyses and factors `a` (lower triangle read).
    ///
    /// # Errors
    /// [`OperatorsError::NotPositiveDefinite`] (indefinite, negative definite or singular),
    /// [`OperatorsError::NonFinite`], [`OperatorsError::DimensionMismatch`],
    /// [`OperatorsError::Resource`].
    pub fn new(a: &SparseMatrix) -> Result<Self> {
        let symbolic = SpdSymbolic::new(a)?;
        Self::with_symbolic(&symbolic, a)
    }

    /// Factors `a` with an existing analysis of its pattern.
    ///
    /// # Errors
    /// As [`SpdSolver::new`], plus [`OperatorsError::InvalidArgument`] when the pattern differs.
    pub fn with_symbolic(symbolic: &SpdSymbolic, a: &SparseMatrix) -> Result<Self> {
        let req = match symbolic.numeric {
            Some(_) => faer::dyn_stack::StackReq::EMPTY,
            None => {
                symbolic.inner.factorize_numeric_llt_scratch::<f64>(Par::Seq, Default::default())
            }
        };
        let factor_mem = MemBuffer::try_new(req)
            .map_err(|_| OperatorsError::Resource(faer::sparse::FaerError::OutOfMemory))?;
        let mut solver = Self {
            symbolic: symbolic.clone(),
            l_values: super::factor_values(symbolic.inner.len_val()),
            factor_mem,
            factor_scratch: FactorScratch::default(),
            solve_mem: Mutex::new(None),
        };
        solver.refactor(a)?;
        Ok(solver)
    }

    /// Recomputes the numeric factor for new values on the analysed pattern, reusing every
    /// buffer (no symbolic work, no allocation).
    ///
    /// # Errors
    /// [`OperatorsError::InvalidArgument`] when the pattern differs from the analysed one;
    /// [`OperatorsError::NotPositiveDefinite`]; [`OperatorsError::NonFinite`]. After an error
    /// the solver must be refactored before the next solve.
    pub fn refactor(&mut self, a: &SparseMatrix) -> Result<()> {
        check_square(a)?;
        if !self.symbolic.matches(a) {
            return Err(OperatorsError::InvalidArgument(
                "refactor needs the pattern the solver was analysed with".into(),
            ));
        }
        if let Some(numeric) = &self.symbolic.numeric {
            let res = numeric.factor_with(
                &self.symbolic.inner,
                a.val(),
                &mut self.l_values,
                &mut self.factor_scratch,
            );
            if res.is_err() {
                self.l_values.iter_mut().for_each(|v| *v = f64::NAN);
            }
            return res;
        }
        let stack = MemStack::new(&mut self.factor_mem);
        let res = self.symbolic.inner.factorize_numeric_llt::<f64>(
            &mut self.l_values,
            a.as_ref(),
            Side::Lower,
            Default::default(),
            Par::Seq,
            stack,
            Default::default(),
        );
        match res {
            Ok(_) => Ok(()),
            Err(LltError::NonPositivePivot { index }) => {
                // Poison the factor so that a solve after a failed refactor cannot return
                // garbage silently.
                self.l_values.iter_mut().for_each(|v| *v = f64::NAN);
                Err(OperatorsError::NotPositiveDefinite { pivot: index })
            }
        }
    }

    /// The supernodal structure, permutation (forward, inverse), factor values and sweep plan
    /// (`None` for a simplicial factor).
    #[cfg(test)]
    #[allow(clippy::type_complexity)]
    pub(crate) fn supernodal_parts(
        &self,
    ) -> Option<(
        &faer::sparse::linalg::cholesky::supernodal::SymbolicSupernodalCholesky<u32>,
        Option<(&[u32], &[u32])>,
        &[f64],
        &SweepPlan,
    )> {
        match (self.symbolic.inner.raw(), &self.symbolic.plan) {
            (SymbolicCholeskyRaw::Supernodal(sym), Some(plan)) => {
                Some((sym, self.symbolic.inner.perm().map(|p| p.arrays()), &self.l_values, plan))
            }
            _ => None,
        }
    }

    /// The shared symbolic analysis.
    pub fn symbolic(&self) -> &SpdSymbolic {
        &self.symbolic
    }

    /// Matrix size.
    pub fn n(&self) -> usize {
        self.symbolic.n()
    }

    /// Solves `A X = B` in place for `k` right-hand sides (`B` is `n × k`), sequentially.
    ///
    /// # Errors
    /// [`OperatorsError::DimensionMismatch`], [`OperatorsError::NonFinite`] for a non-finite
    /// right-hand side, [`OperatorsError::Singular`] if the solution is not finite.
    pub fn solve_in_place(&self, mut rhs: MatMut<'_, f64>) -> Result<()> {
        if rhs.nrows() != self.n() {
            return Err(OperatorsError::DimensionMismatch {
                what: "right-hand side rows",
                expected: self.n(),
                got: rhs.nrows(),
            });
        }
        super::check_finite_mat("right-hand side", rhs.as_ref())?;
        let k = rhs.ncols();
        // The column sweep wins for a few right-hand sides; for many, faer's blocked dense
        // kernels per supernode amortise their call overhead and win.
        if let (true, SymbolicCholeskyRaw::Supernodal(sym), Some(plan)) =
            (k < SWEEP_MAX_COLUMNS, self.symbolic.inner.raw(), &self.symbolic.plan)
        {
            let perm = self.symbolic.inner.perm().map(|p| p.arrays());
            super::supernodal::solve(sym, perm, &self.l_values, plan, rhs.as_mut());
            return check_solution(rhs);
        }
        let llt = LltRef::<'_, u32, f64>::new(&self.symbolic.inner, &self.l_values);
        let run = |mem: &mut MemBuffer, rhs: MatMut<'_, f64>| {
            llt.solve_in_place_with_conj(Conj::No, rhs, Par::Seq, MemStack::new(mem));
        };
        let req = || self.symbolic.inner.solve_in_place_scratch::<f64>(k, Par::Seq);
        let alloc = || {
            MemBuffer::try_new(req())
                .map_err(|_| OperatorsError::Resource(faer::sparse::FaerError::OutOfMemory))
        };
        match self.solve_mem.try_lock() {
            Ok(mut guard) => {
                if !matches!(&*guard, Some((kk, _)) if *kk >= k) {
                    *guard = Some((k, alloc()?));
                }
                if let Some((_, mem)) = guard.as_mut() {
                    run(mem, rhs.as_mut());
                }
            }
            // Another thread is solving: use private scratch rather than wait.
            Err(_) => run(&mut alloc()?, rhs.as_mut()),
        }
        check_solution(rhs)
    }

    /// Solves `A X = B`, returning `X`.
    ///
    /// # Errors
    /// As [`SpdSolver::solve_in_place`].
    pub fn solve(&self, rhs: MatRef<'_, f64>) -> Result<Mat<f64>> {
        let mut x = rhs.to_owned();
        self.solve_in_place(x.as_mut())?;
        Ok(x)
    }
}
