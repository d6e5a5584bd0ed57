//! Sparse Cholesky with a shared symbolic analysis and cheap refactorisation, for real
//! symmetric and complex Hermitian positive-definite matrices.

use std::sync::{Arc, Mutex, OnceLock};

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::LltError;
use faer::perm::PermRef;
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::linalg::cholesky::{
    CholeskySymbolicParams, LltRef, SymbolicCholesky, SymbolicCholeskyRaw, SymmetricOrdering,
    factorize_symbolic_cholesky,
};
use faer::sparse::{SparseColMat, SparseColMatRef, SymbolicSparseColMat, SymbolicSparseColMatRef};
use faer::{Conj, Mat, MatMut, MatRef, Par, Side};

use super::cholesky::SweepPlan;
use super::cholesky::{FactorScalar, FactorScratch, Scalar, SupernodalNumeric};
use super::{check_finite_mat, check_solution, check_square, nested_dissection, order_last};
use crate::error::{OperatorsError, Result};

/// From this many unknowns on, the factorisation is always supernodal (below, faer chooses).
pub(crate) const SUPERNODAL_MIN_N: usize = 2_000;

/// Right-hand sides below which a supernodal factor is solved by the plain column sweep (from
/// this many on, by faer's blocked solve).
const SWEEP_MAX_COLUMNS: usize = 8;

/// From this many unknowns on, [`FillOrdering::Auto`] is nested dissection.
pub(crate) const ND_MIN_N: usize = 200_000;

/// The fill-reducing ordering of a symbolic analysis.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum FillOrdering {
    /// Nested dissection from 200,000 unknowns on, faer's approximate minimum degree below.
    #[default]
    Auto,
    /// faer's approximate minimum degree.
    Amd,
    /// [`super::nested_dissection`].
    NestedDissection,
}

/// A symbolic Cholesky analysis of one sparsity pattern, cheap to clone and share across threads
/// and solvers (real or complex: the analysis depends only on the pattern).
#[derive(Clone, Debug)]
pub struct SpdSymbolic {
    inner: Arc<SymbolicCholesky<u32>>,
    /// The schedule of the supernodal solve's sweeps (`None` for a simplicial factor).
    plan: Option<Arc<SweepPlan>>,
    /// The supernodal numeric factorisation's scatter map and schedule, built on first use (or
    /// by [`SpdSymbolic::prepare`]).
    numeric: Arc<OnceLock<Option<SupernodalNumeric>>>,
    pattern: Arc<SymbolicSparseColMat<u32>>,
    /// Unknowns ordered last on request ([`SpdSymbolic::with_trailing`]).
    trailing: usize,
}

impl SpdSymbolic {
    /// Analyses the pattern of `a` with [`FillOrdering::Auto`]: nested dissection from 200,000
    /// unknowns, faer's AMD below; supernodal from 2,000 unknowns, faer's choice below. Only
    /// the lower triangle is read.
    ///
    /// # Errors
    /// [`OperatorsError::LengthMismatch`] for a non-square matrix,
    /// [`OperatorsError::NonFinite`] for non-finite values, [`OperatorsError::Resource`] on
    /// allocation failure.
    pub fn new<T: Scalar>(a: &SparseColMat<u32, T>) -> Result<Self> {
        Self::with_ordering(a, FillOrdering::default())
    }

    /// As [`SpdSymbolic::new`], with a chosen fill-reducing ordering.
    ///
    /// # Errors
    /// As [`SpdSymbolic::new`].
    pub fn with_ordering<T: Scalar>(
        a: &SparseColMat<u32, T>,
        ordering: FillOrdering,
    ) -> Result<Self> {
        check_square(a)?;
        let s = Self::from_pattern(Arc::new(a.symbolic().to_owned()?), ordering)?;
        s.prepare();
        Ok(s)
    }

