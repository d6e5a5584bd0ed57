//! The far-field series of [`Expansion::far`] in single precision, its constants folded in.
//!
//! The truncation error of the series is the accuracy that matters (β = 2 leaves a few 10⁻³ in
//! the winding number); rounding it in `f32` adds a relative `~10⁻⁷` per term, four orders of
//! magnitude below, while a 256-bit vector holds eight `f32` lanes instead of four `f64`. The
//! offset `R = p̃ − q` is formed in `f64` (where the acceptance test reads it) and only then
//! rounded, and the per-query sums stay in `f64`: no cancellation happens in single precision.
//! Exact (near-field) triangles never come here.
//!
//! With `Mˢ` the symmetric part of `M` (only `RᵀMR` reads it), the series regroups as
//!
//! ```text
//! 4π w ≈ r⁻³ (N·R + tr M + r⁻² (RᵀM'R + w'·R + r⁻² S'(R,R,R)))
//! M' = −3 Mˢ,  w' = −3/2 (2u + v),  S' = 15/2 S
//! ```
//!
//! so that an order-2 evaluation costs one square root, one division and about fifty flops.

use super::expansion::Expansion;

/// The folded moments of one node (23 floats): what a far-field evaluation reads.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Far32 {
    /// `N`.
    n: [f32; 3],
    /// `tr M`.
    tr_m: f32,
    /// `M'` on the monomials `xx yy zz xy xz yz`.
    m: [f32; 6],
    /// `w'`.
    w: [f32; 3],
    /// `S'` on `xxx yyy zzz xxy xxz xyy yyz xzz yzz xyz`.
    s: [f32; 10],
}

impl Far32 {
    /// The folded, rounded moments of `x`.
    pub(crate) fn new(x: &Expansion) -> Self {
        let m = &x.m;
        let sym = [m[0], m[4], m[8], m[1] + m[3], m[2] + m[6], m[5] + m[7]];
        Self {
            n: x.n.map(|v| v as f32),
            tr_m: x.tr_m as f32,
            m: sym.map(|v| (-3.0 * v) as f32),
            w: x.w.map(|v| (-1.5 * v) as f32),
            s: x.s.map(|v| (7.5 * v) as f32),
        }
    }

    /// `4π ×` the order-`P` far-field value for the offset `(x, y, z) = p̃ − q`, `r2 = |p̃ − q|²`
    /// (the rounded `f64` value). The same operations, hence the same bits, in a vector loop and
    /// alone.
    #[inline(always)]
    pub(crate) fn far<const P: usize>(&self, x: f32, y: f32, z: f32, r2: f32) -> f32 {
        let ir = 1.0 / r2.sqrt();
        let ir2 = ir * ir;
        let mut t = self.n[0] * x + self.n[1] * y + self.n[2] * z;
        if P >= 1 {
            let (xx, yy, zz) = (x * x, y * y, z * z);
            let m = &self.m;
            let mut h = m[0] * xx
                + m[1] * yy
                + m[2] * zz
                + m[3] * (x * y)
                + m[4] * (x * z)
                + m[5] * (y * z);
            if P >= 2 {
                let s = &self.s;
                let cub = xx * (s[0] * x + s[3] * y + s[4] * z)
                    + yy * (s[5] * x + s[1] * y + s[6] * z)
                    + zz * (s[7] * x + s[8] * y + s[2] * z)
                    + s[9] * (x * y * z);
                h += self.w[0] * x + self.w[1] * y + self.w[2] * z + cub * ir2;
            }
            t += self.tr_m + h * ir2;
        }
        t * (ir * ir2)
    }
}

#[cfg(test)]
mod tests {
    use super::super::expansion::{Element, expand};
    use super::*;

    /// A cluster of a few skewed elements about the origin, its box, and its expansion.
    fn cluster(seed: u64) -> Expansion {
        let mut s = seed;
        let mut next = || {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let els: Vec<Element> = (0..7)
            .map(|_| {
                let n = [next(), next(), next()];
                let l = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt().max(1e-3);
                Element {
                    area: 0.1 + next().abs(),
                    normal: n.map(|v| v / l),
                    centroid: [next(), 0.3 * next(), 0.7 * next()],
                    cov: [
                        0.01 * next().abs(),
                        0.02 * next().abs(),
                        0.01 * next().abs(),
                        0.0,
                        0.0,
                        0.0,
                    ],
                }
            })
            .collect();
        let (lo, hi) = ([-0.5; 3], [0.5; 3]);
        expand(|| els.iter().map(|e| Element { ..*e }), lo, hi, 2.0).1
    }

    /// Single precision agrees with the `f64` series to a few `f32` ulps of the sum of the
    /// magnitudes of its terms, which is at most `3A/r²` (each order-`k` term of an expansion
    /// with `r > 2ρ` is bounded by `(k + 1)A ρᵏ/r^(k+2)`, with a sum below `3A/r²`).
    #[test]
    fn agrees_with_the_f64_series() {
        for seed in 1..40 {
            let x = cluster(seed);
            let f = Far32::new(&x);
            for k in 0..50u32 {
                let t = f64::from(k) * 0.61;
                let dist = 2.0 * x.rho * (1.0 + f64::from(k % 7));
                let r = [dist * t.cos() * 0.8, dist * t.sin() * 0.8, dist * 0.6];
                let r2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
                let bound = 3.0 * x.area / r2 * 8.0 * f64::from(f32::EPSILON);
                for (a, b) in [
                    (
                        x.far::<0>(r, r2),
                        f.far::<0>(r[0] as f32, r[1] as f32, r[2] as f32, r2 as f32),
                    ),
                    (
                        x.far::<1>(r, r2),
                        f.far::<1>(r[0] as f32, r[1] as f32, r[2] as f32, r2 as f32),
                    ),
                    (
                        x.far::<2>(r, r2),
                        f.far::<2>(r[0] as f32, r[1] as f32, r[2] as f32, r2 as f32),
                    ),
                ] {
                    assert!((a - f64::from(b)).abs() <= bound, "{a} vs {b}, bound {bound}");
                }
            }
        }
    }

    /// Eight lanes in a vector loop give the bits of eight scalar calls.
    #[test]
    fn a_vector_loop_gives_the_scalar_bits() {
        let f = Far32::new(&cluster(3));
        let mut r = [[0.0f32; 4]; 8];
        for (i, v) in r.iter_mut().enumerate() {
            let i = i as f32;
            *v = [1.5 + i, -2.0 + 0.3 * i, 0.7 * i - 1.0, 0.0];
            v[3] = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
        }
        let mut out = [0.0f32; 8];
        for i in 0..8 {
            out[i] = f.far::<2>(r[i][0], r[i][1], r[i][2], r[i][3]);
        }
        for i in 0..8 {
            let one = std::hint::black_box(&f).far::<2>(r[i][0], r[i][1], r[i][2], r[i][3]);
            assert_eq!(out[i].to_bits(), one.to_bits());
        }
    }
}
