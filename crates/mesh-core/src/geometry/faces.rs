use nalgebra::Vector3;
use rayon::prelude::*;

use crate::mesh::TriMesh;

/// Twice-area normal (unnormalised cross product) of each face.
fn cross(mesh: &TriMesh, f: usize) -> Vector3<f64> {
    let [a, b, c] = mesh.triangle(f);
    (b - a).cross(&(c - a))
}

/// Area of every face.
///
/// ```
/// let s = meridian_mesh_core::shapes::icosphere(3)?;
/// let area: f64 = meridian_mesh_core::geometry::face_areas(&s).iter().sum();
/// assert!((area - 4.0 * std::f64::consts::PI).abs() < 0.1);
/// # Ok::<(), meridian_mesh_core::MeshError>(())
/// ```
pub fn face_areas(mesh: &TriMesh) -> Vec<f64> {
    (0..mesh.n_faces()).into_par_iter().map(|f| 0.5 * cross(mesh, f).norm()).collect()
}

/// Unit normal of every face (right-hand rule over the corner order). A zero-area face gets the
/// zero vector, as libigl's `per_face_normals` with a zero default.
pub fn face_normals(mesh: &TriMesh) -> Vec<Vector3<f64>> {
    (0..mesh.n_faces())
        .into_par_iter()
        .map(|f| {
            let n = cross(mesh, f);
            let len = n.norm();
            if len > 0.0 { n / len } else { Vector3::zeros() }
        })
        .collect()
}

/// Total surface area, summed in face order over fixed chunks (deterministic for any thread
/// count).
pub fn total_area(mesh: &TriMesh) -> f64 {
    crate::par::sum_in_order(&face_areas(mesh))
}
