//! A symmetric (or Hermitian) positive-definite system with fixed values on chosen rows.
//!
//! `A x = b` with `x[known] = y` given: the free rows solve `A_ff x_f = b_f − A_fk y`. The free
//! block is cut from `A`'s pattern once ([`FreeBlock::from_pattern`]), analysed once, and
//! factored; [`FixedSystem::refactor`] takes new values on the same pattern (a numeric
//! refactorisation), [`FixedSystem::solve`] any number of right-hand sides and fixed values.
//! [`super::MinQuadWithFixed`] is this block for quadratic energies (with `b → −b`), plus
//! linear equalities.

use faer::sparse::SparseColMat;
use faer::{Mat, MatRef};

use super::cholesky::Scalar;
use super::{FillOrdering, FreeBlock, SpdSolver, SpdSymbolic, check_finite_mat, check_square};
use crate::error::{OperatorsError, Result};

/// A factored fixed-value system (see the module docs).
///
/// ```
/// use meridian_operators::{laplacian::cotan_laplacian, mass, solver::{add_scaled, FixedSystem}};
/// use faer::Mat;
/// // One implicit smoothing step (M − tL) x′ = M x with two vertices held in place.
/// let s = meridian_mesh_core::shapes::icosphere(2)?;
/// let (l, m) = (cotan_laplacian(&s)?, mass::mass_matrix(&s, mass::MassKind::Voronoi)?);
/// let a = add_scaled(&m, &l, -0.01)?;
/// let system = FixedSystem::new(&a, &[3, 17])?;
/// let x = Mat::<f64>::from_fn(s.n_vertices(), 3, |i, j| s.positions()[i][j]);
/// let y = Mat::<f64>::from_fn(2, 3, |p, j| x[([3, 17][p], j)]);
/// let smoothed = system.solve((&m * &x).as_ref(), y.as_ref())?;
/// assert_eq!(smoothed[(17, 2)], x[(17, 2)]);
/// # Ok::<(), meridian_operators::OperatorsError>(())
/// ```
pub struct FixedSystem<T: Scalar = f64> {
    /// The fixed rows, in the caller's order (the rows of `y`).
    known: Vec<u32>,
    block: FreeBlock,
    /// `A_fk`'s stored entries: (local free row, position in `known`, index among `A`'s
    /// stored values).
    coupling: Vec<(u32, u32, u32)>,
    /// Their values.
    coupling_values: Vec<T>,
    /// `None` when every row is fixed.
    solver: Option<SpdSolver<T>>,
}

impl<T: Scalar> std::fmt::Debug for FixedSystem<T> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FixedSystem")
            .field("n", &self.block.n())
            .field("n_known", &self.known.len())
            .finish()
    }
}

impl<T: Scalar> FixedSystem<T> {
    /// Cuts the free block of `a` (symmetric or Hermitian, both triangles stored) for the
    /// fixed rows `known` (distinct), analyses and factors it.
    ///
    /// # Errors
    /// [`OperatorsError::InvalidIndex`] for an out-of-range or repeated known row,
    /// [`OperatorsError::LengthMismatch`] for a non-square matrix,
    /// [`OperatorsError::NonFinite`], [`OperatorsError::NotPositiveDefinite`] when `A_ff` is
    /// not positive definite, [`OperatorsError::Resource`].
    pub fn new(a: &SparseColMat<u32, T>, known: &[u32]) -> Result<Self> {
        check_square(a)?;
        let n = a.nrows();
        let is_known = known_flags(n, known)?;
        let block = FreeBlock::from_pattern(a.symbolic(), &is_known)?;
        let mut position = vec![u32::MAX; n];
        for (p, &k) in known.iter().enumerate() {
            position[k as usize] = p as u32;
        }
        let cp = a.symbolic().col_ptr();
        let mut coupling = Vec::new();
        for (j, &p) in position.iter().enumerate() {
            if p == u32::MAX {
                continue;
            }
            let start = cp[j] as usize;
            for (q, &i) in a.symbolic().row_idx_of_col_raw(j).iter().enumerate() {
                if let Some(r) = block.local(i as usize) {
                    let at = u32::try_from(start + q)
                        .map_err(|_| OperatorsError::TooLarge { nnz: start + q })?;
                    coupling.push((r, p, at));
                }
            }
        }
        let coupling_values = coupling.iter().map(|&(_, _, at)| a.val()[at as usize]).collect();
        let solver = match block.is_empty() {
            true => None,
            false => {
                let symbolic =
                    SpdSymbolic::from_pattern(block.pattern().clone(), FillOrdering::Auto)?;
                Some(SpdSolver::with_values(&symbolic, &block.gather(a)?)?)
            }
        };
        Ok(Self { known: known.to_vec(), block, coupling, coupling_values, solver })
    }

