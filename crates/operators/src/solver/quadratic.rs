//! libigl's `min_quad_with_fixed`: a quadratic energy with fixed values and linear equalities.
//!
//! Minimise `½ xᵀ A x + xᵀ b` over `x ∈ ℝⁿ` (column by column for `n × k` data) subject to
//! `x[known] = y` and, optionally, `Aeq x = beq`. With `u` the free rows, the optimum solves
//!
//! - without equalities: `A_uu x_u = −(b_u + A_uk y)`, by Cholesky (`A_uu` must be symmetric
//!   positive definite: pass `−L` for a libigl-sign Laplacian);
//! - with equalities: the saddle-point (KKT) system
//!   `[A_uu Aeq_uᵀ; Aeq_u 0] [x_u; λ] = [−(b_u + A_uk y); beq − Aeq_k y]`. When `A_uu` is
//!   positive definite and there are few equalities (the usual case: a mean-value or a handful of
//!   linear constraints) it is solved by its Schur complement: one Cholesky of `A_uu`, the
//!   columns `W = A_uu⁻¹ Aeq_uᵀ` and the small dense `S = Aeq_u W`. A sparse LU of the KKT matrix
//!   would be the general answer, but an equality row that touches every vertex (Σx = c) makes its
//!   factor dense: minutes and gigabytes on 10⁴ vertices. Otherwise (indefinite `A_uu`, many
//!   equalities) the KKT matrix goes to sparse LU. Redundant equality rows make the system
//!   singular: an error, not a least-squares answer as libigl's QR elimination would give.
//!
//! The factorisation is done once in [`MinQuadWithFixed::new`]; [`MinQuadWithFixed::solve`]
//! takes new `b`, `y` and `beq` each time. Without equalities this is the fixed-value block
//! [`FixedSystem`] (`A_ff x_f = −b_f − A_fk y`): its free block is cut straight from `A`'s
//! pattern, and a problem whose matrix changes on the same pattern is better served by it
//! directly ([`FixedSystem::refactor`]).

use faer::sparse::Triplet;
use faer::{Mat, MatRef};

use super::ops::submatrix;
use super::{FixedSystem, LuSolver, SpdSolver, check_finite_mat};
use crate::error::{OperatorsError, Result};
use crate::pattern::SparseMatrix;

enum Factor {
    /// No equalities: the fixed-value block.
    Fixed(Box<FixedSystem>),
    /// Equalities: the free rows' own numbering, couplings and factor.
    Constrained(Box<Constrained>),
}

/// The factor of a problem with equalities.
enum KktFactor {
    /// Cholesky of `A_uu` with the equalities eliminated through their Schur complement.
    Schur(Box<SchurEq>),
    Lu(Box<LuSolver>),
}

/// A problem with equalities: the free rows, `A_uk`, `Aeq_k` and the KKT factor.
struct Constrained {
    unknown: Vec<u32>,
    a_uk: SparseMatrix,
    aeq_k: SparseMatrix,
    factor: KktFactor,
}

/// Equalities on top of a positive-definite `A_uu` (see the module docs).
struct SchurEq {
    chol: SpdSolver,
    /// `Aeq_u` (`m × nu`).
    aeq_u: SparseMatrix,
    /// `A_uu⁻¹ Aeq_uᵀ` (`nu × m`).
    w: Mat<f64>,
    /// LU of `S = Aeq_u W` (`m × m`).
    s_lu: faer::linalg::solvers::FullPivLu<f64>,
}

/// Above this many dense entries in `W` the Schur path costs more memory than the KKT LU.
const SCHUR_MAX_ENTRIES: usize = 64 << 20;
/// Relative size of the smallest singular value of `S` below which the equalities are redundant.
const SCHUR_RANK_TOL: f64 = 1e-12;

