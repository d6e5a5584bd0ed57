use std::f64::consts::TAU;

use nalgebra::Point3;

use crate::error::{MeshError, Result};
use crate::mesh::TriMesh;

/// Torus around the z axis with major radius `major` and minor radius `minor`, sampled on a
/// `n_major × n_minor` grid of (u, v) angles; `2·n_major·n_minor` faces, genus 1.
///
/// ```
/// let t = meridian_mesh_core::shapes::torus(1.0, 0.25, 32, 16)?;
/// assert_eq!(t.n_faces(), 2 * 32 * 16);
/// # Ok::<(), meridian_mesh_core::MeshError>(())
/// ```
///
/// # Errors
/// [`MeshError::InvalidArgument`] unless `0 < minor < major` and both resolutions are at least 3.
pub fn torus(major: f64, minor: f64, n_major: u32, n_minor: u32) -> Result<TriMesh> {
    if !(minor > 0.0 && major > minor && major.is_finite()) || n_major < 3 || n_minor < 3 {
        return Err(MeshError::InvalidArgument(format!(
            "torus needs 0 < minor < major and resolutions >= 3, got R={major}, r={minor}, {n_major}x{n_minor}"
        )));
    }
    let (nu, nv) = (n_major as usize, n_minor as usize);
    let mut pos = Vec::with_capacity(nu * nv);
    for i in 0..nu {
        let u = TAU * i as f64 / nu as f64;
        for j in 0..nv {
            let v = TAU * j as f64 / nv as f64;
            let r = major + minor * v.cos();
            pos.push(Point3::new(r * u.cos(), r * u.sin(), minor * v.sin()));
        }
    }
    let id = |i: usize, j: usize| ((i % nu) * nv + (j % nv)) as u32;
    let mut faces = Vec::with_capacity(2 * nu * nv);
    for i in 0..nu {
        for j in 0..nv {
            let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
            faces.push([a, b, c]);
            faces.push([a, c, d]);
        }
    }
    TriMesh::new(pos, faces)
}

/// [`torus`] with texture coordinates: the `(n_major + 1) × (n_minor + 1)` grid of `(i / n_major,
/// j / n_minor)`, per face corner, so the UVs have seams along the two circles where an angle
/// wraps (`n_major + n_minor` seam edges), as every textured closed mesh does.
///
/// ```
/// let t = meridian_mesh_core::shapes::textured_torus(1.0, 0.25, 8, 4)?;
/// assert_eq!(t.uv_seam_edges().len(), 8 + 4);
/// assert_eq!(t.split()?.mesh.n_vertices(), 9 * 5);
/// # Ok::<(), meridian_mesh_core::MeshError>(())
/// ```
///
/// # Errors
/// As [`torus`].
pub fn textured_torus(
    major: f64,
    minor: f64,
    n_major: u32,
    n_minor: u32,
) -> Result<crate::seamed::SeamedMesh> {
    let mesh = torus(major, minor, n_major, n_minor)?;
    let (nu, nv) = (n_major as usize, n_minor as usize);
    let uv = (0..=nu)
        .flat_map(|i| (0..=nv).map(move |j| [i as f64 / nu as f64, j as f64 / nv as f64]))
        .collect();
    // Face order as in `torus`: two faces per grid cell (i, j), the wrapped corners at i = nu
    // or j = nv getting UV 1 instead of 0.
    let id = |i: usize, j: usize| (i * (nv + 1) + j) as u32;
    let mut corners = Vec::with_capacity(2 * nu * nv);
    for i in 0..nu {
        for j in 0..nv {
            let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
            corners.push([a, b, c]);
            corners.push([a, c, d]);
        }
    }
    let uvs = crate::seamed::CornerAttribute::new(uv, corners)?;
    crate::seamed::SeamedMesh::new(mesh, Some(uvs), None)
}