    /// New values on the pattern `a` was analysed with: a numeric refactorisation only.
    ///
    /// # Errors
    /// [`OperatorsError::PatternMismatch`] for another pattern, [`OperatorsError::NonFinite`],
    /// [`OperatorsError::NotPositiveDefinite`]. After an error the system must be refactored
    /// before the next solve.
    pub fn refactor(&mut self, a: &SparseColMat<u32, T>) -> Result<()> {
        check_square(a)?;
        let values = self.block.gather(a)?;
        for (c, &(_, _, at)) in self.coupling_values.iter_mut().zip(&self.coupling) {
            *c = a.val()[at as usize];
        }
        match &mut self.solver {
            Some(s) => s.refactor_values(&values),
            None => Ok(()),
        }
    }

    /// Solves `A x = rhs` on the free rows with `x = y` on the known ones, for `k` columns:
    /// `rhs` is `n × k` (its known rows are not read), `y` is `|known| × k` in the order of
    /// `known`. Returns the full `n × k` solution.
    ///
    /// # Errors
    /// [`OperatorsError::LengthMismatch`], [`OperatorsError::NonFinite`],
    /// [`OperatorsError::Singular`] for a non-finite solution.
    pub fn solve(&self, rhs: MatRef<'_, T>, y: MatRef<'_, T>) -> Result<Mat<T>> {
        let (n, k) = (self.block.n(), rhs.ncols());
        dimension("right-hand side rows", n, rhs.nrows())?;
        dimension("fixed value rows", self.known.len(), y.nrows())?;
        dimension("fixed value columns", k, y.ncols())?;
        check_finite_mat("fixed values", y)?;
        let free = self.block.free();
        let mut xf = Mat::<T>::from_fn(free.len(), k, |r, j| rhs[(free[r] as usize, j)]);
        for (&(r, p, _), &v) in self.coupling.iter().zip(&self.coupling_values) {
            for j in 0..k {
                let t = xf[(r as usize, j)];
                xf[(r as usize, j)] = t.minus(T::ZERO.mul_acc::<false>(v, y[(p as usize, j)]));
            }
        }
        if let Some(s) = &self.solver {
            s.solve_in_place(xf.as_mut())?;
        }
        let mut x = Mat::<T>::zeros(n, k);
        for j in 0..k {
            for (r, &i) in free.iter().enumerate() {
                x[(i as usize, j)] = xf[(r, j)];
            }
            for (p, &i) in self.known.iter().enumerate() {
                x[(i as usize, j)] = y[(p, j)];
            }
        }
        Ok(x)
    }

    /// Number of rows.
    pub fn n(&self) -> usize {
        self.block.n()
    }

    /// The fixed rows, in the order of the fixed values.
    pub fn known(&self) -> &[u32] {
        &self.known
    }

    /// The free rows and the free block's pattern.
    pub fn block(&self) -> &FreeBlock {
        &self.block
    }

    /// The factorisation of the free block (`None` when every row is fixed).
    pub fn solver(&self) -> Option<&SpdSolver<T>> {
        self.solver.as_ref()
    }
}

/// Which of `n` rows `known` fixes.
///
/// # Errors
/// [`OperatorsError::InvalidIndex`] for an out-of-range or repeated row.
pub(super) fn known_flags(n: usize, known: &[u32]) -> Result<Vec<bool>> {
    let mut is_known = vec![false; n];
    for &k in known {
        let ki = k as usize;
        if ki >= n || is_known[ki] {
            return Err(OperatorsError::InvalidIndex { what: "known rows", index: ki, len: n });
        }
        is_known[ki] = true;
    }
    Ok(is_known)
}