impl SchurEq {
    /// `None` when `A_uu` is not positive definite (the caller falls back to the KKT LU).
    fn new(a_uu: &SparseMatrix, aeq_u: SparseMatrix) -> Result<Option<Self>> {
        let (nu, m) = (a_uu.nrows(), aeq_u.nrows());
        if m == 0 || nu.saturating_mul(m) > SCHUR_MAX_ENTRIES {
            return Ok(None);
        }
        let chol = match SpdSolver::new(a_uu) {
            Ok(c) => c,
            Err(OperatorsError::NotPositiveDefinite { .. }) => return Ok(None),
            Err(e) => return Err(e),
        };
        let mut w = Mat::<f64>::zeros(nu, m);
        for e in aeq_u.triplet_iter() {
            w[(e.col, e.row)] += *e.val;
        }
        chol.solve_in_place(w.as_mut())?;
        let s = &aeq_u * &w;
        let sv = s.singular_values().map_err(|e| OperatorsError::Singular {
            reason: format!("SVD of the equality Schur complement failed: {e:?}"),
        })?;
        let (hi, lo) = sv.iter().fold((0.0f64, f64::INFINITY), |(h, l), &v| (h.max(v), l.min(v)));
        if !(lo > SCHUR_RANK_TOL * hi) {
            return Err(OperatorsError::Singular {
                reason: format!(
                    "the {m} equality constraints are redundant or contradict the fixed rows \
                     (smallest/largest singular value of their Schur complement {:.1e})",
                    lo / hi
                ),
            });
        }
        Ok(Some(Self { chol, aeq_u, w, s_lu: s.full_piv_lu() }))
    }

    /// Solves the KKT system in place: rows `..nu` hold `r`, rows `nu..` hold `c`; on return
    /// rows `..nu` hold `x_u` (the multipliers are not returned).
    fn solve_in_place(&self, mut rhs: faer::MatMut<'_, f64>) -> Result<()> {
        use faer::linalg::solvers::Solve;
        use faer::prelude::{Reborrow, ReborrowMut};
        let (nu, k) = (self.w.nrows(), rhs.ncols());
        let (mut x, c) = rhs.rb_mut().split_at_row_mut(nu);
        self.chol.solve_in_place(x.rb_mut())?;
        // λ = S⁻¹ (Aeq_u x₀ − c), x = x₀ − W λ.
        let mut lam = Mat::from_fn(self.w.ncols(), k, |i, j| -c[(i, j)]);
        for e in self.aeq_u.triplet_iter() {
            for j in 0..k {
                lam[(e.row, j)] += *e.val * x[(e.col, j)];
            }
        }
        let lam = self.s_lu.solve(lam);
        x -= &self.w * &lam;
        check_finite_mat("solution", x.rb())
    }
}

/// A factored fixed-value quadratic problem (see the module docs).
///
/// ```
/// use meridian_operators::{laplacian::cotan_laplacian, solver::{negated, MinQuadWithFixed}};
/// use faer::Mat;
/// // Harmonic interpolation on a sphere: fix two vertices, minimise the Dirichlet energy.
/// let s = meridian_mesh_core::shapes::icosphere(2)?;
/// let l = cotan_laplacian(&s)?;
/// let q = MinQuadWithFixed::new(&negated(&l), &[0, 5], None)?; // −L: positive semi-definite
/// let b = Mat::<f64>::zeros(s.n_vertices(), 1);
/// let y = Mat::from_fn(2, 1, |i, _| i as f64);
/// let x = q.solve(b.as_ref(), y.as_ref(), None)?;
/// assert!((x[(5, 0)] - 1.0).abs() < 1e-15 && x.col(0).iter().all(|&v| (-1e-12..=1.0 + 1e-12).contains(&v)));
/// # Ok::<(), meridian_operators::OperatorsError>(())
/// ```
pub struct MinQuadWithFixed {
    n: usize,
    known: Vec<u32>,
    n_eq: usize,
    factor: Factor,
}

impl std::fmt::Debug for MinQuadWithFixed {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("MinQuadWithFixed")
            .field("n", &self.n)
            .field("n_known", &self.known.len())
            .field("n_eq", &self.n_eq)
            .finish()
    }
}

