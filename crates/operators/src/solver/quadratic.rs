//! libigl's `min_quad_with_fixed`: a quadratic energy with fixed values and linear equalities.
//!
//! Minimise `½ xᵀ A x + xᵀ b` over `x ∈ ℝⁿ` (column by column for `n × k` data) subject to
//! `x[known] = y` and, optionally, `Aeq x = beq`. With `u` the free rows, the optimum solves
//!
//! - without equalities: `A_uu x_u = −(b_u + A_uk y)`, by Cholesky (`A_uu` must be symmetric
//!   positive definite: pass `−L` for a libigl-sign Laplacian);
//! - with equalities: the saddle-point (KKT) system
//!   `[A_uu Aeq_uᵀ; Aeq_u 0] [x_u; λ] = [−(b_u + A_uk y); beq − Aeq_k y]`, by sparse LU
//!   (symmetric indefinite). Redundant equality rows make it singular: an error, not a
//!   least-squares answer as libigl's QR elimination would give.
//!
//! The factorisation is done once in [`MinQuadWithFixed::new`]; [`MinQuadWithFixed::solve`]
//! takes new `b`, `y` and `beq` each time.

use faer::sparse::Triplet;
use faer::{Mat, MatRef};

use super::ops::submatrix;
use super::{LuSolver, SpdSolver, check_finite_mat};
use crate::error::{OperatorsError, Result};
use crate::pattern::SparseMatrix;

enum Factor {
    Spd(SpdSolver),
    Lu(LuSolver),
}

/// A factored fixed-value quadratic problem (see the module docs).
///
/// ```
/// use meridian_operators::{laplacian::cotan_laplacian, solver::{add_scaled, MinQuadWithFixed}};
/// use faer::Mat;
/// // Harmonic interpolation on a sphere: fix two vertices, minimise the Dirichlet energy.
/// let s = meridian_mesh_core::shapes::icosphere(2)?;
/// let l = cotan_laplacian(&s)?;
/// let minus_l = add_scaled(&l, &l, -2.0)?; // −L, positive semi-definite
/// let q = MinQuadWithFixed::new(&minus_l, &[0, 5], None)?;
/// let b = Mat::<f64>::zeros(s.n_vertices(), 1);
/// let y = Mat::from_fn(2, 1, |i, _| i as f64);
/// let x = q.solve(b.as_ref(), y.as_ref(), None)?;
/// assert!((x[(5, 0)] - 1.0).abs() < 1e-15 && x.col(0).iter().all(|&v| (-1e-12..=1.0 + 1e-12).contains(&v)));
/// # Ok::<(), meridian_operators::OperatorsError>(())
/// ```
pub struct MinQuadWithFixed {
    n: usize,
    known: Vec<u32>,
    unknown: Vec<u32>,
    a_uk: SparseMatrix,
    aeq_k: Option<SparseMatrix>,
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
    /// [`OperatorsError::DimensionMismatch`], [`OperatorsError::NotPositiveDefinite`] when `A_uu`
    /// is not positive definite (no equalities), [`OperatorsError::Singular`] for a singular KKT
    /// system.
    pub fn new(a: &SparseMatrix, known: &[u32], aeq: Option<&SparseMatrix>) -> Result<Self> {
        super::check_square(a)?;
        let n = a.nrows();
        let mut is_known = vec![false; n];
        for &k in known {
            let ki = k as usize;
            if ki >= n || is_known[ki] {
                return Err(OperatorsError::InvalidIndex { what: "known rows", index: ki, len: n });
            }
            is_known[ki] = true;
        }
        let unknown: Vec<u32> = (0..n as u32).filter(|&i| !is_known[i as usize]).collect();
        let (mut umap, mut kmap) = (vec![None; n], vec![None; n]);
        for (new, &i) in unknown.iter().enumerate() {
            umap[i as usize] = Some(new as u32);
        }
        // Known columns keep the caller's order so that y's rows match `known`.
        let mut known_sorted: Vec<(u32, u32)> =
            known.iter().enumerate().map(|(p, &k)| (k, p as u32)).collect();
        known_sorted.sort_unstable();
        let (nu, nk) = (unknown.len(), known.len());
        let a_uu = submatrix(a, &umap, &umap, nu, nu);
        for &(k, p) in &known_sorted {
            kmap[k as usize] = Some(p);
        }
        let a_uk = submatrix_cols_permuted(a, &umap, &kmap, nu, nk);
        let (factor, aeq_k, n_eq) = match aeq {
            None => (Factor::Spd(SpdSolver::new(&a_uu)?), None, 0),
            Some(aeq) => {
                if aeq.ncols() != n {
                    return Err(OperatorsError::DimensionMismatch {
                        what: "equality constraint columns",
                        expected: n,
                        got: aeq.ncols(),
                    });
                }
                let m = aeq.nrows();
                let all_rows: Vec<Option<u32>> = (0..m as u32).map(Some).collect();
                let aeq_u = submatrix(aeq, &all_rows, &umap, m, nu);
                let aeq_k = submatrix_cols_permuted(aeq, &all_rows, &kmap, m, nk);
                let mut t: Vec<Triplet<u32, u32, f64>> = a_uu
                    .triplet_iter()
                    .map(|e| Triplet::new(e.row as u32, e.col as u32, *e.val))
                    .collect();
                for e in aeq_u.triplet_iter() {
                    let (r, c) = ((nu + e.row) as u32, e.col as u32);
                    t.push(Triplet::new(r, c, *e.val));
                    t.push(Triplet::new(c, r, *e.val));
                }
                let kkt = SparseMatrix::try_new_from_triplets(nu + m, nu + m, &t).map_err(|e| {
                    OperatorsError::InvalidArgument(format!("KKT assembly failed: {e:?}"))
                })?;
                (Factor::Lu(LuSolver::new(&kkt)?), Some(aeq_k), m)
            }
        };
        Ok(Self { n, known: known.to_vec(), unknown, a_uk, aeq_k, n_eq, factor })
    }

    /// Solves for linear coefficients `b` (`n × k`), fixed values `y` (`|known| × k`, in the
    /// order of `known`) and equality right-hand sides `beq` (`m × k`, zero when `None`).
    /// Returns the full `n × k` solution, equal to `y` on the known rows.
    ///
    /// # Errors
    /// [`OperatorsError::DimensionMismatch`], [`OperatorsError::NonFinite`],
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
                Err(OperatorsError::DimensionMismatch { what, expected, got })
            }
        };
        dim("b rows", self.n, b.nrows())?;
        dim("fixed value rows", self.known.len(), y.nrows())?;
        dim("fixed value columns", k, y.ncols())?;
        check_finite_mat("b", b)?;
        check_finite_mat("fixed values", y)?;
        let nu = self.unknown.len();
        let mut rhs = Mat::<f64>::zeros(nu + self.n_eq, k);
        let ay = &self.a_uk * y;
        for j in 0..k {
            for (r, &i) in self.unknown.iter().enumerate() {
                rhs[(r, j)] = -(b[(i as usize, j)] + ay[(r, j)]);
            }
        }
        if let Some(aeq_k) = &self.aeq_k {
            let ey = aeq_k * y;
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
        }
        match &self.factor {
            Factor::Spd(s) => s.solve_in_place(rhs.as_mut())?,
            Factor::Lu(s) => s.solve_in_place(rhs.as_mut())?,
        }
        let mut x = Mat::<f64>::zeros(self.n, k);
        for j in 0..k {
            for (r, &i) in self.unknown.iter().enumerate() {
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
