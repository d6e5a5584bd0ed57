//! The cotangent Laplacian (libigl `cotmatrix`).

use meridian_mesh_core::{TriMesh, nalgebra::Vector3};
use rayon::prelude::*;

use crate::error::{OperatorsError, Result};
use crate::pattern::{SparseMatrix, VertexPattern};

/// A face is degenerate when twice its area is at most this fraction of its longest squared
/// edge, i.e. when its smallest angle is below about `1e-12` rad: its cotangents would exceed
/// `1e12` and carry no correct digit.
pub(crate) const DEGENERATE_RATIO: f64 = 1e-12;

/// What to do with degenerate (zero-area) faces.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Degenerate {
    /// Fail with [`OperatorsError::DegenerateFaces`] naming them (the default).
    #[default]
    Error,
    /// Opt-in regularisation: degenerate faces contribute nothing (their cotangents are taken as
    /// zero). The operator stays finite but is no longer consistent there; the intrinsic Delaunay
    /// Laplacian is the principled alternative for needles.
    Skip,
}

/// Options of [`cotan_laplacian_with`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct CotanParams {
    /// Degenerate-face policy.
    pub degenerate: Degenerate,
}

/// The three corner cotangents of a triangle (entry `k` for corner `k`), or `None` when the
/// triangle is degenerate (twice its area at most `DEGENERATE_RATIO` times its longest squared
/// edge).
#[inline]
pub(crate) fn triangle_cotangents(p: [Vector3<f64>; 3]) -> Option<[f64; 3]> {
    let e = [p[2] - p[1], p[0] - p[2], p[1] - p[0]]; // e[k] is opposite corner k
    let cross = e[1].cross(&e[2]);
    let dbl_area = cross.norm();
    let lmax = e.iter().map(|v| v.norm_squared()).fold(0.0, f64::max);
    if !(dbl_area > DEGENERATE_RATIO * lmax) {
        return None;
    }
    // Corner k lies between edges e[k+1] and e[k+2] (pointing in and out of the corner):
    // cot = (u·v)/|u×v| with u = −e[k+2], v = e[k+1].
    let cot = |k: usize| -e[(k + 1) % 3].dot(&e[(k + 2) % 3]) / dbl_area;
    Some([cot(0), cot(1), cot(2)])
}

/// Cotangent of every face corner: `[f][k]` is the cotangent of the angle at corner `k`.
///
/// # Errors
/// [`OperatorsError::DegenerateFaces`] under [`Degenerate::Error`].
pub fn corner_cotangents(mesh: &TriMesh, degenerate: Degenerate) -> Result<Vec<[f64; 3]>> {
    let pos = mesh.positions();
    let cots: Vec<Option<[f64; 3]>> = mesh
        .faces()
        .par_iter()
        .map(|t| {
            triangle_cotangents([
                pos[t[0] as usize].coords,
                pos[t[1] as usize].coords,
                pos[t[2] as usize].coords,
            ])
        })
        .collect();
    if degenerate == Degenerate::Error {
        let bad: Vec<usize> =
            cots.par_iter().enumerate().filter(|(_, c)| c.is_none()).map(|(f, _)| f).collect();
        if !bad.is_empty() {
            return Err(OperatorsError::DegenerateFaces { faces: bad });
        }
    }
    Ok(cots.into_par_iter().map(|c| c.unwrap_or([0.0; 3])).collect())
}

/// Weight `½ Σ cot` of every edge of [`TriMesh::edges`] (one term per incident face; one for
/// boundary edges, several for non-manifold ones), summed in face order.
///
/// # Errors
/// As [`corner_cotangents`].
pub fn edge_cotan_weights(mesh: &TriMesh, degenerate: Degenerate) -> Result<Vec<f64>> {
    let cots = corner_cotangents(mesh, degenerate)?;
    Ok(edge_weights_from_corners(mesh, &cots))
}

pub(crate) fn edge_weights_from_corners(mesh: &TriMesh, cots: &[[f64; 3]]) -> Vec<f64> {
    let edges = mesh.edges();
    let fe = edges.face_edges();
    (0..edges.len())
        .into_par_iter()
        .map(|e| {
            let mut w = 0.0;
            for &f in edges.faces_of(e) {
                let f = f as usize;
                for k in 0..3 {
                    if fe[f][k] as usize == e {
                        w += 0.5 * cots[f][k];
                    }
                }
            }
            w
        })
        .collect()
}

