//! A spatially coherent processing order of the source points.
//!
//! The correspondence search costs a few cache misses per query when consecutive queries land in
//! unrelated parts of the target's tree; visiting the source in Morton (Z-curve) order of its
//! points makes consecutive queries neighbours, so their tree paths and leaves are mostly still
//! cached. A rigid motion keeps neighbours neighbours, so one order serves every iteration. The
//! order is a pure function of the points (ties by index), hence the same for any thread count.

use meridian_mesh_core::nalgebra::Point3;
use meridian_mesh_core::spatial::{MortonGrid, morton_order};

/// The points sorted along the Z-curve of their bounding box (ties by input index).
pub fn morton_sorted(points: &[Point3<f64>]) -> Vec<Point3<f64>> {
    morton_order(points, MortonGrid::Cubic).into_iter().map(|i| points[i as usize]).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sorted_is_a_permutation_in_z_order() {
        let pts: Vec<_> = (0..64)
            .map(|i| Point3::new(f64::from(i % 4), f64::from((i / 4) % 4), f64::from(i / 16)))
            .rev()
            .collect();
        let s = morton_sorted(&pts);
        assert_eq!(s.len(), pts.len());
        assert_eq!(s[0], Point3::origin());
        assert_eq!(s[1], Point3::new(1.0, 0.0, 0.0));
        assert_eq!(s[2], Point3::new(0.0, 1.0, 0.0));
        let mut a: Vec<_> = s.iter().map(|p| (p.x, p.y, p.z)).collect();
        let mut b: Vec<_> = pts.iter().map(|p| (p.x, p.y, p.z)).collect();
        a.sort_by(|u, v| u.partial_cmp(v).unwrap_or(std::cmp::Ordering::Equal));
        b.sort_by(|u, v| u.partial_cmp(v).unwrap_or(std::cmp::Ordering::Equal));
        assert_eq!(a, b);
        assert!(morton_sorted(&[]).is_empty());
    }
}
