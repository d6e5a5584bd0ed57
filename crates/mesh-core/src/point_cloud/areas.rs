//! Per-point areas of an oriented point cloud, the weights of the point-cloud winding number.
//!
//! Each point gets the area of its Voronoi cell in its tangent plane among its `k` nearest
//! neighbours projected onto that plane (the estimate of Barill et al. 2018 and libigl's
//! `point_areas`), clipped to the square of half-side the farthest neighbour's projected
//! distance so that points on the rim of an open cloud stay finite.
//!
//! The neighbours come from the cloud's cached [`crate::spatial::KdTree`] (nearest first, ties by
//! lower index), one stack buffer per point; each area depends on its own neighbourhood alone,
//! so the result is the same bits for any thread count.

use nalgebra::{Point3, Vector3};
use rayon::prelude::*;

use super::cloud::PointCloud;
use crate::error::{MeshError, Result};
use crate::spatial::Neighbour;

/// Neighbours used by default (libigl's examples use 10–20).
pub const DEFAULT_NEIGHBOURS: usize = 12;

/// Largest neighbour count accepted (the clipping polygon lives on the stack).
pub const MAX_NEIGHBOURS: usize = 48;

/// The tangent-plane Voronoi area of every point of `cloud` among its `k` nearest neighbours
/// (the point itself not counted), from the cloud's normals.
///
/// `O(n k²)` after the kd-tree (built once per cloud and cached); parallel over points and
/// deterministic. A point whose neighbours all coincide with it gets area 0.
///
/// ```
/// use meridian_mesh_core::nalgebra::{Point3, Vector3};
/// use meridian_mesh_core::point_cloud::{PointCloud, point_areas};
/// // A regular grid of spacing 0.1 in the plane: interior cells have area 0.01.
/// let p: Vec<_> = (0..400).map(|i| Point3::new((i % 20) as f64 * 0.1, (i / 20) as f64 * 0.1, 0.0)).collect();
/// let cloud = PointCloud::new(p)?.with_normals(vec![Vector3::z(); 400])?;
/// let a = point_areas(&cloud, 12)?;
/// assert!((a[10 * 20 + 10] - 0.01).abs() < 1e-12);
/// # Ok::<(), meridian_mesh_core::MeshError>(())
/// ```
///
/// # Errors
/// [`MeshError::InvalidArgument`] unless `3 ≤ k ≤ MAX_NEIGHBOURS`; [`MeshError::MissingNormals`]
/// when the cloud has no normals (estimate them first with
/// [`super::PointCloud::with_estimated_normals`]).
pub fn point_areas(cloud: &PointCloud, k: usize) -> Result<Vec<f64>> {
    if !(3..=MAX_NEIGHBOURS).contains(&k) {
        return Err(MeshError::InvalidParameter {
            name: "k",
            reason: format!(
                "the point-area neighbour count must be in 3..={MAX_NEIGHBOURS}, got {k}"
            ),
        });
    }
    let normals = cloud.normals().ok_or(MeshError::MissingNormals)?;
    let positions = cloud.positions();
    if positions.len() == 1 {
        return Ok(vec![0.0]);
    }
    let tree = cloud.kd_tree()?;
    Ok((0..positions.len())
        .into_par_iter()
        .map_init(
            || Vec::with_capacity(MAX_NEIGHBOURS + 1),
            |found: &mut Vec<Neighbour>, i| {
                // The point itself is among its k + 1 nearest unless k + 1 duplicates of it
                // with lower indices come first; either way, keep the k nearest others.
                if tree.k_nearest_with(&positions[i], k + 1, found).is_err() {
                    return 0.0;
                }
                match found.iter().position(|n| n.index as usize == i) {
                    Some(me) => {
                        found.remove(me);
                    }
                    None => found.truncate(k),
                }
                let mut nb = [(0.0, 0u32); MAX_NEIGHBOURS];
                for (slot, n) in nb.iter_mut().zip(found.iter()) {
                    *slot = (n.distance_squared, n.index);
                }
                voronoi_area(positions, i, &normals[i], &nb[..found.len()])
            },
        )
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sphere_areas_sum_to_its_area_and_errors_are_typed() {
        let s = crate::shapes::icosphere(4).unwrap();
        let n: Vec<_> = s.positions().iter().map(|p| p.coords.normalize()).collect();
        let c = PointCloud::new(s.positions().to_vec()).unwrap().with_normals(n).unwrap();
        let total: f64 = point_areas(&c, DEFAULT_NEIGHBOURS).unwrap().iter().sum();
        assert!((total / (4.0 * std::f64::consts::PI) - 1.0).abs() < 0.01, "{total}");
        assert!(matches!(point_areas(&c.without_normals(), 12), Err(MeshError::MissingNormals)));
        for k in [2, MAX_NEIGHBOURS + 1] {
            assert!(matches!(
                point_areas(&c, k),
                Err(MeshError::InvalidParameter { name: "k", .. })
            ));
        }
    }

    #[test]
    fn duplicates_and_single_points() {
        let one = PointCloud::new(vec![Point3::origin()]).unwrap().with_normals(vec![Vector3::z()]);
        assert_eq!(point_areas(&one.unwrap(), 3).unwrap(), vec![0.0]);
        // Five copies of one point: no neighbour defines a bisector, so no area.
        let dup = PointCloud::new(vec![Point3::new(1.0, 1.0, 1.0); 5])
            .unwrap()
            .with_normals(vec![Vector3::x(); 5])
            .unwrap();
        assert_eq!(point_areas(&dup, 3).unwrap(), vec![0.0; 5]);
    }
}