/// The cotangent Laplacian with libigl's sign: `L_ij = ½(cot α + cot β)`, `L_ii = −Σ_j L_ij`,
/// negative semi-definite. Unreferenced vertices get an explicit zero row.
///
/// ```
/// use meridian_operators::laplacian::cotan_laplacian;
/// let sphere = meridian_mesh_core::shapes::icosphere(2)?;
/// let l = cotan_laplacian(&sphere)?;
/// assert_eq!(l.nrows(), sphere.n_vertices());
/// # Ok::<(), meridian_operators::OperatorsError>(())
/// ```
///
/// # Errors
/// [`OperatorsError::DegenerateFaces`] when a face has (numerically) zero area; see
/// [`cotan_laplacian_with`] for the opt-in regularisation.
pub fn cotan_laplacian(mesh: &TriMesh) -> Result<SparseMatrix> {
    cotan_laplacian_with(mesh, &CotanParams::default())
}

/// [`cotan_laplacian`] with options.
///
/// # Errors
/// As [`cotan_laplacian`] under [`Degenerate::Error`]; [`OperatorsError::TooLarge`] beyond `u32`
/// indices.
pub fn cotan_laplacian_with(mesh: &TriMesh, params: &CotanParams) -> Result<SparseMatrix> {
    cotan_laplacian_from_corners(mesh, &corner_cotangents(mesh, params.degenerate)?)
}

/// [`cotan_laplacian`] from corner cotangents already computed ([`corner_cotangents`], one
/// `[f64; 3]` per face), for callers that need both (ARAP's weights and its system).
///
/// # Errors
/// [`OperatorsError::LengthMismatch`] unless there is one entry per face;
/// [`OperatorsError::TooLarge`] beyond `u32` indices.
pub fn cotan_laplacian_from_corners(mesh: &TriMesh, cots: &[[f64; 3]]) -> Result<SparseMatrix> {
    if cots.len() != mesh.n_faces() {
        return Err(OperatorsError::LengthMismatch {
            what: "corner cotangents",
            expected: mesh.n_faces(),
            got: cots.len(),
        });
    }
    let w = edge_weights_from_corners(mesh, cots);
    let pattern = VertexPattern::new(mesh.n_vertices(), mesh.edges().vertices())?;
    Ok(pattern.assemble_zero_row_sums(&w))
}

#[cfg(test)]
mod tests {
    use super::*;
    use meridian_mesh_core::nalgebra::Point3;

    #[test]
    fn right_triangle_weights() {
        // Right angle at corner 0: cot 0 there, cot 1 = 1 at the two 45° corners.
        let m = TriMesh::new(
            vec![
                Point3::new(0.0, 0.0, 0.0),
                Point3::new(1.0, 0.0, 0.0),
                Point3::new(0.0, 1.0, 0.0),
            ],
            vec![[0, 1, 2]],
        )
        .unwrap();
        let l = cotan_laplacian(&m).unwrap().to_dense();
        assert!((l[(1, 2)] - 0.0).abs() < 1e-15);
        assert!((l[(0, 1)] - 0.5).abs() < 1e-15);
        assert!((l[(0, 2)] - 0.5).abs() < 1e-15);
        assert!((l[(0, 0)] + 1.0).abs() < 1e-15);
    }

    #[test]
    fn degenerate_faces_are_named_or_skipped() {
        let m = TriMesh::new(
            vec![
                Point3::new(0.0, 0.0, 0.0),
                Point3::new(1.0, 0.0, 0.0),
                Point3::new(0.0, 1.0, 0.0),
                Point3::new(2.0, 0.0, 0.0),
            ],
            vec![[0, 1, 2], [0, 1, 3]],
        )
        .unwrap();
        match cotan_laplacian(&m) {
            Err(OperatorsError::DegenerateFaces { faces }) => assert_eq!(faces, vec![1]),
            other => panic!("expected a degenerate-face error, got {other:?}"),
        }
        let l = cotan_laplacian_with(&m, &CotanParams { degenerate: Degenerate::Skip }).unwrap();
        assert!(l.val().iter().all(|v| v.is_finite()));
        assert_eq!(l.to_dense()[(0, 3)], 0.0);
    }
}
