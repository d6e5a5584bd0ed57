//! The per-face gradient of piecewise-linear functions and the divergence of per-face fields.
//!
//! On face `f` the hat function of corner `k` has the constant gradient
//! `∇φ_k = n̂ × e_k / (2A)`, with `e_k` the edge opposite `k` taken counter-clockwise and `n̂`
//! the unit normal. [`gradient_matrix`] stacks these into libigl's `grad` layout: `3F × V`,
//! **coordinate-blocked** rows `[all x; all y; all z]` (row `f + d·F` is component `d` of face
//! `f`), not interleaved per face.
//!
//! The divergence is its area-weighted adjoint with libigl's sign, `div = −Gᵀ·diag(A)`, so that
//! `div ∘ ∇ = L`, the cotangent Laplacian (negative semi-definite); it returns integrated
//! (per-vertex-area) values. libigl's heat code uses `−¼·Gᵀ·diag(2A)`, half of this.

use meridian_mesh_core::{TriMesh, nalgebra::Vector3};
use rayon::prelude::*;

use crate::error::{OperatorsError, Result};
use crate::laplacian::Degenerate;
use crate::pattern::SparseMatrix;

/// Per-face gradients of the three hat functions (`[f][k]` for corner `k`), and the face areas.
pub type HatGradients = (Vec<[Vector3<f64>; 3]>, Vec<f64>);

/// Gradients of the three hat functions of every face, and the face areas.
///
/// # Errors
/// [`OperatorsError::DegenerateFaces`] under [`Degenerate::Error`]; with [`Degenerate::Skip`]
/// degenerate faces get zero gradients.
pub fn hat_gradients(mesh: &TriMesh, degenerate: Degenerate) -> Result<HatGradients> {
    let pos = mesh.positions();
    let per: Vec<Option<([Vector3<f64>; 3], f64)>> = mesh
        .faces()
        .par_iter()
        .map(|t| {
            let p = [pos[t[0] as usize], pos[t[1] as usize], pos[t[2] as usize]];
            let e = [p[2] - p[1], p[0] - p[2], p[1] - p[0]];
            let c = e[1].cross(&e[2]);
            let c2 = c.norm_squared();
            let lmax = e.iter().map(|v| v.norm_squared()).fold(0.0, f64::max);
            if !(c2.sqrt() > crate::laplacian::DEGENERATE_RATIO_PUB * lmax) {
                return None;
            }
            Some(([c.cross(&e[0]) / c2, c.cross(&e[1]) / c2, c.cross(&e[2]) / c2], 0.5 * c2.sqrt()))
        })
        .collect();
    if degenerate == Degenerate::Error {
        let bad: Vec<usize> =
            per.iter().enumerate().filter(|(_, g)| g.is_none()).map(|(f, _)| f).collect();
        if !bad.is_empty() {
            return Err(OperatorsError::DegenerateFaces { faces: bad });
        }
    }
    let pos_zero = [Vector3::zeros(); 3];
    Ok(per.into_iter().map(|g| g.unwrap_or((pos_zero, 0.0))).unzip())
}

/// The gradient operator `G` (`3F × V`, coordinate-blocked rows, libigl `grad`).
///
/// ```
/// use meridian_operators::gradient::gradient_matrix;
/// let s = meridian_mesh_core::shapes::icosphere(1)?;
/// let g = gradient_matrix(&s)?;
/// assert_eq!((g.nrows(), g.ncols()), (3 * s.n_faces(), s.n_vertices()));
/// # Ok::<(), meridian_operators::OperatorsError>(())
/// ```
///
/// # Errors
/// [`OperatorsError::DegenerateFaces`] for zero-area faces; [`OperatorsError::TooLarge`] when
/// `9F` exceeds `u32`.
pub fn gradient_matrix(mesh: &TriMesh) -> Result<SparseMatrix> {
    gradient_matrix_with(mesh, Degenerate::Error)
}

