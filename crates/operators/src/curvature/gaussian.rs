//! Gaussian curvature by angle defect.

use std::f64::consts::TAU;

use meridian_mesh_core::TriMesh;
use meridian_mesh_core::geometry::corner_angles;

/// `2π − Σθ` at every vertex, boundary and unreferenced vertices included (libigl
/// `gaussian_curvature`, `gpytoolbox.angle_defect`): on the boundary this is `π` plus the
/// geodesic-curvature defect `π − Σθ`, not curvature; unreferenced vertices get `2π`.
///
/// ```
/// use meridian_operators::curvature::angle_defect;
/// let s = meridian_mesh_core::shapes::icosphere(3)?;
/// let total: f64 = angle_defect(&s).iter().sum();
/// assert!((total - 4.0 * std::f64::consts::PI).abs() < 1e-9); // Gauss–Bonnet, χ = 2
/// # Ok::<(), meridian_mesh_core::MeshError>(())
/// ```
pub fn angle_defect(mesh: &TriMesh) -> Vec<f64> {
    let angles = corner_angles(mesh);
    let mut sum = vec![0.0; mesh.n_vertices()];
    for (t, a) in mesh.faces().iter().zip(&angles) {
        for k in 0..3 {
            sum[t[k] as usize] += a[k];
        }
    }
    sum.into_iter().map(|s| TAU - s).collect()
}

/// Integrated Gaussian curvature: [`angle_defect`] at interior vertices, `0` on boundary and
/// unreferenced vertices (where the angle defect is not a curvature).
pub fn gaussian_curvature(mesh: &TriMesh) -> Vec<f64> {
    let boundary = mesh.edges().boundary_vertices(mesh.n_vertices());
    let mut used = vec![false; mesh.n_vertices()];
    for t in mesh.faces() {
        for &v in t {
            used[v as usize] = true;
        }
    }
    angle_defect(mesh)
        .into_iter()
        .enumerate()
        .map(|(v, k)| if boundary[v] || !used[v] { 0.0 } else { k })
        .collect()
}
