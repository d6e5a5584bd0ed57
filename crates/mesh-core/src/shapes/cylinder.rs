use std::f64::consts::TAU;

use nalgebra::Point3;

use crate::error::{MeshError, Result};
use crate::mesh::TriMesh;

/// Open cylinder (no caps) around the z axis, `z ∈ [−height/2, height/2]`, with `n_around`
/// vertices per ring and `n_along` bands: two boundary loops, χ = 0, normals pointing away from
/// the axis.
///
/// ```
/// let c = meridian_mesh_core::shapes::cylinder(1.0, 2.0, 24, 4)?;
/// assert_eq!(c.topology().boundary_loops().len(), 2);
/// assert_eq!(c.topology().euler_characteristic(), 0);
/// # Ok::<(), meridian_mesh_core::MeshError>(())
/// ```
///
/// # Errors
/// [`MeshError::InvalidArgument`] unless radius and height are positive and finite,
/// `n_around ≥ 3` and `n_along ≥ 1`.
pub fn cylinder(radius: f64, height: f64, n_around: u32, n_along: u32) -> Result<TriMesh> {
    let ok = radius > 0.0 && height > 0.0 && radius.is_finite() && height.is_finite();
    if !ok || n_around < 3 || n_along < 1 {
        return Err(MeshError::InvalidArgument(format!(
            "cylinder needs positive radius and height, n_around >= 3, n_along >= 1; got r={radius}, h={height}, {n_around}x{n_along}"
        )));
    }
    let (na, nz) = (n_around as usize, n_along as usize);
    let mut pos = Vec::with_capacity(na * (nz + 1));
    for k in 0..=nz {
        let z = height * (k as f64 / nz as f64 - 0.5);
        for j in 0..na {
            let phi = TAU * j as f64 / na as f64;
            pos.push(Point3::new(radius * phi.cos(), radius * phi.sin(), z));
        }
    }
    let id = |k: usize, j: usize| (k * na + j % na) as u32;
    let mut faces = Vec::with_capacity(2 * na * nz);
    for k in 0..nz {
        for j in 0..na {
            let (a, b, c, d) = (id(k, j), id(k, j + 1), id(k + 1, j + 1), id(k + 1, j));
            faces.push([a, b, c]);
            faces.push([a, c, d]);
        }
    }
    TriMesh::new(pos, faces)
}
