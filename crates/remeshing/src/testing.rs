//! Test fixtures (the `testing` feature): meshes with holes for the hole-filling tests and the
//! remeshing step of `meridian demo`. Not part of the library API.

use meridian_mesh_core::nalgebra::Vector3;
use meridian_mesh_core::{MeshError, TriMesh};

/// `mesh` without the faces whose vertices all lie within `radius` of the point `at`, for each
/// `(at, radius)` of `holes` (on the unit sphere, each removes a cap: one hole).
///
/// ```
/// use meridian_mesh_core::nalgebra::Vector3;
/// let s = meridian_mesh_core::shapes::icosphere(3)?;
/// let holed = meridian_remeshing::testing::punch(&s, &[(Vector3::z(), 0.5)])?;
/// assert_eq!(holed.topology().boundary_loops().len(), 1);
/// # Ok::<(), meridian_mesh_core::MeshError>(())
/// ```
///
/// # Errors
/// [`MeshError`] when the holes leave no face.
pub fn punch(mesh: &TriMesh, holes: &[(Vector3<f64>, f64)]) -> Result<TriMesh, MeshError> {
    let p = mesh.positions();
    let faces = mesh
        .faces()
        .iter()
        .copied()
        .filter(|f| {
            !holes.iter().any(|(at, r)| f.iter().all(|&v| (p[v as usize].coords - at).norm() < *r))
        })
        .collect();
    TriMesh::new(p.to_vec(), faces)
}
