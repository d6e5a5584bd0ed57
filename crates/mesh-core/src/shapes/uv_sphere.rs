use std::f64::consts::{PI, TAU};

use nalgebra::Point3;

use crate::error::{MeshError, Result};
use crate::mesh::TriMesh;

/// Unit UV sphere: `n_lon` meridians and `n_lat` latitude bands, one vertex at each pole;
/// `n_lon·(n_lat − 1) + 2` vertices and `2·n_lon·(n_lat − 1)` faces.
///
/// ```
/// let s = meridian_mesh_core::shapes::uv_sphere(16, 8)?;
/// assert_eq!((s.n_vertices(), s.n_faces()), (16 * 7 + 2, 2 * 16 * 7));
/// # Ok::<(), meridian_mesh_core::MeshError>(())
/// ```
///
/// # Errors
/// [`MeshError::InvalidArgument`] unless `n_lon ≥ 3` and `n_lat ≥ 2`.
pub fn uv_sphere(n_lon: u32, n_lat: u32) -> Result<TriMesh> {
    if n_lon < 3 || n_lat < 2 {
        return Err(MeshError::InvalidArgument(format!(
            "uv sphere needs n_lon >= 3 and n_lat >= 2, got {n_lon} x {n_lat}"
        )));
    }
    let (nl, nt) = (n_lon as usize, n_lat as usize);
    let mut pos = Vec::with_capacity(nl * (nt - 1) + 2);
    pos.push(Point3::new(0.0, 0.0, 1.0));
    for i in 1..nt {
        let theta = PI * i as f64 / nt as f64;
        for j in 0..nl {
            let phi = TAU * j as f64 / nl as f64;
            pos.push(Point3::new(theta.sin() * phi.cos(), theta.sin() * phi.sin(), theta.cos()));
        }
    }
    let south = pos.len() as u32;
    pos.push(Point3::new(0.0, 0.0, -1.0));
    let ring = |i: usize, j: usize| (1 + (i - 1) * nl + j % nl) as u32;
    let mut faces = Vec::with_capacity(2 * nl * (nt - 1));
    for j in 0..nl {
        faces.push([0, ring(1, j), ring(1, j + 1)]);
    }
    for i in 1..nt - 1 {
        for j in 0..nl {
            let (a, b, c, d) = (ring(i, j), ring(i + 1, j), ring(i + 1, j + 1), ring(i, j + 1));
            faces.push([a, b, c]);
            faces.push([a, c, d]);
        }
    }
    for j in 0..nl {
        faces.push([south, ring(nt - 1, j + 1), ring(nt - 1, j)]);
    }
    TriMesh::new(pos, faces)
}
