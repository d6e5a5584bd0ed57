//! A spatially coherent processing order of the source points.
//!
//! The correspondence search costs a few cache misses per query when consecutive queries land in
//! unrelated parts of the target's tree; visiting the source in Morton (Z-curve) order of its
//! points makes consecutive queries neighbours, so their tree paths and leaves are mostly still
//! cached. A rigid motion keeps neighbours neighbours, so one order serves every iteration. The
//! order is a pure function of the points (ties by index), hence the same for any thread count.

use meridian_mesh_core::nalgebra::Point3;

/// Bits per axis of the Morton code.
const BITS: u32 = 21;

/// The points sorted along the Z-curve of their bounding box (ties by input index).
pub fn morton_sorted(points: &[Point3<f64>]) -> Vec<Point3<f64>> {
    let Some(first) = points.first() else { return Vec::new() };
    let (mut lo, mut hi) = (first.coords, first.coords);
    for p in points {
        lo = lo.inf(&p.coords);
        hi = hi.sup(&p.coords);
    }
    let extent = (hi - lo).max();
    let scale = if extent > 0.0 { f64::from((1u32 << BITS) - 1) / extent } else { 0.0 };
    let mut keyed: Vec<(u64, u32)> = points
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let c = (p.coords - lo) * scale;
            // Finite inputs are checked when the source is built; `as` saturates anyway.
            let code = spread(c.x as u64) | (spread(c.y as u64) << 1) | (spread(c.z as u64) << 2);
            (code, i as u32)
        })
        .collect();
    keyed.sort_unstable();
    keyed.into_iter().map(|(_, i)| points[i as usize]).collect()
}

/// Spreads the low 21 bits of `v` to every third bit.
fn spread(v: u64) -> u64 {
    let mut x = v & 0x1f_ffff;
    x = (x | (x << 32)) & 0x001f_0000_0000_ffff;
    x = (x | (x << 16)) & 0x001f_0000_ff00_00ff;
    x = (x | (x << 8)) & 0x100f_00f0_0f00_f00f;
    x = (x | (x << 4)) & 0x10c3_0c30_c30c_30c3;
    x = (x | (x << 2)) & 0x1249_2492_4924_9249;
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spread_interleaves() {
        assert_eq!(spread(0b111), 0b1001001);
        assert_eq!(spread(0x1f_ffff).count_ones(), 21);
    }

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
