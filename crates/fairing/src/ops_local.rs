//! Stand-ins for `meridian-operators` (Laplacians, mass matrices, the factor-once SPD solver),
//! used until that crate lands; the public API of this crate does not expose them.

use faer::Side;
use faer::linalg::solvers::Solve;
use faer::sparse::{SparseColMat, Triplet};
use meridian_mesh_core::TriMesh;
use nalgebra::Vector3;

use crate::error::{FairingError, Result};
use crate::geom::{area, cot, next, prev};

/// Sparse matrix type of the solver layer.
pub(crate) type Sparse = SparseColMat<usize, f64>;

/// Cotangent Laplacian (libigl's `cotmatrix`: negative semi-definite, `L_ij = ½(cot α + cot β)`).
pub(crate) fn cotan_laplacian(mesh: &TriMesh, x: &[Vector3<f64>]) -> Result<Sparse> {
    let mut t = Vec::with_capacity(12 * mesh.n_faces());
    for f in mesh.faces() {
        let p = f.map(|v| x[v as usize]);
        for k in 0..3 {
            let (a, b) = (f[next(k)] as usize, f[prev(k)] as usize);
            let w = 0.5 * cot(&p[k], &p[next(k)], &p[prev(k)]);
            t.extend([
                Triplet::new(a, b, w),
                Triplet::new(b, a, w),
                Triplet::new(a, a, -w),
                Triplet::new(b, b, -w),
            ]);
        }
    }
    build(mesh.n_vertices(), &t)
}

/// Uniform (graph) Laplacian `W − D` (one per edge).
pub(crate) fn uniform_laplacian(mesh: &TriMesh) -> Result<Sparse> {
    let mut t = Vec::with_capacity(4 * mesh.edges().len());
    for &[a, b] in mesh.edges().vertices() {
        let (a, b) = (a as usize, b as usize);
        t.extend([
            Triplet::new(a, b, 1.0),
            Triplet::new(b, a, 1.0),
            Triplet::new(a, a, -1.0),
            Triplet::new(b, b, -1.0),
        ]);
    }
    build(mesh.n_vertices(), &t)
}

/// Barycentric vertex areas (a third of the incident triangle areas).
pub(crate) fn barycentric_mass(mesh: &TriMesh, x: &[Vector3<f64>]) -> Vec<f64> {
    let mut m = vec![0.0; mesh.n_vertices()];
    for f in mesh.faces() {
        let a = area(&f.map(|v| x[v as usize])) / 3.0;
        for &v in f {
            m[v as usize] += a;
        }
    }
    m
}

/// Mixed Voronoi vertex areas (Meyer et al. 2003, libigl's `MASSMATRIX_TYPE_VORONOI`).
pub(crate) fn voronoi_mass(mesh: &TriMesh, x: &[Vector3<f64>]) -> Vec<f64> {
    let mut m = vec![0.0; mesh.n_vertices()];
    for f in mesh.faces() {
        let p = f.map(|v| x[v as usize]);
        let ar = area(&p);
        let l2 = [0, 1, 2].map(|k| (p[next(k)] - p[prev(k)]).norm_squared());
        let cots = [0, 1, 2].map(|k| cot(&p[k], &p[next(k)], &p[prev(k)]));
        let obtuse = (0..3).find(|&k| cots[k] < 0.0);
        for k in 0..3 {
            let share = match obtuse {
                Some(o) if o == k => ar / 2.0,
                Some(_) => ar / 4.0,
                // ⅛ (|e_k,k+1|² cot θ_{k+2} + |e_k,k+2|² cot θ_{k+1}).
                None => (l2[prev(k)] * cots[prev(k)] + l2[next(k)] * cots[next(k)]) / 8.0,
            };
            m[f[k] as usize] += share;
        }
    }
    m
}

fn build(n: usize, t: &[Triplet<usize, usize, f64>]) -> Result<Sparse> {
    SparseColMat::try_new_from_triplets(n, n, t).map_err(|e| FairingError::Solver(format!("{e:?}")))
}

/// `diag(d) + s · a` (same pattern as `a` plus the diagonal).
pub(crate) fn diag_plus(d: &[f64], s: f64, a: &Sparse) -> Result<Sparse> {
    let mut t: Vec<Triplet<usize, usize, f64>> =
        d.iter().enumerate().map(|(i, &v)| Triplet::new(i, i, v)).collect();
    for j in 0..a.ncols() {
        for (i, v) in a.row_idx_of_col(j).zip(a.val_of_col(j)) {
            t.push(Triplet::new(i, j, s * v));
        }
    }
    build(d.len(), &t)
}

/// The submatrix `A[free, free]` and the coupling `A[free, fixed]` applied to fixed values.
pub(crate) fn restrict(a: &Sparse, index: &[Option<usize>], n_free: usize) -> Result<Sparse> {
    let mut t = Vec::new();
    for j in 0..a.ncols() {
        let Some(jj) = index[j] else { continue };
        for (i, v) in a.row_idx_of_col(j).zip(a.val_of_col(j)) {
            if let Some(ii) = index[i] {
                t.push(Triplet::new(ii, jj, *v));
            }
        }
    }
    build(n_free, &t)
}

/// A sparse Cholesky factorisation, computed once and reused for any number of right-hand sides.
pub(crate) struct SpdSolver {
    llt: faer::sparse::linalg::solvers::Llt<usize, f64>,
    n: usize,
}

impl SpdSolver {
    pub(crate) fn new(a: &Sparse) -> Result<Self> {
        let llt = a.sp_cholesky(Side::Lower).map_err(|e| {
            FairingError::Solver(format!("the system matrix is not positive definite ({e:?})"))
        })?;
        Ok(Self { llt, n: a.nrows() })
    }

    /// Solves `A X = B` for `B` given as `k` columns of length `n` (column-major).
    pub(crate) fn solve(&self, b: &mut [f64], k: usize) {
        let mat = faer::MatMut::from_column_major_slice_mut(b, self.n, k);
        self.llt.solve_in_place(mat);
    }
}

/// `y = A x` for `k` column-major columns.
pub(crate) fn matvec(a: &Sparse, x: &[f64], k: usize) -> Vec<f64> {
    let n = a.nrows();
    let mut y = vec![0.0; n * k];
    for c in 0..k {
        for j in 0..a.ncols() {
            let xj = x[c * n + j];
            if xj == 0.0 {
                continue;
            }
            for (i, v) in a.row_idx_of_col(j).zip(a.val_of_col(j)) {
                y[c * n + i] += v * xj;
            }
        }
    }
    y
}
