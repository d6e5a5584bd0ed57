//! Small sparse-matrix operations the solvers need.

use faer::sparse::{SparseColMat, SymbolicSparseColMat};

use crate::error::{OperatorsError, Result};
use crate::pattern::SparseMatrix;

/// `a + s·b` on the union of both patterns (identical patterns give that pattern back, so the
/// result can be refactored with an [`super::SpdSymbolic`] of either).
///
/// ```
/// use meridian_operators::{laplacian::cotan_laplacian, mass, solver::add_scaled};
/// let s = meridian_mesh_core::shapes::icosphere(1)?;
/// let a = add_scaled(&mass::mass_matrix(&s, mass::MassKind::Voronoi)?, &cotan_laplacian(&s)?, -0.5)?;
/// assert_eq!(a.compute_nnz(), cotan_laplacian(&s)?.compute_nnz());
/// # Ok::<(), meridian_operators::OperatorsError>(())
/// ```
///
/// # Errors
/// [`OperatorsError::LengthMismatch`] when the shapes differ.
pub fn add_scaled(a: &SparseMatrix, b: &SparseMatrix, s: f64) -> Result<SparseMatrix> {
    if a.nrows() != b.nrows() || a.ncols() != b.ncols() {
        return Err(OperatorsError::LengthMismatch {
            what: "matrix sum shapes (rows·cols)",
            expected: a.nrows() * a.ncols(),
            got: b.nrows() * b.ncols(),
        });
    }
    let (ncols, nrows) = (a.ncols(), a.nrows());
    let mut col_ptr = Vec::with_capacity(ncols + 1);
    let mut rows = Vec::with_capacity(a.compute_nnz() + b.compute_nnz());
    let mut vals = Vec::with_capacity(rows.capacity());
    col_ptr.push(0u32);
    for j in 0..ncols {
        let (ra, va) = (a.row_idx_of_col_raw(j), a.val_of_col(j));
        let (rb, vb) = (b.row_idx_of_col_raw(j), b.val_of_col(j));
        let (mut p, mut q) = (0, 0);
        while p < ra.len() || q < rb.len() {
            let ia = ra.get(p).map_or(u32::MAX, |&i| i);
            let ib = rb.get(q).map_or(u32::MAX, |&i| i);
            if ia == ib {
                rows.push(ia);
                vals.push(va[p] + s * vb[q]);
                p += 1;
                q += 1;
            } else if ia < ib {
                rows.push(ia);
                vals.push(va[p]);
                p += 1;
            } else {
                rows.push(ib);
                vals.push(s * vb[q]);
                q += 1;
            }
        }
        if rows.len() >= u32::MAX as usize {
            return Err(OperatorsError::TooLarge { nnz: rows.len() });
        }
        col_ptr.push(rows.len() as u32);
    }
    let symbolic = SymbolicSparseColMat::new_checked(nrows, ncols, col_ptr, None, rows);
    Ok(SparseColMat::new(symbolic, vals))
}

/// `s·a`, on the pattern of `a`.
///
/// ```
/// use meridian_operators::{laplacian::cotan_laplacian, solver::scaled};
/// let l = cotan_laplacian(&meridian_mesh_core::shapes::icosphere(1)?)?;
/// let half = scaled(&l, 0.5);
/// assert_eq!(half.val()[0], 0.5 * l.val()[0]);
/// # Ok::<(), meridian_operators::OperatorsError>(())
/// ```
pub fn scaled(a: &SparseMatrix, s: f64) -> SparseMatrix {
    let mut out = a.clone();
    out.parts_mut().1.iter_mut().for_each(|v| *v *= s);
    out
}

/// `−a`, on the pattern of `a`: the positive semi-definite `−L` of a libigl-sign Laplacian.
///
/// ```
/// use meridian_operators::{laplacian::cotan_laplacian, solver::negated};
/// let l = cotan_laplacian(&meridian_mesh_core::shapes::icosphere(1)?)?;
/// assert!(negated(&l).val().iter().zip(l.val()).all(|(a, b)| *a == -*b));
/// # Ok::<(), meridian_operators::OperatorsError>(())
/// ```
pub fn negated(a: &SparseMatrix) -> SparseMatrix {
    scaled(a, -1.0)
}

/// The submatrix of `a` on the rows and columns mapped by `row_map` / `col_map`
/// (`map[i] = Some(new index)` keeps old index `i`); maps must be increasing on kept indices.
pub fn submatrix(
    a: &SparseMatrix,
    row_map: &[Option<u32>],
    col_map: &[Option<u32>],
    nrows: usize,
    ncols: usize,
) -> SparseMatrix {
    let mut col_ptr = vec![0u32];
    let mut rows = Vec::new();
    let mut vals = Vec::new();
    for (j, m) in col_map.iter().enumerate() {
        if m.is_none() {
            continue;
        }
        for (&i, &v) in a.row_idx_of_col_raw(j).iter().zip(a.val_of_col(j)) {
            if let Some(r) = row_map[i as usize] {
                rows.push(r);
                vals.push(v);
            }
        }
        col_ptr.push(rows.len() as u32);
    }
    debug_assert_eq!(col_ptr.len(), ncols + 1);
    let symbolic = SymbolicSparseColMat::new_checked(nrows, ncols, col_ptr, None, rows);
    SparseColMat::new(symbolic, vals)
}

/// `D · a` for the diagonal `d` (one entry per row): the same pattern, rows scaled (e.g. the
/// inverse mass times a Laplacian, `M⁻¹L`, as libigl's `harmonic` builds its operator).
///
/// ```
/// use meridian_operators::{laplacian::cotan_laplacian, solver::scale_rows};
/// let l = cotan_laplacian(&meridian_mesh_core::shapes::icosphere(1)?)?;
/// let twice = scale_rows(&l, &vec![2.0; l.nrows()])?;
/// assert_eq!(twice.compute_nnz(), l.compute_nnz());
/// # Ok::<(), meridian_operators::OperatorsError>(())
/// ```
///
/// # Errors
/// [`OperatorsError::LengthMismatch`] when `d` has not one entry per row.
pub fn scale_rows(a: &SparseMatrix, d: &[f64]) -> Result<SparseMatrix> {
    if d.len() != a.nrows() {
        return Err(OperatorsError::LengthMismatch {
            what: "row scales (one per row)",
            expected: a.nrows(),
            got: d.len(),
        });
    }
    let mut out = a.clone();
    let (symbolic, vals) = out.parts_mut();
    for j in 0..symbolic.ncols() {
        let range = symbolic.col_range(j);
        for (p, &i) in range.clone().zip(symbolic.row_idx()[range].iter()) {
            vals[p] *= d[i as usize];
        }
    }
    Ok(out)
}

/// The sparse product `a · b`, on one thread so that the sums run in one order (the same bits
/// for any thread count).
///
/// # Errors
/// [`OperatorsError::LengthMismatch`] when `a`'s columns are not `b`'s rows;
/// [`OperatorsError::Resource`] when faer cannot allocate the product.
pub fn sparse_product(a: &SparseMatrix, b: &SparseMatrix) -> Result<SparseMatrix> {
    if a.ncols() != b.nrows() {
        return Err(OperatorsError::LengthMismatch {
            what: "rows of the right factor (the left factor's columns)",
            expected: a.ncols(),
            got: b.nrows(),
        });
    }
    Ok(faer::sparse::linalg::matmul::sparse_sparse_matmul(
        a.as_ref(),
        b.as_ref(),
        1.0,
        faer::Par::Seq,
    )?)
}