fn dimension(what: &'static str, expected: usize, got: usize) -> Result<()> {
    match expected == got {
        true => Ok(()),
        false => Err(OperatorsError::LengthMismatch { what, expected, got }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::c64;
    use faer::linalg::solvers::Solve;
    use faer::sparse::Triplet;

    /// A symmetric positive-definite band matrix (`f64`) or its Hermitian counterpart with an
    /// imaginary off-diagonal (`c64`), both triangles stored.
    fn band<T: Scalar>(n: usize, value: impl Fn(usize, usize) -> T) -> SparseColMat<u32, T> {
        let mut t = Vec::new();
        for i in 0..n {
            for j in i.saturating_sub(2)..(i + 3).min(n) {
                t.push(Triplet::new(i as u32, j as u32, value(i, j)));
            }
        }
        SparseColMat::try_new_from_triplets(n, n, &t).unwrap()
    }

    fn real(i: usize, j: usize) -> f64 {
        match i.abs_diff(j) {
            0 => 4.0 + (i % 3) as f64,
            1 => -1.0,
            _ => 0.3,
        }
    }

    fn complex(i: usize, j: usize) -> c64 {
        let im = match i.cmp(&j) {
            std::cmp::Ordering::Less => 0.4,
            std::cmp::Ordering::Greater => -0.4,
            std::cmp::Ordering::Equal => 0.0,
        };
        c64::new(real(i, j), if i.abs_diff(j) == 1 { im } else { 0.0 })
    }

    /// The dense reference: `A_ff x_f = b_f − A_fk y`.
    fn dense<T: Scalar>(a: &SparseColMat<u32, T>, known: &[u32], b: &Mat<T>, y: &Mat<T>) -> Mat<T> {
        let n = a.nrows();
        let ad = a.to_dense();
        let free: Vec<usize> = (0..n).filter(|i| !known.contains(&(*i as u32))).collect();
        let aff = Mat::<T>::from_fn(free.len(), free.len(), |i, j| ad[(free[i], free[j])]);
        let rhs = Mat::<T>::from_fn(free.len(), b.ncols(), |i, c| {
            let mut v = b[(free[i], c)];
            for (p, &kk) in known.iter().enumerate() {
                v = v.minus(T::ZERO.mul_acc::<false>(ad[(free[i], kk as usize)], y[(p, c)]));
            }
            v
        });
        let xf = aff.full_piv_lu().solve(&rhs);
        let mut x = Mat::<T>::zeros(n, b.ncols());
        for c in 0..b.ncols() {
            for (r, &i) in free.iter().enumerate() {
                x[(i, c)] = xf[(r, c)];
            }
            for (p, &i) in known.iter().enumerate() {
                x[(i as usize, c)] = y[(p, c)];
            }
        }
        x
    }

    fn max_error<T: Scalar>(x: &Mat<T>, r: &Mat<T>) -> f64 {
        let mut e = 0.0f64;
        for j in 0..x.ncols() {
            for i in 0..x.nrows() {
                e = e.max(x[(i, j)].minus(r[(i, j)]).abs2().sqrt());
            }
        }
        e
    }

    fn check<T: Scalar>(value: impl Fn(usize, usize) -> T + Copy, sample: impl Fn(f64) -> T) {
        let n = 40;
        let a = band(n, value);
        let known = [31u32, 0, 7];
        let mut system = FixedSystem::new(&a, &known).unwrap();
        // Several right-hand sides at once.
        let b = Mat::<T>::from_fn(n, 3, |i, j| sample((i as f64 * 0.37 + j as f64).sin()));
        let y = Mat::<T>::from_fn(3, 3, |p, j| sample(p as f64 - 0.5 * j as f64));
        let x = system.solve(b.as_ref(), y.as_ref()).unwrap();
        let e = max_error(&x, &dense(&a, &known, &b, &y));
        assert!(e < 1e-12, "{e:e}");
        for (p, &kk) in known.iter().enumerate() {
            assert_eq!(x[(kk as usize, 1)].minus(y[(p, 1)]).abs2(), 0.0);
        }
        // New values on the same pattern: refactor, then the new system's answer.
        let a2 = band(n, |i, j| value(i, j).scale(if i == j { 2.0 } else { 1.0 }));
        system.refactor(&a2).unwrap();
        let x2 = system.solve(b.as_ref(), y.as_ref()).unwrap();
        let e2 = max_error(&x2, &dense(&a2, &known, &b, &y));
        assert!(e2 < 1e-12, "{e2:e}");
    }

    #[test]
    fn real_fixed_systems_match_a_dense_solve_before_and_after_a_refactor() {
        check::<f64>(real, |x| x);
    }

    #[test]
    fn hermitian_fixed_systems_match_a_dense_solve_before_and_after_a_refactor() {
        check::<c64>(complex, |x| c64::new(x, 0.5 * x));
    }

    #[test]
    fn bad_input_is_a_typed_error() {
        let a = band(10, real);
        assert!(matches!(
            FixedSystem::new(&a, &[3, 3]),
            Err(OperatorsError::InvalidIndex { index: 3, .. })
        ));
        assert!(matches!(
            FixedSystem::new(&a, &[10]),
            Err(OperatorsError::InvalidIndex { index: 10, .. })
        ));
        let indefinite = band(10, |i, j| if i == j { -1.0 } else { 0.1 });
        assert!(matches!(
            FixedSystem::new(&indefinite, &[0]),
            Err(OperatorsError::NotPositiveDefinite { .. })
        ));
        let mut s = FixedSystem::new(&a, &[0, 1]).unwrap();
        let b = Mat::<f64>::zeros(9, 1);
        let y = Mat::<f64>::zeros(2, 1);
        assert!(matches!(
            s.solve(b.as_ref(), y.as_ref()),
            Err(OperatorsError::LengthMismatch { .. })
        ));
        let b = Mat::<f64>::zeros(10, 1);
        let y = Mat::<f64>::from_fn(2, 1, |_, _| f64::NAN);
        assert!(matches!(s.solve(b.as_ref(), y.as_ref()), Err(OperatorsError::NonFinite { .. })));
        // Another pattern cannot be refactored.
        assert!(s.refactor(&band(10, |i, j| if i == j { 3.0 } else { 0.0 })).is_ok());
        let other = SparseColMat::<u32, f64>::try_new_from_triplets(
            10,
            10,
            &(0..10u32).map(|i| Triplet::new(i, i, 1.0)).collect::<Vec<_>>(),
        )
        .unwrap();
        assert!(matches!(s.refactor(&other), Err(OperatorsError::PatternMismatch { .. })));
        // Every row fixed: the solution is the fixed values.
        let all = FixedSystem::new(&a, &(0..10).collect::<Vec<u32>>()).unwrap();
        let y = Mat::<f64>::from_fn(10, 1, |i, _| i as f64);
        let x = all.solve(b.as_ref(), y.as_ref()).unwrap();
        assert_eq!(x[(4, 0)], 4.0);
    }
}
