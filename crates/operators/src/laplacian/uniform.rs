//! The uniform (graph) Laplacian.

use meridian_mesh_core::TriMesh;

use crate::error::Result;
use crate::pattern::{SparseMatrix, VertexPattern};

/// The graph Laplacian with libigl's sign: `L_ij = 1` for every edge `ij`, `L_ii = −deg(i)`
/// (negative semi-definite). Purely combinatorial: defined on every mesh, degenerate or
/// non-manifold (each edge counts once whatever its number of faces).
///
/// ```
/// let l = meridian_operators::laplacian::uniform_laplacian(&meridian_mesh_core::shapes::icosphere(0)?)?;
/// assert_eq!(l.to_dense()[(0, 0)], -5.0);
/// # Ok::<(), meridian_operators::OperatorsError>(())
/// ```
///
/// # Errors
/// [`crate::OperatorsError::TooLarge`] beyond `u32` indices.
pub fn uniform_laplacian(mesh: &TriMesh) -> Result<SparseMatrix> {
    let edges = mesh.edges();
    let pattern = VertexPattern::new(mesh.n_vertices(), edges.vertices())?;
    Ok(pattern.assemble_zero_row_sums(&vec![1.0; edges.len()]))
}