/// [`gradient_matrix`] with a degenerate-face policy.
///
/// # Errors
/// As [`gradient_matrix`].
pub fn gradient_matrix_with(mesh: &TriMesh, degenerate: Degenerate) -> Result<SparseMatrix> {
    let (grads, _) = hat_gradients(mesh, degenerate)?;
    let (nv, nf) = (mesh.n_vertices(), mesh.n_faces());
    let nnz = 9 * nf;
    if nnz >= u32::MAX as usize || 3 * nf >= u32::MAX as usize {
        return Err(OperatorsError::TooLarge { nnz });
    }
    // Column v lists rows f + dF for d = 0, 1, 2 over the corners of v in face order
    // (increasing, since faces are increasing within each block).
    let incidence = mesh.vertex_faces();
    let col_ptr: Vec<u32> = std::iter::once(0)
        .chain((0..nv).scan(0u32, |acc, v| {
            *acc += 3 * incidence.corners_of(v).len() as u32;
            Some(*acc)
        }))
        .collect();
    let mut row_idx = vec![0u32; nnz];
    let mut values = vec![0.0; nnz];
    for (v, &start) in col_ptr[..nv].iter().enumerate() {
        let cs = incidence.corners_of(v);
        let mut s = start as usize;
        #[allow(clippy::needless_range_loop)] // d is also the row block
        for d in 0..3 {
            for &c in cs {
                let (f, k) = (c as usize / 3, c as usize % 3);
                row_idx[s] = (f + d * nf) as u32;
                values[s] = grads[f][k][d];
                s += 1;
            }
        }
    }
    let symbolic =
        faer::sparse::SymbolicSparseColMat::new_checked(3 * nf, nv, col_ptr, None, row_idx);
    Ok(faer::sparse::SparseColMat::new(symbolic, values))
}

/// Per-face gradient of a per-vertex function `u`.
///
/// # Errors
/// [`OperatorsError::LengthMismatch`] unless `u` has one value per vertex;
/// [`OperatorsError::DegenerateFaces`].
pub fn face_gradient(mesh: &TriMesh, u: &[f64]) -> Result<Vec<Vector3<f64>>> {
    check_len("per-vertex function", mesh.n_vertices(), u.len())?;
    let (grads, _) = hat_gradients(mesh, Degenerate::Error)?;
    Ok(mesh
        .faces()
        .par_iter()
        .zip(grads.par_iter())
        .map(|(t, g)| g[0] * u[t[0] as usize] + g[1] * u[t[1] as usize] + g[2] * u[t[2] as usize])
        .collect())
}

/// Integrated divergence `−Gᵀ·diag(A)·X` of a per-face vector field (libigl sign:
/// `divergence(∇u) = L u`). Accumulated in face order: deterministic.
///
/// ```
/// use meridian_operators::{gradient::{divergence, face_gradient}, laplacian::cotan_laplacian};
/// let s = meridian_mesh_core::shapes::icosphere(2)?;
/// let u: Vec<f64> = s.positions().iter().map(|p| p.z * p.z).collect();
/// let div = divergence(&s, &face_gradient(&s, &u)?)?;
/// let l = cotan_laplacian(&s)?;
/// let lu = &l * faer::col::ColRef::from_slice(&u);
/// assert!((0..u.len()).all(|i| (div[i] - lu[i]).abs() < 1e-12));
/// # Ok::<(), meridian_operators::OperatorsError>(())
/// ```
///
/// # Errors
/// [`OperatorsError::LengthMismatch`] unless `field` has one vector per face;
/// [`OperatorsError::NonFinite`]; [`OperatorsError::DegenerateFaces`].
pub fn divergence(mesh: &TriMesh, field: &[Vector3<f64>]) -> Result<Vec<f64>> {
    check_len("per-face vector field", mesh.n_faces(), field.len())?;
    if field.iter().any(|x| !x.iter().all(|c| c.is_finite())) {
        return Err(OperatorsError::NonFinite { what: "per-face vector field" });
    }
    let (grads, areas) = hat_gradients(mesh, Degenerate::Error)?;
    let mut div = vec![0.0; mesh.n_vertices()];
    for (f, t) in mesh.faces().iter().enumerate() {
        for k in 0..3 {
            div[t[k] as usize] -= areas[f] * grads[f][k].dot(&field[f]);
        }
    }
    Ok(div)
}

pub(crate) fn check_len(what: &'static str, expected: usize, got: usize) -> Result<()> {
    if expected == got {
        Ok(())
    } else {
        Err(OperatorsError::LengthMismatch { what, expected, got })
    }
}