    /// Analyses a square pattern given on its own (for example a
    /// [`super::FreeBlock::pattern`]; only its lower triangle is read), without building the
    /// numeric factorisation's plan yet: [`SpdSymbolic::prepare`] builds it (beside other
    /// work), else the first factorisation does.
    ///
    /// # Errors
    /// [`OperatorsError::LengthMismatch`] for a non-square pattern,
    /// [`OperatorsError::Resource`] on allocation failure.
    pub fn from_pattern(
        pattern: Arc<SymbolicSparseColMat<u32>>,
        ordering: FillOrdering,
    ) -> Result<Self> {
        check_square_pattern(&pattern)?;
        let n = pattern.nrows();
        let perm = match ordering {
            FillOrdering::Amd => None,
            FillOrdering::NestedDissection => Some(nested_dissection(view(&pattern))?),
            FillOrdering::Auto => {
                (n >= ND_MIN_N).then(|| nested_dissection(view(&pattern))).transpose()?
            }
        };
        // faer's own choice keeps mesh Laplacians of ~40k vertices simplicial, but there the
        // supernodal numeric factorisation is about 1.5× faster and, with the sweeps, so are
        // solves. Nested dissection halves the factorisation flops of a 537k-vertex mesh
        // Laplacian (19 G instead of 36 G) but AMD has less fill below ~150k vertices.
        let threshold = match n >= SUPERNODAL_MIN_N {
            true => SupernodalThreshold::FORCE_SUPERNODAL,
            false => SupernodalThreshold::AUTO,
        };
        Self::analyse(pattern, perm, threshold, 0)
    }

    /// As [`SpdSymbolic::from_pattern`], with the unknowns flagged in `last` ordered after all
    /// the others ([`super::order_last`]; the others by [`FillOrdering::Auto`]) and a
    /// supernodal factor at any size, so that the factor's trailing block is their Schur
    /// complement ([`SpdSolver::trailing_schur`]).
    ///
    /// # Errors
    /// As [`SpdSymbolic::from_pattern`], and [`OperatorsError::LengthMismatch`] when `last`
    /// has another length.
    pub fn with_trailing(pattern: Arc<SymbolicSparseColMat<u32>>, last: &[bool]) -> Result<Self> {
        check_square_pattern(&pattern)?;
        let perm = order_last(view(&pattern), last)?;
        let t = last.iter().filter(|&&b| b).count();
        Self::analyse(pattern, Some(perm), SupernodalThreshold::FORCE_SUPERNODAL, t)
    }

    fn analyse(
        pattern: Arc<SymbolicSparseColMat<u32>>,
        perm: Option<(Vec<u32>, Vec<u32>)>,
        threshold: SupernodalThreshold,
        trailing: usize,
    ) -> Result<Self> {
        let n = pattern.nrows();
        let ord = match &perm {
            Some((fwd, inv)) => SymmetricOrdering::Custom(PermRef::new_checked(fwd, inv, n)),
            None => SymmetricOrdering::Amd,
        };
        let inner = factorize_symbolic_cholesky(
            view(&pattern),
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
        Ok(Self {
            inner: Arc::new(inner),
            plan,
            numeric: Arc::new(OnceLock::new()),
            pattern,
            trailing,
        })
    }

    /// Builds the numeric factorisation's plan now (scatter map and parallel schedule of a
    /// supernodal analysis) rather than at the first factorisation: lets a caller run it beside
    /// other work, such as assembling the values. Idempotent and thread-safe.
    pub fn prepare(&self) {
        self.numeric();
    }

    fn numeric(&self) -> Option<&SupernodalNumeric> {
        self.numeric
            .get_or_init(|| SupernodalNumeric::new(&self.inner, view(&self.pattern)))
            .as_ref()
    }

    /// Matrix size.
    pub fn n(&self) -> usize {
        self.inner.nrows()
    }

    /// The analysed pattern.
    pub fn pattern(&self) -> &SymbolicSparseColMat<u32> {
        &self.pattern
    }

    /// The fill-reducing permutation `(forward, inverse)`: row `i` of the factor is row
    /// `forward[i]` of the matrix. `None` when it is the identity.
    pub fn permutation(&self) -> Option<(&[u32], &[u32])> {
        self.inner.perm().map(|p| p.arrays())
    }

    /// How many unknowns [`SpdSymbolic::with_trailing`] ordered last (0 otherwise).
    pub fn trailing(&self) -> usize {
        self.trailing
    }

    /// Whether the factor is supernodal (then [`SpdSolver::trailing_schur`] is available).
    pub fn is_supernodal(&self) -> bool {
        matches!(self.inner.raw(), SymbolicCholeskyRaw::Supernodal(_))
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
    pub fn matches<T>(&self, a: &SparseColMat<u32, T>) -> bool {
        let s = a.symbolic();
        s.nrows() == self.pattern.nrows()
            && s.col_ptr() == self.pattern.col_ptr()
            && s.row_idx() == self.pattern.row_idx()
    }
}

fn check_square_pattern(p: &SymbolicSparseColMat<u32>) -> Result<()> {
    match p.nrows() == p.ncols() {
        true => Ok(()),
        false => Err(OperatorsError::LengthMismatch {
            what: "square pattern columns",
            expected: p.nrows(),
            got: p.ncols(),
        }),
    }
}

/// A numeric sparse Cholesky factorisation `A = LLᴴ` of a real symmetric (`T = f64`) or
/// complex Hermitian (`T = c64`) positive-definite matrix.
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
pub struct SpdSolver<T: Scalar = f64> {
    symbolic: SpdSymbolic,
    l_values: Vec<T>,
    factor_mem: MemBuffer,
    /// Scratch of our supernodal numeric factorisation, kept across refactorisations.
    factor_scratch: FactorScratch<T>,
    /// Scratch of the last solve, reused when not contended.
    solve_mem: Mutex<Option<(usize, MemBuffer)>>,
}

impl<T: Scalar> std::fmt::Debug for SpdSolver<T> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SpdSolver")
            .field("n", &self.symbolic.n())
            .field("factor_nnz", &self.l_values.len())
            .finish()
    }
}

