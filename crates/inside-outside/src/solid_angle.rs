//! Signed solid angles of triangles (van Oosterom and Strackee 1983) and their SoA batches.
//!
//! For a triangle `(p0, p1, p2)` seen from `q`, with `a = p0 − q`, `b = p1 − q`, `c = p2 − q`:
//!
//! ```text
//! tan(Ω/2) = a·(b×c) / (|a||b||c| + (a·b)|c| + (b·c)|a| + (c·a)|b|)
//! ```
//!
//! taken with `atan2`, so the half angle lies in `(−π, π]` and no branch is needed. Ω is positive
//! when `q` is behind the triangle (on the side opposite to its right-hand normal), so a closed
//! mesh with outward counter-clockwise faces has Ω summing to `4π` inside and `0` outside.

use nalgebra::Point3;

use crate::turns::{Turns, factor, fold};

/// Signed solid angle (steradians) of the triangle `tri` seen from `q`; in `(−2π, 2π]`.
///
/// Zero for a degenerate triangle or a query in the triangle's plane outside it; a query on the
/// triangle itself gets `0` (the two one-sided limits are `±2π`).
///
/// ```
/// use meridian_inside_outside::solid_angle;
/// use nalgebra::Point3;
/// // A face of the cube [-1, 1]³ seen from the centre: a sixth of the sphere.
/// let q = Point3::origin();
/// let tri = [Point3::new(1.0, -1.0, -1.0), Point3::new(1.0, 1.0, -1.0), Point3::new(1.0, 1.0, 1.0)];
/// let quad = 2.0 * solid_angle(q, tri);
/// assert!((quad - 4.0 * std::f64::consts::PI / 6.0).abs() < 1e-12);
/// ```
pub fn solid_angle(q: Point3<f64>, tri: [Point3<f64>; 3]) -> f64 {
    let rel = |p: Point3<f64>| [p.x - q.x, p.y - q.y, p.z - q.z];
    let (den, det) = factor(rel(tri[0]), rel(tri[1]), rel(tri[2]));
    2.0 * det.atan2(den)
}

/// Triangles stored as nine coordinate arrays (structure of arrays), so that the inner loop over a
/// contiguous range reads sequential memory and carries no index indirection.
#[derive(Clone, Debug, Default)]
pub(crate) struct TriangleSoa {
    /// `c[3 * k + d]` is coordinate `d` of corner `k` of every triangle.
    c: [Vec<f64>; 9],
}

impl TriangleSoa {
    /// The triangles `faces[order[i]]` of `positions`, in the order given.
    pub(crate) fn gather(positions: &[Point3<f64>], faces: &[[u32; 3]], order: &[u32]) -> Self {
        let mut c: [Vec<f64>; 9] = Default::default();
        for v in &mut c {
            v.reserve_exact(order.len());
        }
        for &f in order {
            for (k, &vi) in faces[f as usize].iter().enumerate() {
                let p = positions[vi as usize];
                c[3 * k].push(p.x);
                c[3 * k + 1].push(p.y);
                c[3 * k + 2].push(p.z);
            }
        }
        Self { c }
    }

    /// Number of triangles.
    pub(crate) fn len(&self) -> usize {
        self.c[0].len()
    }

    /// Corner `k` of triangle `i`.
    pub(crate) fn corner(&self, i: usize, k: usize) -> [f64; 3] {
        [self.c[3 * k][i], self.c[3 * k + 1][i], self.c[3 * k + 2][i]]
    }

    /// Multiplies into `t` the half-angle factors of triangles `start..end` seen from `q` (see
    /// [`crate::turns`]).
    #[inline(always)]
    pub(crate) fn fold(&self, start: usize, end: usize, q: [f64; 3], t: &mut Turns) {
        let c = &self.c;
        let c = [&c[0][..], &c[1], &c[2], &c[3], &c[4], &c[5], &c[6], &c[7], &c[8]];
        fold(c, None, start, end, q, t);
    }

    /// Sum of the half solid angles of triangles `start..end` seen from `q`.
    #[inline]
    pub(crate) fn sum_half_angles(&self, start: usize, end: usize, q: [f64; 3]) -> f64 {
        let mut t = Turns::default();
        self.fold(start, end, q, &mut t);
        t.angle()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn octant_triangle_is_an_eighth_of_the_sphere() {
        let tri =
            [Point3::new(1.0, 0.0, 0.0), Point3::new(0.0, 1.0, 0.0), Point3::new(0.0, 0.0, 1.0)];
        let w = solid_angle(Point3::origin(), tri);
        assert!((w - 4.0 * PI / 8.0).abs() < 1e-14, "{w}");
        // Reversed orientation flips the sign; the far side flips it too.
        let rev = [tri[0], tri[2], tri[1]];
        assert!((solid_angle(Point3::origin(), rev) + 4.0 * PI / 8.0).abs() < 1e-14);
    }

    #[test]
    fn degenerate_and_coplanar_give_zero() {
        let p = Point3::new(1.0, 2.0, 3.0);
        assert_eq!(solid_angle(Point3::origin(), [p, p, Point3::new(0.0, 1.0, 0.0)]), 0.0);
        let tri =
            [Point3::new(1.0, 0.0, 0.0), Point3::new(2.0, 0.0, 0.0), Point3::new(1.0, 1.0, 0.0)];
        assert_eq!(solid_angle(Point3::origin(), tri), 0.0);
    }

    #[test]
    fn soa_sum_matches_scalar() {
        let pos = vec![
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(1.0, 0.0, 0.0),
            Point3::new(0.0, 1.0, 0.0),
            Point3::new(0.0, 0.0, 1.0),
        ];
        let faces = vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]];
        let soa = TriangleSoa::gather(&pos, &faces, &[0, 1, 2, 3]);
        let q = Point3::new(0.2, 0.2, 0.2);
        let s = soa.sum_half_angles(0, 4, [q.x, q.y, q.z]);
        // A closed tetrahedron: winding number one.
        assert!((s / (2.0 * PI) - 1.0).abs() < 1e-14, "{s}");
        let direct: f64 = faces
            .iter()
            .map(|f| solid_angle(q, [pos[f[0] as usize], pos[f[1] as usize], pos[f[2] as usize]]))
            .sum();
        assert!((2.0 * s - direct).abs() < 1e-14);
        assert_eq!(soa.len(), 4);
        assert_eq!(soa.corner(3, 2), [0.0, 0.0, 1.0]);
    }
}
