use std::f64::consts::TAU;

use nalgebra::Point3;

use crate::error::{MeshError, Result};
use crate::mesh::TriMesh;

/// Planar grid over the unit square `[0, 1]²` in the plane z = 0, `nx × ny` cells each split
/// into two triangles; normals +z, one boundary loop, χ = 1.
///
/// ```
/// let g = meridian_mesh_core::shapes::grid(4, 3)?;
/// assert_eq!((g.n_vertices(), g.n_faces()), (5 * 4, 2 * 4 * 3));
/// # Ok::<(), meridian_mesh_core::MeshError>(())
/// ```
///
/// # Errors
/// [`MeshError::InvalidArgument`] unless both resolutions are at least 1.
pub fn grid(nx: u32, ny: u32) -> Result<TriMesh> {
    if nx < 1 || ny < 1 {
        return Err(MeshError::InvalidArgument(format!("grid needs nx, ny >= 1, got {nx}x{ny}")));
    }
    let (nx, ny) = (nx as usize, ny as usize);
    let mut pos = Vec::with_capacity((nx + 1) * (ny + 1));
    for j in 0..=ny {
        for i in 0..=nx {
            pos.push(Point3::new(i as f64 / nx as f64, j as f64 / ny as f64, 0.0));
        }
    }
    let id = |i: usize, j: usize| (j * (nx + 1) + i) as u32;
    let mut faces = Vec::with_capacity(2 * nx * ny);
    for j in 0..ny {
        for i in 0..nx {
            let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
            faces.push([a, b, c]);
            faces.push([a, c, d]);
        }
    }
    TriMesh::new(pos, faces)
}

/// Circular disk of radius `radius` centred at the origin in the plane z = 0: a centre vertex and
/// `n_rings` rings of `n_sectors` vertices; normals +z, one boundary loop of `n_sectors` vertices,
/// χ = 1.
///
/// ```
/// let d = meridian_mesh_core::shapes::disk(1.0, 3, 12)?;
/// assert_eq!(d.n_vertices(), 1 + 3 * 12);
/// # Ok::<(), meridian_mesh_core::MeshError>(())
/// ```
///
/// # Errors
/// [`MeshError::InvalidArgument`] unless `radius` is positive and finite, `n_rings ≥ 1` and
/// `n_sectors ≥ 3`.
pub fn disk(radius: f64, n_rings: u32, n_sectors: u32) -> Result<TriMesh> {
    if !(radius > 0.0 && radius.is_finite()) || n_rings < 1 || n_sectors < 3 {
        return Err(MeshError::InvalidArgument(format!(
            "disk needs radius > 0, n_rings >= 1, n_sectors >= 3; got r={radius}, {n_rings}x{n_sectors}"
        )));
    }
    let (nr, ns) = (n_rings as usize, n_sectors as usize);
    let mut pos = Vec::with_capacity(1 + nr * ns);
    pos.push(Point3::origin());
    for k in 1..=nr {
        let r = radius * k as f64 / nr as f64;
        for j in 0..ns {
            let phi = TAU * j as f64 / ns as f64;
            pos.push(Point3::new(r * phi.cos(), r * phi.sin(), 0.0));
        }
    }
    let id = |k: usize, j: usize| (1 + (k - 1) * ns + j % ns) as u32;
    let mut faces = Vec::with_capacity(ns * (2 * nr - 1));
    for j in 0..ns {
        faces.push([0, id(1, j), id(1, j + 1)]);
    }
    for k in 1..nr {
        for j in 0..ns {
            let (a, b, c, d) = (id(k, j), id(k + 1, j), id(k + 1, j + 1), id(k, j + 1));
            faces.push([a, b, c]);
            faces.push([a, c, d]);
        }
    }
    TriMesh::new(pos, faces)
}