impl<T: Scalar> SpdSolver<T> {
    /// Analyses and factors `a` (lower triangle read).
    ///
    /// # Errors
    /// [`OperatorsError::NotPositiveDefinite`] (indefinite, negative definite or singular),
    /// [`OperatorsError::NonFinite`], [`OperatorsError::LengthMismatch`],
    /// [`OperatorsError::Resource`].
    pub fn new(a: &SparseColMat<u32, T>) -> Result<Self> {
        let symbolic = SpdSymbolic::new(a)?;
        Self::with_symbolic(&symbolic, a)
    }

    /// Factors `a` with an existing analysis of its pattern.
    ///
    /// # Errors
    /// As [`SpdSolver::new`], plus [`OperatorsError::PatternMismatch`] when the pattern differs.
    pub fn with_symbolic(symbolic: &SpdSymbolic, a: &SparseColMat<u32, T>) -> Result<Self> {
        let mut solver = Self::unfactored(symbolic)?;
        solver.refactor(a)?;
        Ok(solver)
    }

    /// Factors the matrix whose stored values, on the analysed pattern
    /// ([`SpdSymbolic::pattern`], lower triangle read), are `values`: a free block assembled
    /// straight into its pattern needs no matrix of its own.
    ///
    /// # Errors
    /// As [`SpdSolver::new`]; [`OperatorsError::LengthMismatch`] when `values` does not
    /// have one value per stored entry.
    pub fn with_values(symbolic: &SpdSymbolic, values: &[T]) -> Result<Self> {
        let mut solver = Self::unfactored(symbolic)?;
        solver.refactor_values(values)?;
        Ok(solver)
    }

    fn unfactored(symbolic: &SpdSymbolic) -> Result<Self> {
        let req = match symbolic.numeric() {
            Some(_) => faer::dyn_stack::StackReq::EMPTY,
            None => symbolic.inner.factorize_numeric_llt_scratch::<T>(Par::Seq, Default::default()),
        };
        let factor_mem = MemBuffer::try_new(req)
            .map_err(|_| OperatorsError::Resource(faer::sparse::FaerError::OutOfMemory))?;
        Ok(Self {
            symbolic: symbolic.clone(),
            l_values: super::factor_values(symbolic.inner.len_val()),
            factor_mem,
            factor_scratch: FactorScratch::default(),
            solve_mem: Mutex::new(None),
        })
    }

