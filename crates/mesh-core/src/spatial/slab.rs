//! Conservative `f32` slab tests of one ray against the four boxes of a [`WideNode`].
//!
//! The ray is rounded to `f32` once; the test must still never cull a box the exact ray enters
//! (a lost box would lose hits and break the watertight guarantee). Two kinds of error are
//! bounded, per axis `a`:
//!
//! - Rounding the origin moves every slab value by `δₐ·invₐ` with `δₐ = oₐ − fl₃₂(oₐ)`, which is
//!   known exactly: entries are lowered and exits raised by `Eₐ ≥ |δₐ·invₐ|`.
//! - `fl₃₂((b − o)·inv)` has a relative error of a few units of `f32` rounding that keeps the
//!   sign. Multiplying by `inv·(1 − c)` for entries and `inv·(1 + c)` for exits, with `c` well
//!   above that error, makes a positive entry no larger and a positive exit no smaller than the
//!   exact value. Negative values need no care: entries are clamped to `t_min ≥ 0`, and an exit
//!   below `−Eₐ` is an exit behind the origin, a box the ray misses.
//!
//! Comparisons are written `if x > lo { x } else { lo }`, which keeps `lo` when `x` is NaN, so a
//! NaN can only widen the interval. Rays the argument does not cover (a zero or subnormal
//! direction component, `t_min < 0`, coordinates beyond `f32`) get `None` from
//! [`RaySlab::new`], and the caller falls back to the `f64` binary traversal.

use super::bvh::round_up;
use super::ray::Ray;
use super::wide::WideNode;

/// Relative slack of the entry and exit multipliers: 16 units of `f32` rounding, four times
/// what the three roundings of a slab value and the two of `inv` need.
const C: f32 = 8.0 * f32::EPSILON;

/// A ray prepared for [`WideNode`] box tests.
pub(crate) struct RaySlab {
    org: [f32; 3],
    inv_near: [f32; 3],
    inv_far: [f32; 3],
    slack: [f32; 3],
    /// Index into [`WideNode`]'s bounds of the entry plane per axis (the exit is the other).
    near: [usize; 3],
    far: [usize; 3],
    t_min: f32,
}

impl RaySlab {
    /// Prepares `r`, given the `f64` reciprocals `inv = 1 / r.direction` per axis, or `None`
    /// when the `f32` test would not be provably conservative.
    pub(crate) fn new(r: &Ray, inv: &[f64; 3]) -> Option<Self> {
        if !(r.t_min >= 0.0 && r.t_min.is_finite()) {
            return None;
        }
        let o = [r.origin.x, r.origin.y, r.origin.z];
        let mut s = RaySlab {
            org: [0.0; 3],
            inv_near: [0.0; 3],
            inv_far: [0.0; 3],
            slack: [0.0; 3],
            near: [0; 3],
            far: [0; 3],
            t_min: round_down_nonneg(r.t_min),
        };
        for a in 0..3 {
            let inv = inv[a];
            let inv32 = inv as f32;
            let o32 = o[a] as f32;
            if !(inv32.is_finite() && inv32.is_normal() && o32.is_finite()) {
                return None;
            }
            let delta = o[a] - o32 as f64;
            // Generous factor: covers the rounding of this product and of the casts.
            let slack = round_up(delta.abs() * inv.abs() * (1.0 + 1e-4));
            if !slack.is_finite() {
                return None;
            }
            s.org[a] = o32;
            s.inv_near[a] = inv32 * (1.0 - C);
            s.inv_far[a] = inv32 * (1.0 + C);
            s.slack[a] = slack;
            let neg = usize::from(inv32 < 0.0);
            s.near[a] = 2 * a + neg;
            s.far[a] = 2 * a + 1 - neg;
        }
        Some(s)
    }

    /// Per lane: a lower bound of the entry parameter into the child box within
    /// `[t_min, t_max]` and whether the ray may enter it there (`t_max` already rounded up).
    #[inline(always)]
    pub(crate) fn test(&self, n: &WideNode, t_max: f32) -> ([f32; 4], [bool; 4]) {
        let mut lo = [self.t_min; 4];
        let mut hi = [t_max; 4];
        for a in 0..3 {
            let bn = &n.bounds[self.near[a]];
            let bf = &n.bounds[self.far[a]];
            for i in 0..4 {
                let tn = (bn[i] - self.org[a]) * self.inv_near[a] - self.slack[a];
                let tf = (bf[i] - self.org[a]) * self.inv_far[a] + self.slack[a];
                lo[i] = if tn > lo[i] { tn } else { lo[i] };
                hi[i] = if tf < hi[i] { tf } else { hi[i] };
            }
        }
        let mut hit = [false; 4];
        for i in 0..4 {
            hit[i] = lo[i] <= hi[i];
        }
        (lo, hit)
    }
}

