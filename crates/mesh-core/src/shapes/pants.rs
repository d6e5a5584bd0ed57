use std::f64::consts::TAU;

use nalgebra::Point3;

use crate::error::{MeshError, Result};
use crate::mesh::TriMesh;

/// Radius of the two holes of [`pants`] (each sits in a unit square).
const HOLE_RADIUS: f64 = 0.25;

/// Positions and faces of a mesh under construction.
pub(super) type Parts = (Vec<Point3<f64>>, Vec<[u32; 3]>);

/// The flat pants as (positions, faces); shared with [`super::double_torus`].
pub(super) fn pants_parts(n_around: u32, n_rings: u32) -> Result<Parts> {
    if n_around < 8 || n_around % 8 != 0 || n_rings < 1 {
        return Err(MeshError::InvalidArgument(format!(
            "pants needs n_around a positive multiple of 8 and n_rings >= 1, got {n_around}, {n_rings}"
        )));
    }
    let (n, nr) = (n_around as usize, n_rings as usize);
    // Each unit cell [c − ½, c + ½] × [0, 1] is an annulus between its square outline and a
    // circular hole, meshed along rays from the cell centre. The square is sampled where the rays
    // cross it; with n a multiple of 8 the corners are samples and the two cells sample their
    // common side x = 1 at the same points, which are welded.
    let point = |cx: f64, i: usize, r: usize| {
        let theta = TAU * i as f64 / n as f64;
        let (s, c) = theta.sin_cos();
        let sq = 0.5 / c.abs().max(s.abs());
        let t = r as f64 / nr as f64;
        let rho = (1.0 - t) * sq + t * HOLE_RADIUS;
        Point3::new(cx + rho * c, 0.5 + rho * s, 0.0)
    };
    let per_cell = n * (nr + 1);
    let mut pos = Vec::with_capacity(2 * per_cell);
    for r in 0..=nr {
        for i in 0..n {
            pos.push(point(0.5, i, r));
        }
    }
    // Right cell: index map (i, r) → vertex; its left side (angles π ± π/4) reuses the left
    // cell's right side, mirrored: right (n/2 + j) ↔ left (−j).
    let mut right = vec![0u32; per_cell];
    for r in 0..=nr {
        for i in 0..n {
            let j = (i + n - n / 2) % n; // i = n/2 + j (mod n)
            let shared = r == 0 && (j <= n / 8 || j >= n - n / 8);
            right[r * n + i] = if shared {
                ((n - j) % n) as u32
            } else {
                pos.push(point(1.5, i, r));
                (pos.len() - 1) as u32
            };
        }
    }
    let left = |r: usize, i: usize| (r * n + i % n) as u32;
    let right_id = |r: usize, i: usize| right[r * n + i % n];
    let mut faces = Vec::with_capacity(4 * n * nr);
    for cell in 0..2 {
        for r in 0..nr {
            for i in 0..n {
                let id = |r, i| if cell == 0 { left(r, i) } else { right_id(r, i) };
                let (a, b, c, d) = (id(r, i), id(r, i + 1), id(r + 1, i + 1), id(r + 1, i));
                faces.push([a, b, c]);
                faces.push([a, c, d]);
            }
        }
    }
    Ok((pos, faces))
}

/// A pair of pants: the rectangle `[0, 2] × [0, 1]` with two circular holes of radius ¼,
/// triangulated on rays from the hole centres (`n_around` per hole, a multiple of 8) with
/// `n_rings` rings; lifted off the plane by `z = lift·((x − 1)² + (y − ½)²)`. One component,
/// three boundary loops, χ = −1, genus 0, normals +z.
///
/// ```
/// let p = meridian_mesh_core::shapes::pants(16, 3, 0.2)?;
/// let t = p.topology();
/// assert_eq!((t.euler_characteristic(), t.boundary_loops().len(), t.genus()), (-1, 3, Some(0)));
/// # Ok::<(), meridian_mesh_core::MeshError>(())
/// ```
///
/// # Errors
/// [`MeshError::InvalidArgument`] unless `n_around` is a positive multiple of 8, `n_rings ≥ 1`
/// and `lift` is finite.
pub fn pants(n_around: u32, n_rings: u32, lift: f64) -> Result<TriMesh> {
    if !lift.is_finite() {
        return Err(MeshError::InvalidParameter {
            name: "lift",
            reason: format!("pants lift must be finite, got {lift}"),
        });
    }
    let (mut pos, faces) = pants_parts(n_around, n_rings)?;
    for p in &mut pos {
        p.z = lift * ((p.x - 1.0).powi(2) + (p.y - 0.5).powi(2));
    }
    TriMesh::new(pos, faces)
}