    /// Recomputes the numeric factor for new values on the analysed pattern, reusing every
    /// buffer (no symbolic work, no allocation).
    ///
    /// # Errors
    /// [`OperatorsError::PatternMismatch`] when the pattern differs from the analysed one;
    /// [`OperatorsError::NotPositiveDefinite`]; [`OperatorsError::NonFinite`]. After an error
    /// the solver must be refactored before the next solve.
    pub fn refactor(&mut self, a: &SparseColMat<u32, T>) -> Result<()> {
        check_square(a)?;
        if !self.symbolic.matches(a) {
            return Err(OperatorsError::PatternMismatch { what: "the solver" });
        }
        self.factor_checked(a.val())
    }

    /// [`SpdSolver::refactor`] for the stored values of a matrix on the analysed pattern.
    ///
    /// # Errors
    /// As [`SpdSolver::with_values`]. After an error the solver must be refactored before the
    /// next solve.
    pub fn refactor_values(&mut self, values: &[T]) -> Result<()> {
        let nnz = self.symbolic.pattern.row_idx().len();
        if values.len() != nnz {
            return Err(OperatorsError::LengthMismatch {
                what: "values on the analysed pattern",
                expected: nnz,
                got: values.len(),
            });
        }
        if !values.iter().all(|v| FactorScalar::is_finite(*v)) {
            return Err(OperatorsError::NonFinite { what: "matrix values" });
        }
        self.factor_checked(values)
    }

    /// Factors `values` (checked: finite, on the pattern), poisoning the factor on failure so
    /// that a solve after a failed refactorisation cannot return garbage silently.
    fn factor_checked(&mut self, values: &[T]) -> Result<()> {
        let res = self.factor(values);
        if res.is_err() {
            self.l_values.iter_mut().for_each(|v| *v = T::from_re(f64::NAN));
        }
        res
    }

