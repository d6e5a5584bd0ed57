//! The two sparse-matrix steps the k-harmonic operator needs beyond what `meridian-operators`
//! offers: scaling rows by a diagonal and a sparse product (faer's, sequential for
//! determinism). Candidates for `operators::solver::ops` when a second caller appears.

use faer::Par;
use faer::sparse::SparseColMat;
use meridian_operators::{OperatorsError, SparseMatrix};

use crate::error::Result;

/// `D · a` for the diagonal `d` (one entry per row), the same pattern.
pub(crate) fn scale_rows(a: &SparseMatrix, d: &[f64]) -> SparseMatrix {
    let mut out = a.clone();
    let (symbolic, vals) = out.parts_mut();
    for j in 0..symbolic.ncols() {
        let range = symbolic.col_range(j);
        for (p, &i) in range.clone().zip(symbolic.row_idx()[range].iter()) {
            vals[p] *= d[i as usize];
        }
    }
    out
}

/// `a · b`.
pub(crate) fn product(a: &SparseMatrix, b: &SparseMatrix) -> Result<SparseMatrix> {
    let p: SparseColMat<u32, f64> =
        faer::sparse::linalg::matmul::sparse_sparse_matmul(a.as_ref(), b.as_ref(), 1.0, Par::Seq)
            .map_err(OperatorsError::from)?;
    Ok(p)
}