impl MinQuadWithFixed {
    /// Precomputes and factors. `a` must be symmetric; `known` lists distinct fixed rows; `aeq`
    /// is `m × n`.
    ///
    /// # Errors
    /// [`OperatorsError::InvalidIndex`] for out-of-range or repeated known rows,
    /// [`OperatorsError::LengthMismatch`], [`OperatorsError::NotPositiveDefinite`] when `A_uu`
    /// is not positive definite (no equalities), [`OperatorsError::Singular`] for a singular KKT
    /// system.
    pub fn new(a: &SparseMatrix, known: &[u32], aeq: Option<&SparseMatrix>) -> Result<Self> {
        let n = a.nrows();
        let Some(aeq) = aeq else {
            let fixed = FixedSystem::new(a, known)?;
            let factor = Factor::Fixed(Box::new(fixed));
            return Ok(Self { n, known: known.to_vec(), n_eq: 0, factor });
        };
        super::check_square(a)?;
        let is_known = super::fixed::known_flags(n, known)?;
        let unknown: Vec<u32> = (0..n as u32).filter(|&i| !is_known[i as usize]).collect();
        let (mut umap, mut kmap) = (vec![None; n], vec![None; n]);
        for (new, &i) in unknown.iter().enumerate() {
            umap[i as usize] = Some(new as u32);
        }
        // Known columns keep the caller's order so that y's rows match `known`.
        for (p, &k) in known.iter().enumerate() {
            kmap[k as usize] = Some(p as u32);
        }
        let (nu, nk) = (unknown.len(), known.len());
        let a_uu = submatrix(a, &umap, &umap, nu, nu);
        let a_uk = submatrix_cols_permuted(a, &umap, &kmap, nu, nk);
        if aeq.ncols() != n {
            return Err(OperatorsError::LengthMismatch {
                what: "equality constraint columns",
                expected: n,
                got: aeq.ncols(),
            });
        }
        let m = aeq.nrows();
        let all_rows: Vec<Option<u32>> = (0..m as u32).map(Some).collect();
        let aeq_u = submatrix(aeq, &all_rows, &umap, m, nu);
        let aeq_k = submatrix_cols_permuted(aeq, &all_rows, &kmap, m, nk);
        let factor = match SchurEq::new(&a_uu, aeq_u.clone())? {
            Some(schur) => KktFactor::Schur(Box::new(schur)),
            None => {
                let mut t: Vec<Triplet<u32, u32, f64>> = a_uu
                    .triplet_iter()
                    .map(|e| Triplet::new(e.row as u32, e.col as u32, *e.val))
                    .collect();
                for e in aeq_u.triplet_iter() {
                    let (r, c) = ((nu + e.row) as u32, e.col as u32);
                    t.push(Triplet::new(r, c, *e.val));
                    t.push(Triplet::new(c, r, *e.val));
                }
                let kkt = SparseMatrix::try_new_from_triplets(nu + m, nu + m, &t)?;
                KktFactor::Lu(Box::new(LuSolver::new(&kkt)?))
            }
        };
        let constrained = Constrained { unknown, a_uk, aeq_k, factor };
        let factor = Factor::Constrained(Box::new(constrained));
        Ok(Self { n, known: known.to_vec(), n_eq: m, factor })
    }

