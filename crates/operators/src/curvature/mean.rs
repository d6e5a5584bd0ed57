//! Mean curvature from the cotangent Laplacian.

use meridian_mesh_core::geometry::{NormalWeighting, vertex_normals};
use meridian_mesh_core::{TriMesh, nalgebra::Vector3};
use rayon::prelude::*;

use crate::error::Result;
use crate::laplacian::{Degenerate, edge_cotan_weights};
use crate::mass::{MassKind, vertex_areas};

/// The mean curvature normal `Hn = −½ M⁻¹ L x` (Voronoi mass, libigl-sign cotangent `L`):
/// `n/r` at the vertices of a sphere of radius `r` with outward normals. Zero at vertices with
/// zero mass. On boundary vertices `Lx` also carries the boundary's curvature: not a surface
/// quantity there.
///
/// # Errors
/// [`crate::OperatorsError::DegenerateFaces`].
pub fn mean_curvature_normal(mesh: &TriMesh) -> Result<Vec<Vector3<f64>>> {
    let w = edge_cotan_weights(mesh, Degenerate::Error)?;
    let mass = vertex_areas(mesh, MassKind::Voronoi);
    let pos = mesh.positions();
    // L x accumulated per vertex in edge order: (Lx)_i = Σ_j w_ij (x_j − x_i).
    let mut lx = vec![Vector3::zeros(); mesh.n_vertices()];
    for (e, &[a, b]) in mesh.edges().vertices().iter().enumerate() {
        let d = (pos[b as usize] - pos[a as usize]) * w[e];
        lx[a as usize] += d;
        lx[b as usize] -= d;
    }
    Ok(lx
        .into_par_iter()
        .zip(mass.par_iter())
        .map(|(v, &m)| if m > 0.0 { v * (-0.5 / m) } else { Vector3::zeros() })
        .collect())
}

/// Pointwise mean curvature `±|Hn|`, positive where `Hn` points along the outward vertex
/// normal (convex, outward-oriented regions): `1/r` on a sphere.
///
/// ```
/// let s = meridian_mesh_core::shapes::icosphere(4)?;
/// let h = meridian_operators::curvature::mean_curvature(&s)?;
/// assert!(h.iter().all(|&h| (h - 1.0).abs() < 0.01));
/// # Ok::<(), meridian_operators::OperatorsError>(())
/// ```
///
/// # Errors
/// [`crate::OperatorsError::DegenerateFaces`].
pub fn mean_curvature(mesh: &TriMesh) -> Result<Vec<f64>> {
    let hn = mean_curvature_normal(mesh)?;
    let normals = vertex_normals(mesh, NormalWeighting::Area);
    Ok(hn
        .par_iter()
        .zip(normals.par_iter())
        .map(|(h, n)| if h.dot(n) < 0.0 { -h.norm() } else { h.norm() })
        .collect())
}