/// Largest `f32` not above `x ≥ 0`.
fn round_down_nonneg(x: f64) -> f32 {
    let y = x as f32;
    if (y as f64) <= x { y } else { f32::from_bits(y.to_bits() - 1) }
}

/// Smallest `f32` not below `t` (infinite stays infinite).
#[inline]
pub(crate) fn t_up(t: f64) -> f32 {
    let y = t as f32;
    if (y as f64) >= t { y } else { f32::from_bits(y.to_bits() + 1) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spatial::wide::WideNode;
    use nalgebra::{Point3, Vector3};
    use proptest::prelude::*;

    fn inv_of(r: &Ray) -> [f64; 3] {
        [r.direction.x, r.direction.y, r.direction.z].map(|x| 1.0 / x)
    }

    /// Exact-enough reference: does the ray meet the box at some `t ≥ 0`? Uses `f64` on boxes
    /// shrunk by a relative 1e-9, so a box it reports is certainly touched.
    fn touches(o: [f64; 3], d: [f64; 3], min: [f64; 3], max: [f64; 3]) -> bool {
        let (mut lo, mut hi) = (0.0f64, f64::INFINITY);
        for a in 0..3 {
            let w = (max[a] - min[a]) * 1e-9;
            let (b0, b1) = (min[a] + w, max[a] - w);
            let t0 = (b0 - o[a]) / d[a];
            let t1 = (b1 - o[a]) / d[a];
            lo = lo.max(t0.min(t1));
            hi = hi.min(t0.max(t1));
        }
        lo <= hi
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(2000))]
        /// Boxes the ray touches are never culled, also for boxes far from the origin, tiny
        /// boxes and nearly axis-parallel rays.
        #[test]
        fn never_culls_a_touched_box(
            o in proptest::array::uniform3(-1e3f64..1e3),
            d in proptest::array::uniform3(-1.0f64..1.0),
            c in proptest::array::uniform3(-1e3f64..1e3),
            h in proptest::array::uniform3(1e-7f64..10.0),
            flat in 0usize..4,
        ) {
            let mut d = d;
            if flat < 3 { d[flat] *= 1e-6; }
            prop_assume!(d.iter().all(|x| x.abs() > 1e-30));
            let min = [0, 1, 2].map(|a| crate::spatial::bvh::round_down(c[a] - h[a]));
            let max = [0, 1, 2].map(|a| round_up(c[a] + h[a]));
            let (minf, maxf) = (min.map(f64::from), max.map(f64::from));
            let ray = Ray::new(Point3::from(o), Vector3::from(d));
            let Some(s) = RaySlab::new(&ray, &inv_of(&ray)) else { return Ok(()) };
            let mut node = WideNode::VOID;
            for a in 0..3 {
                node.bounds[2 * a][1] = min[a];
                node.bounds[2 * a + 1][1] = max[a];
            }
            let (_, hit) = s.test(&node, f32::INFINITY);
            prop_assert!(!hit[0] && !hit[2] && !hit[3], "empty lanes are never entered");
            if touches(o, d, minf, maxf) {
                prop_assert!(hit[1]);
            }
        }
    }

    #[test]
    fn ray_grazing_a_box_face_enters_it() {
        // Origin not representable in f32, ray along the face y = 1 of the unit box.
        let o = Point3::new(-0.3, 1.0, 0.1 + 1e-12);
        let ray = Ray::new(o, Vector3::new(1.0, 1e-9, 0.0));
        assert!(RaySlab::new(&ray, &inv_of(&ray)).is_none(), "zero component: binary fallback");
        let ray = Ray::new(o, Vector3::new(1.0, -1e-9, 1e-9));
        let s = RaySlab::new(&ray, &inv_of(&ray)).unwrap_or_else(|| panic!("regular ray"));
        let mut node = WideNode::VOID;
        for a in 0..3 {
            node.bounds[2 * a][0] = 0.0;
            node.bounds[2 * a + 1][0] = 1.0;
        }
        assert!(s.test(&node, f32::INFINITY).1[0]);
    }
}
