//! Discrete exterior calculus on triangle meshes.
//!
//! Orientation and numbering come from [`meridian_mesh_core::Edges`]: edge `e = [a, b]` with
//! `a < b` is oriented `a → b`; faces are oriented by their corner order.
//!
//! - `d0` (`E × V`): `(d0 u)_e = u_b − u_a`;
//! - `d1` (`F × E`): `(d1 ω)_f = Σ_k ±ω_{e_k}`, `+` where the face runs along the edge's
//!   orientation (the discrete Stokes theorem: the circulation of ω around `f`);
//! - `⋆0 = diag(vertex area)` ([`crate::mass::MassKind`]; gpytoolbox's `dec_h0` is barycentric),
//!   `⋆1 = diag(½(cot α + cot β))` (the cotangent weights), `⋆2 = diag(1 / face area)`; the dual
//!   stars are their inverses, which exist when no diagonal entry is zero.
//!
//! `d1·d0 = 0` exactly (integer entries) and `−d0ᵀ ⋆1 d0` is the cotangent Laplacian. d0 and d1
//! are defined on every mesh (non-manifold edges just have more faces).

use faer::sparse::{SparseColMat, Triplet};
use meridian_mesh_core::TriMesh;

use crate::error::{OperatorsError, Result};
use crate::laplacian::{Degenerate, edge_cotan_weights};
use crate::mass::{MassKind, vertex_areas};
use crate::pattern::SparseMatrix;

pub(crate) fn from_triplets(
    nrows: usize,
    ncols: usize,
    t: &[Triplet<u32, u32, f64>],
) -> Result<SparseMatrix> {
    Ok(SparseColMat::try_new_from_triplets(nrows, ncols, t)?)
}

/// The exterior derivative on 0-forms, `E × V`.
///
/// ```
/// let s = meridian_mesh_core::shapes::icosphere(1)?;
/// let d0 = meridian_operators::dec::d0(&s)?;
/// let d1 = meridian_operators::dec::d1(&s)?;
/// let zero = &d1 * &d0;
/// assert!(zero.val().iter().all(|&v| v == 0.0));
/// # Ok::<(), meridian_operators::OperatorsError>(())
/// ```
///
/// # Errors
/// [`OperatorsError::TooLarge`] beyond `u32` indices.
pub fn d0(mesh: &TriMesh) -> Result<SparseMatrix> {
    let edges = mesh.edges();
    check_u32(2 * edges.len())?;
    let t: Vec<_> = edges
        .vertices()
        .iter()
        .enumerate()
        .flat_map(|(e, &[a, b])| [Triplet::new(e as u32, a, -1.0), Triplet::new(e as u32, b, 1.0)])
        .collect();
    from_triplets(edges.len(), mesh.n_vertices(), &t)
}

/// The exterior derivative on 1-forms, `F × E`.
///
/// # Errors
/// [`OperatorsError::TooLarge`] beyond `u32` indices.
pub fn d1(mesh: &TriMesh) -> Result<SparseMatrix> {
    let edges = mesh.edges();
    let faces = mesh.faces();
    check_u32(3 * faces.len())?;
    let t: Vec<_> = (0..faces.len())
        .flat_map(|f| {
            (0..3).map(move |k| {
                Triplet::new(f as u32, edges.face_edges()[f][k], edges.sign_in_face(faces, f, k))
            })
        })
        .collect();
    from_triplets(faces.len(), edges.len(), &t)
}

fn check_u32(nnz: usize) -> Result<()> {
    if nnz >= u32::MAX as usize { Err(OperatorsError::TooLarge { nnz }) } else { Ok(()) }
}

/// Diagonal of `⋆0`: the vertex areas of `kind`.
pub fn hodge_star0(mesh: &TriMesh, kind: MassKind) -> Vec<f64> {
    vertex_areas(mesh, kind)
}

/// Diagonal of `⋆1`: the cotangent weight `½(cot α + cot β)` of every edge.
///
/// # Errors
/// [`OperatorsError::DegenerateFaces`].
pub fn hodge_star1(mesh: &TriMesh) -> Result<Vec<f64>> {
    edge_cotan_weights(mesh, Degenerate::Error)
}

/// Diagonal of `⋆2`: one over every face area.
///
/// # Errors
/// [`OperatorsError::DegenerateFaces`] for zero-area faces.
pub fn hodge_star2(mesh: &TriMesh) -> Result<Vec<f64>> {
    let areas = meridian_mesh_core::geometry::face_areas(mesh);
    let bad: Vec<usize> = (0..areas.len()).filter(|&f| !(areas[f] > 0.0)).collect();
    if !bad.is_empty() {
        return Err(OperatorsError::DegenerateFaces { faces: bad });
    }
    Ok(areas.iter().map(|a| 1.0 / a).collect())
}

/// The dual star: the inverse of a diagonal star.
///
/// # Errors
/// [`OperatorsError::Singular`] naming the first zero (or non-finite) entry, e.g. a `⋆1` edge
/// whose cotangent weight vanishes (a cocircular quad).
pub fn dual(star: &[f64]) -> Result<Vec<f64>> {
    match star.iter().position(|&s| s == 0.0 || !s.is_finite()) {
        Some(i) => Err(OperatorsError::Singular {
            reason: format!("diagonal entry {i} of the Hodge star is {}", star[i]),
        }),
        None => Ok(star.iter().map(|s| 1.0 / s).collect()),
    }
}