    /// Solves for linear coefficients `b` (`n × k`), fixed values `y` (`|known| × k`, in the
    /// order of `known`) and equality right-hand sides `beq` (`m × k`, zero when `None`).
    /// Returns the full `n × k` solution, equal to `y` on the known rows.
    ///
    /// # Errors
    /// [`OperatorsError::LengthMismatch`], [`OperatorsError::NonFinite`],
    /// [`OperatorsError::Singular`].
    pub fn solve(
        &self,
        b: MatRef<'_, f64>,
        y: MatRef<'_, f64>,
        beq: Option<MatRef<'_, f64>>,
    ) -> Result<Mat<f64>> {
        let k = b.ncols();
        let dim = |what, expected, got| {
            if expected == got {
                Ok(())
            } else {
                Err(OperatorsError::LengthMismatch { what, expected, got })
            }
        };
        dim("b rows", self.n, b.nrows())?;
        dim("fixed value rows", self.known.len(), y.nrows())?;
        dim("fixed value columns", k, y.ncols())?;
        check_finite_mat("b", b)?;
        check_finite_mat("fixed values", y)?;
        let c = match &self.factor {
            Factor::Fixed(fixed) => {
                // A x = −b on the free rows.
                let minus_b = Mat::<f64>::from_fn(self.n, k, |i, j| -b[(i, j)]);
                return fixed.solve(minus_b.as_ref(), y);
            }
            Factor::Constrained(c) => c,
        };
        let nu = c.unknown.len();
        let mut rhs = Mat::<f64>::zeros(nu + self.n_eq, k);
        let ay = &c.a_uk * y;
        for j in 0..k {
            for (r, &i) in c.unknown.iter().enumerate() {
                rhs[(r, j)] = -(b[(i as usize, j)] + ay[(r, j)]);
            }
        }
        let ey = &c.aeq_k * y;
        if let Some(beq) = beq {
            dim("beq rows", self.n_eq, beq.nrows())?;
            dim("beq columns", k, beq.ncols())?;
            check_finite_mat("beq", beq)?;
        }
        for j in 0..k {
            for r in 0..self.n_eq {
                let be = beq.map_or(0.0, |m| m[(r, j)]);
                rhs[(nu + r, j)] = be - ey[(r, j)];
            }
        }
        match &c.factor {
            KktFactor::Schur(s) => s.solve_in_place(rhs.as_mut())?,
            KktFactor::Lu(s) => s.solve_in_place(rhs.as_mut())?,
        }
        let mut x = Mat::<f64>::zeros(self.n, k);
        for j in 0..k {
            for (r, &i) in c.unknown.iter().enumerate() {
                x[(i as usize, j)] = rhs[(r, j)];
            }
            for (p, &i) in self.known.iter().enumerate() {
                x[(i as usize, j)] = y[(p, j)];
            }
        }
        Ok(x)
    }
}

