//! Per-point areas of an oriented point cloud, for the point-cloud winding number.
//!
//! Each point gets the area of its Voronoi cell in its tangent plane among its `k` nearest
//! neighbours projected onto that plane (the estimate of Barill et al. 2018 and libigl's
//! `point_areas`), clipped to the square of half-side the farthest neighbour's projected
//! distance so that points on the rim of an open cloud stay finite.

use nalgebra::{Point3, Vector3};
use rayon::prelude::*;

use crate::error::{InsideOutsideError, Result};
use crate::knn::Grid;

/// Neighbours used by default (libigl's examples use 10–20).
pub const DEFAULT_NEIGHBOURS: usize = 12;

/// Largest neighbour count accepted (the clipping polygon lives on the stack).
pub const MAX_NEIGHBOURS: usize = 48;

/// The tangent-plane Voronoi area of every point among its `k` nearest neighbours.
///
/// `normals` need not be oriented, only non-zero. `O(n k²)` after a grid build; parallel over
/// points and deterministic.
///
/// ```
/// use meridian_inside_outside::point_areas;
/// use nalgebra::{Point3, Vector3};
/// // A regular grid of spacing 0.1 in the plane: interior cells have area 0.01.
/// let p: Vec<_> = (0..400).map(|i| Point3::new((i % 20) as f64 * 0.1, (i / 20) as f64 * 0.1, 0.0)).collect();
/// let n = vec![Vector3::z(); p.len()];
/// let a = point_areas(&p, &n, 12)?;
/// assert!((a[10 * 20 + 10] - 0.01).abs() < 1e-12);
/// # Ok::<(), meridian_inside_outside::InsideOutsideError>(())
/// ```
///
/// # Errors
/// [`InsideOutsideError::InvalidParameter`] unless `3 ≤ k ≤ MAX_NEIGHBOURS`;
/// [`InsideOutsideError::Empty`], [`InsideOutsideError::LengthMismatch`].
pub fn point_areas(
    positions: &[Point3<f64>],
    normals: &[Vector3<f64>],
    k: usize,
) -> Result<Vec<f64>> {
    if !(3..=MAX_NEIGHBOURS).contains(&k) {
        return Err(InsideOutsideError::InvalidParameter(format!(
            "the neighbour count must be in 3..={MAX_NEIGHBOURS}, got {k}"
        )));
    }
    if positions.is_empty() {
        return Err(InsideOutsideError::Empty { what: "the point cloud has no points" });
    }
    if normals.len() != positions.len() {
        return Err(InsideOutsideError::LengthMismatch {
            name: "normals",
            expected: positions.len(),
            got: normals.len(),
        });
    }
    if positions.len() == 1 {
        return Ok(vec![0.0]);
    }
    let grid = Grid::new(positions);
    Ok((0..positions.len())
        .into_par_iter()
        .map(|i| {
            let mut nb = [(0.0, 0u32); MAX_NEIGHBOURS];
            let found = grid.nearest(positions, i, &mut nb[..k]);
            voronoi_area(positions, i, &normals[i], &nb[..found])
        })
        .collect())
}

fn voronoi_area(pos: &[Point3<f64>], i: usize, n: &Vector3<f64>, nb: &[(f64, u32)]) -> f64 {
    let len = n.norm();
    if len.is_nan() || len <= 0.0 || nb.is_empty() {
        return 0.0;
    }
    let n = n / len;
    let t1 = n.cross(&if n.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() }).normalize();
    let t2 = n.cross(&t1);
    let mut proj = [[0.0; 2]; MAX_NEIGHBOURS];
    let mut half: f64 = 0.0;
    for (p, &(_, j)) in proj.iter_mut().zip(nb) {
        let d = pos[j as usize] - pos[i];
        *p = [d.dot(&t1), d.dot(&t2)];
        half = half.max(p[0].abs()).max(p[1].abs());
    }
    if half == 0.0 {
        return 0.0;
    }
    // Sutherland–Hodgman against each bisector {x : x·d ≤ |d|²/2}, on stack buffers.
    const CAP: usize = MAX_NEIGHBOURS + 8;
    let mut poly = [[0.0; 2]; CAP];
    let mut next = [[0.0; 2]; CAP];
    poly[..4].copy_from_slice(&[[-half, -half], [half, -half], [half, half], [-half, half]]);
    let mut m = 4;
    for d in &proj[..nb.len()] {
        let c = 0.5 * (d[0] * d[0] + d[1] * d[1]);
        if c == 0.0 {
            continue; // a duplicate point: no bisector
        }
        let side = |p: &[f64; 2]| p[0] * d[0] + p[1] * d[1] - c;
        let mut out = 0;
        for a in 0..m {
            let (p, q) = (poly[a], poly[(a + 1) % m]);
            let (sp, sq) = (side(&p), side(&q));
            if sp <= 0.0 {
                next[out] = p;
                out += 1;
            }
            if (sp < 0.0 && sq > 0.0) || (sp > 0.0 && sq < 0.0) {
                let t = sp / (sp - sq);
                next[out] = [p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])];
                out += 1;
            }
        }
        std::mem::swap(&mut poly, &mut next);
        m = out;
        if m < 3 {
            return 0.0;
        }
    }
    let mut area = 0.0;
    for a in 0..m {
        let (p, q) = (poly[a], poly[(a + 1) % m]);
        area += p[0] * q[1] - p[1] * q[0];
    }
    0.5 * area.abs()
}
