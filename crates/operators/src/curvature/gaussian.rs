//! Gaussian curvature by angle defect.

use std::f64::consts::TAU;

use meridian_mesh_core::TriMesh;
use rayon::prelude::*;

/// Interior angle at every face corner, `atan2(|u × v|, u · v)` (stable for needles; a
/// zero-area face has angles 0 and π, a zero-length edge gives 0).
pub fn corner_angles(mesh: &TriMesh) -> Vec<[f64; 3]> {
    let pos = mesh.positions();
    mesh.faces()
        .par_iter()
        .map(|t| {
            let p = [pos[t[0] as usize], pos[t[1] as usize], pos[t[2] as usize]];
            let ang = |k: usize| {
                let u = p[(k + 1) % 3] - p[k];
                let v = p[(k + 2) % 3] - p[k];
                u.cross(&v).norm().atan2(u.dot(&v))
            };
            [ang(0), ang(1), ang(2)]
        })
        .collect()
}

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

/// Vertices on a boundary edge (an edge with one face).
pub fn boundary_vertices(mesh: &TriMesh) -> Vec<bool> {
    let edges = mesh.edges();
    let mut b = vec![false; mesh.n_vertices()];
    for e in edges.boundary() {
        let [x, y] = edges.vertices()[e];
        b[x as usize] = true;
        b[y as usize] = true;
    }
    b
}

/// Integrated Gaussian curvature: [`angle_defect`] at interior vertices, `0` on boundary and
/// unreferenced vertices (where the angle defect is not a curvature).
pub fn gaussian_curvature(mesh: &TriMesh) -> Vec<f64> {
    let boundary = boundary_vertices(mesh);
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