/// Like [`submatrix`] but the kept columns go to the positions `col_map` gives, in any order.
fn submatrix_cols_permuted(
    a: &SparseMatrix,
    row_map: &[Option<u32>],
    col_map: &[Option<u32>],
    nrows: usize,
    ncols: usize,
) -> SparseMatrix {
    let mut t = Vec::new();
    for (j, c) in col_map.iter().enumerate() {
        let Some(c) = *c else { continue };
        for (&i, &v) in a.row_idx_of_col_raw(j).iter().zip(a.val_of_col(j)) {
            if let Some(r) = row_map[i as usize] {
                t.push(Triplet::new(r, c, v));
            }
        }
    }
    // Indices are in range and unique by construction.
    SparseMatrix::try_new_from_triplets(nrows, ncols, &t).unwrap_or_else(|_| {
        SparseMatrix::new(
            faer::sparse::SymbolicSparseColMat::new_checked(
                nrows,
                ncols,
                vec![0; ncols + 1],
                None,
                vec![],
            ),
            vec![],
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::linalg::solvers::Solve;

    /// Tridiagonal `[−1, d, −1]` on `n` rows.
    fn tridiag(n: usize, d: f64) -> SparseMatrix {
        let mut t = Vec::new();
        for i in 0..n as u32 {
            t.push(Triplet::new(i, i, d));
            if i + 1 < n as u32 {
                t.push(Triplet::new(i, i + 1, -1.0));
                t.push(Triplet::new(i + 1, i, -1.0));
            }
        }
        SparseMatrix::try_new_from_triplets(n, n, &t).unwrap()
    }

    fn rows(n: usize, rows: &[Vec<(u32, f64)>]) -> SparseMatrix {
        let t: Vec<_> = rows
            .iter()
            .enumerate()
            .flat_map(|(r, row)| row.iter().map(move |&(c, v)| Triplet::new(r as u32, c, v)))
            .collect();
        SparseMatrix::try_new_from_triplets(rows.len(), n, &t).unwrap()
    }

    /// Dense KKT solve of the same problem, for reference.
    fn dense_kkt(
        a: &SparseMatrix,
        known: &[u32],
        aeq: &SparseMatrix,
        b: &Mat<f64>,
        y: &Mat<f64>,
        beq: &Mat<f64>,
    ) -> Mat<f64> {
        let n = a.nrows();
        let m = aeq.nrows();
        let unknown: Vec<usize> = (0..n).filter(|i| !known.contains(&(*i as u32))).collect();
        let ad = a.to_dense();
        let ed = aeq.to_dense();
        let nu = unknown.len();
        let k = b.ncols();
        let kkt = Mat::<f64>::from_fn(nu + m, nu + m, |i, j| match (i < nu, j < nu) {
            (true, true) => ad[(unknown[i], unknown[j])],
            (true, false) => ed[(j - nu, unknown[i])],
            (false, true) => ed[(i - nu, unknown[j])],
            (false, false) => 0.0,
        });
        let rhs = Mat::<f64>::from_fn(nu + m, k, |i, c| {
            if i < nu {
                -(b[(unknown[i], c)]
                    + known
                        .iter()
                        .enumerate()
                        .map(|(p, &kv)| ad[(unknown[i], kv as usize)] * y[(p, c)])
                        .sum::<f64>())
            } else {
                beq[(i - nu, c)]
                    - known
                        .iter()
                        .enumerate()
                        .map(|(p, &kv)| ed[(i - nu, kv as usize)] * y[(p, c)])
                        .sum::<f64>()
            }
        });
        let sol = kkt.full_piv_lu().solve(&rhs);
        let mut x = Mat::<f64>::zeros(n, k);
        for c in 0..k {
            for (r, &u) in unknown.iter().enumerate() {
                x[(u, c)] = sol[(r, c)];
            }
            for (p, &kv) in known.iter().enumerate() {
                x[(kv as usize, c)] = y[(p, c)];
            }
        }
        x
    }

    fn check_against_dense(a: &SparseMatrix, expect_schur: bool) {
        let n = a.nrows();
        let known = [0u32, 7];
        let aeq = rows(n, &[(0..n as u32).map(|j| (j, 1.0)).collect(), vec![(3, 1.0), (9, -2.0)]]);
        let q = MinQuadWithFixed::new(a, &known, Some(&aeq)).unwrap();
        let Factor::Constrained(c) = &q.factor else { panic!("equalities are constrained") };
        assert_eq!(matches!(c.factor, KktFactor::Schur(_)), expect_schur);
        let b = Mat::<f64>::from_fn(n, 2, |i, j| (i as f64 * 0.3).sin() + j as f64);
        let y = Mat::<f64>::from_fn(2, 2, |i, j| i as f64 - 0.5 * j as f64);
        let beq = Mat::<f64>::from_fn(2, 2, |i, j| 0.25 * (i + j) as f64);
        let x = q.solve(b.as_ref(), y.as_ref(), Some(beq.as_ref())).unwrap();
        let xd = dense_kkt(a, &known, &aeq, &b, &y, &beq);
        assert!((&x - &xd).norm_l2() < 1e-11 * xd.norm_l2(), "{:e}", (&x - &xd).norm_l2());
    }

    #[test]
    fn equalities_on_a_positive_definite_block_take_the_schur_path_and_match_a_dense_kkt_solve() {
        check_against_dense(&tridiag(20, 2.5), true);
    }

    #[test]
    fn equalities_on_an_indefinite_block_fall_back_to_the_kkt_lu() {
        check_against_dense(&tridiag(20, 0.5), false);
    }

    #[test]
    fn redundant_equalities_are_a_singular_error() {
        let a = tridiag(12, 2.5);
        let aeq = rows(12, &[vec![(2, 1.0), (3, 1.0)], vec![(2, 2.0), (3, 2.0)]]);
        let e = MinQuadWithFixed::new(&a, &[0], Some(&aeq)).unwrap_err();
        assert!(matches!(e, OperatorsError::Singular { .. }), "{e}");
    }
}