    fn factor(&mut self, values: &[T]) -> Result<()> {
        if let Some(numeric) = self.symbolic.numeric() {
            return numeric.factor_with(
                &self.symbolic.inner,
                values,
                &mut self.l_values,
                &mut self.factor_scratch,
            );
        }
        let a = SparseColMatRef::new(view(&self.symbolic.pattern), values);
        let stack = MemStack::new(&mut self.factor_mem);
        self.symbolic
            .inner
            .factorize_numeric_llt::<T>(
                &mut self.l_values,
                a,
                Side::Lower,
                Default::default(),
                Par::Seq,
                stack,
                Default::default(),
            )
            .map(|_| ())
            .map_err(|LltError::NonPositivePivot { index }| OperatorsError::NotPositiveDefinite {
                pivot: index,
            })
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
        &[T],
        &SweepPlan,
    )> {
        match (self.symbolic.inner.raw(), &self.symbolic.plan) {
            (SymbolicCholeskyRaw::Supernodal(sym), Some(plan)) => {
                Some((sym, self.symbolic.permutation(), &self.l_values, plan))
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

    /// Solves `A X = B` in place for `k` right-hand sides (`B` is `n × k`). A supernodal factor
    /// with fewer than 8 columns is swept by plain loops, independent subtrees of the
    /// elimination tree in parallel (and a right-hand side with few non-zero rows only along
    /// their paths); otherwise faer's solve runs on the calling thread.
    ///
    /// # Errors
    /// [`OperatorsError::LengthMismatch`], [`OperatorsError::NonFinite`] for a non-finite
    /// right-hand side, [`OperatorsError::Singular`] if the solution is not finite.
    pub fn solve_in_place(&self, mut rhs: MatMut<'_, T>) -> Result<()> {
        if rhs.nrows() != self.n() {
            return Err(OperatorsError::LengthMismatch {
                what: "right-hand side rows",
                expected: self.n(),
                got: rhs.nrows(),
            });
        }
        check_finite_mat("right-hand side", rhs.as_ref())?;
        let k = rhs.ncols();
        // The column sweep wins for a few right-hand sides; for many, faer's blocked dense
        // kernels per supernode amortise their call overhead and win.
        if let (true, SymbolicCholeskyRaw::Supernodal(sym), Some(plan)) =
            (k < SWEEP_MAX_COLUMNS, self.symbolic.inner.raw(), &self.symbolic.plan)
        {
            let perm = self.symbolic.permutation();
            T::solve_factor(sym, perm, plan, &self.l_values, rhs.as_mut());
            return check_solution(rhs);
        }
        let llt = LltRef::<'_, u32, T>::new(&self.symbolic.inner, &self.l_values);
        let run = |mem: &mut MemBuffer, rhs: MatMut<'_, T>| {
            llt.solve_in_place_with_conj(Conj::No, rhs, Par::Seq, MemStack::new(mem));
        };
        let req = || self.symbolic.inner.solve_in_place_scratch::<T>(k, Par::Seq);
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
    pub fn solve(&self, rhs: MatRef<'_, T>) -> Result<Mat<T>> {
        let mut x = rhs.to_owned();
        self.solve_in_place(x.as_mut())?;
        Ok(x)
    }
}

impl SpdSolver<f64> {
    fn schur_parts(&self) -> Result<&SupernodalNumeric> {
        self.symbolic.numeric().ok_or_else(|| {
            OperatorsError::InvalidArgument(
                "the trailing Schur complement needs a supernodal factor \
                 (SpdSymbolic::with_trailing)"
                    .into(),
            )
        })
    }

    /// The Schur complement `S = A₂₂ − A₂₁ A₁₁⁻¹ A₁₂` of the last `t` unknowns of the permuted
    /// matrix `P A Pᵀ = [A₁₁ A₁₂; A₂₁ A₂₂]` (their rows are `forward[n − t..n]` of
    /// [`SpdSymbolic::permutation`]; [`SpdSymbolic::with_trailing`] puts chosen unknowns
    /// there), read from the factor: `S = L₂₂ L₂₂ᵀ`. Dense, both triangles. With
    /// [`SpdSolver::solve_in_place_with_schur`] a caller can replace `S`, e.g. by a complex or
    /// low-rank corrected one (LSCM's boundary terms).
    ///
    /// # Errors
    /// [`OperatorsError::InvalidArgument`] for a simplicial factor,
    /// [`OperatorsError::LengthMismatch`] for `t > n`.
    pub fn trailing_schur(&self, t: usize) -> Result<Mat<f64>> {
        self.schur_parts()?.trailing_schur(&self.symbolic.inner, &self.l_values, t)
    }

    /// Solves `M X = B` in place (`rhs` is `n × k`), where `M` is the factored matrix with its
    /// trailing Schur complement ([`SpdSolver::trailing_schur`]) replaced by a matrix `S'` that
    /// `schur` inverts: `schur` receives `W` (`t × k`, rows in the factor's trailing order)
    /// and overwrites it with `S'⁻¹ W`. `schur` solving with `S` itself gives
    /// [`SpdSolver::solve_in_place`]'s solution.
    ///
    /// # Errors
    /// As [`SpdSolver::trailing_schur`], [`OperatorsError::LengthMismatch`] for a
    /// right-hand side of the wrong size, an error of `schur`, [`OperatorsError::Singular`]
    /// for a non-finite solution.
    pub fn solve_in_place_with_schur(
        &self,
        mut rhs: MatMut<'_, f64>,
        t: usize,
        schur: impl FnOnce(MatMut<'_, f64>) -> Result<()>,
    ) -> Result<()> {
        check_finite_mat("right-hand side", rhs.as_ref())?;
        let numeric = self.schur_parts()?;
        numeric.solve_in_place_with_schur(
            &self.symbolic.inner,
            &self.l_values,
            rhs.as_mut(),
            t,
            schur,
        )?;
        check_solution(rhs)
    }
}

/// A view of a stored pattern (`Arc` derefs to it; the inherent `as_ref` gives the view).
fn view(p: &SymbolicSparseColMat<u32>) -> SymbolicSparseColMatRef<'_, u32> {
    p.as_ref()
}
