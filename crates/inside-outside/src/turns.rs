//! Sums of many half solid angles with one `atan2` per sum, by multiplying complex numbers.
//!
//! The half solid angle of a triangle is `arg(den + i·det)` (see [`crate::solid_angle`]). A sum
//! of arguments is the argument of the product, up to whole turns: [`Turns`] keeps the product
//! `z` and the number `k` of turns it has wrapped, so `Σ arg wᵢ = 2πk + arg z` exactly (to
//! rounding). The turn count is decided from the signs of the imaginary parts: two factors in
//! the closed upper half-plane have arguments in `[0, π]` and wrap once when their computed
//! product falls below the real axis; two in the open lower half-plane wrap back when it does not.
//! The decision reads the *computed* product, the same number the final `atan2` sees, so a
//! rounding error near the cut moves `π` to `−π` and the turn count with it: the sum stays right.
//!
//! Each factor is scaled by a power of two (exact) so that its larger part is in `[1, 2)`, and
//! the product is rescaled after every chunk: no overflow or underflow whatever the mesh's units.
//! A multiplication costs a few flops where `atan2` costs tens of nanoseconds, and the factors
//! of a chunk of triangles are computed in straight vectorisable code, then multiplied as a
//! balanced tree (pairs, then pairs of pairs): three dependent multiplications per chunk of
//! eight instead of a chain of eight, which is what bounded a leaf's cost. The tree gives other
//! rounding than the chain (the values move by ulps), and the same bits for a query alone or in
//! a packet, on any thread count.

use std::f64::consts::TAU;

/// Factors computed at once (one leaf of the exact hierarchy).
pub(crate) const CHUNK: usize = 8;

/// `|det| ≤ ON_PLANE·|a||b||c|` counts as a query in the triangle's plane: a few ulps of the
/// triple product, far below any distance a mesh resolves.
const ON_PLANE: f64 = 1e-13;

/// A running product of unit-ish complex numbers and its whole turns: the angle
/// `2πk + arg(re + i·im)`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Turns {
    re: f64,
    im: f64,
    k: f64,
}

impl Default for Turns {
    fn default() -> Self {
        Self { re: 1.0, im: 0.0, k: 0.0 }
    }
}

/// `2^−e` where `2^e ≤ v < 2^(e+1)`, for normal positive `v` (an exact rescaling).
#[inline(always)]
fn inverse_exponent(v: f64) -> f64 {
    const EXP: u64 = 0x7ff0_0000_0000_0000;
    f64::from_bits(0x7fe0_0000_0000_0000u64.wrapping_sub(v.to_bits() & EXP))
}

impl Turns {
    /// Multiplies in `w = wr + i·wi` (nonzero, argument in `(−π, π)`).
    #[inline(always)]
    pub(crate) fn mul(&mut self, wr: f64, wi: f64) {
        let (zr, zi) = (self.re, self.im);
        let nr = zr * wr - zi * wi;
        let ni = zr * wi + zi * wr;
        // −0 counts as upper: the final atan2 reads `im + 0`, which turns −0 into +0.
        let (up_z, up_w) = (zi >= 0.0, wi >= 0.0);
        let wrap_up = up_z && up_w && ni < 0.0;
        let wrap_down = !up_z && !up_w && (ni > 0.0 || (ni == 0.0 && nr < 0.0));
        self.k += f64::from(u8::from(wrap_up)) - f64::from(u8::from(wrap_down));
        (self.re, self.im) = (nr, ni);
    }

    /// Multiplies in another running product: the turns add, plus the wrap of the product (the
    /// rule of [`Turns::mul`] holds for any two nonzero factors).
    #[inline(always)]
    pub(crate) fn mul_turns(&mut self, o: &Turns) {
        self.mul(o.re, o.im);
        self.k += o.k;
    }

    /// Rescales the product by a power of two (changes no argument).
    #[inline(always)]
    pub(crate) fn rescale(&mut self) {
        let s = inverse_exponent(self.re.abs().max(self.im.abs()));
        self.re *= s;
        self.im *= s;
    }

    /// The accumulated angle.
    #[inline]
    pub(crate) fn angle(&self) -> f64 {
        TAU * self.k + (self.im + 0.0).atan2(self.re)
    }
}

/// The factor `den + i·det` of the triangle with corners `a`, `b`, `c` relative to the query,
/// scaled so that its larger part is in `[1, 2)`; `1` for a query in the triangle's plane outside
/// it or on it (the argument `0`, the mean of the one-sided limits) and for a degenerate one.
#[inline(always)]
pub(crate) fn factor(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> (f64, f64) {
    let la = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    let lb = (b[0] * b[0] + b[1] * b[1] + b[2] * b[2]).sqrt();
    let lc = (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt();
    let det = a[0] * (b[1] * c[2] - b[2] * c[1])
        + a[1] * (b[2] * c[0] - b[0] * c[2])
        + a[2] * (b[0] * c[1] - b[1] * c[0]);
    let ab = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let bc = b[0] * c[0] + b[1] * c[1] + b[2] * c[2];
    let ca = c[0] * a[0] + c[1] * a[1] + c[2] * a[2];
    let labc = la * lb * lc;
    let den = labc + ab * lc + bc * la + ca * lb;
    let flat = den <= 0.0 && det.abs() <= ON_PLANE * labc;
    let (den, det) = if flat { (1.0, 0.0) } else { (den, det) };
    let s = inverse_exponent(den.abs().max(det.abs()));
    (den * s, det * s)
}

/// Multiplies into `t` the factors of the triangles `start..end` of the nine corner arrays
/// `c[3k + d]` (coordinate `d` of corner `k`), seen from `q`. `p0` replaces corner `0` when
/// given (the fan of a boundary cap, whose arrays `c[0..3]` are then unused).
#[inline(always)]
pub(crate) fn fold(
    c: [&[f64]; 9],
    p0: Option<[f64; 3]>,
    start: usize,
    end: usize,
    q: [f64; 3],
    t: &mut Turns,
) {
    let len = c[3].len();
    let mut i = start;
    while i < end {
        let m = (end - i).min(CHUNK);
        let (mut wr, mut wi) = ([1.0; CHUNK], [0.0; CHUNK]);
        if i + CHUNK <= len {
            // A full window of the arrays (its lanes past `end` are computed and ignored), in
            // straight code the compiler vectorises.
            let w: [&[f64; CHUNK]; 9] =
                c.map(|v| v.get(i..i + CHUNK).and_then(|s| s.try_into().ok()).unwrap_or(&ZEROS));
            for j in 0..CHUNK {
                let a = match p0 {
                    Some(p) => [p[0] - q[0], p[1] - q[1], p[2] - q[2]],
                    None => [w[0][j] - q[0], w[1][j] - q[1], w[2][j] - q[2]],
                };
                (wr[j], wi[j]) = factor(
                    a,
                    [w[3][j] - q[0], w[4][j] - q[1], w[5][j] - q[2]],
                    [w[6][j] - q[0], w[7][j] - q[1], w[8][j] - q[2]],
                );
            }
        } else {
            for j in 0..m {
                let k = i + j;
                let a = match p0 {
                    Some(p) => [p[0] - q[0], p[1] - q[1], p[2] - q[2]],
                    None => [c[0][k] - q[0], c[1][k] - q[1], c[2][k] - q[2]],
                };
                (wr[j], wi[j]) = factor(
                    a,
                    [c[3][k] - q[0], c[4][k] - q[1], c[5][k] - q[2]],
                    [c[6][k] - q[0], c[7][k] - q[1], c[8][k] - q[2]],
                );
            }
        }
        // Lanes past `m` (computed from the window beyond `end`) multiply by one.
        for j in m..CHUNK {
            (wr[j], wi[j]) = (1.0, 0.0);
        }
        t.mul_turns(&product(&wr, &wi));
        t.rescale();
        i += m;
    }
}

/// The product of a chunk of factors with its turns, multiplied as a balanced tree: the four
/// pair products are independent (one vector operation), then two, then one, so the chain of
/// dependent multiplications is three long instead of eight. Every factor's larger part is in
/// `[1, 2)`, so the product of eight stays between `1` and `2^12` in magnitude: no rescaling
/// inside the tree.
#[inline(always)]
fn product(wr: &[f64; CHUNK], wi: &[f64; CHUNK]) -> Turns {
    let mut level: [Turns; CHUNK] = std::array::from_fn(|j| Turns { re: wr[j], im: wi[j], k: 0.0 });
    let mut n = CHUNK;
    while n > 1 {
        n /= 2;
        for j in 0..n {
            let o = level[2 * j + 1];
            let mut z = level[2 * j];
            z.mul_turns(&o);
            level[j] = z;
        }
    }
    level[0]
}

/// Stand-in for the unused corner arrays of a cap.
static ZEROS: [f64; CHUNK] = [0.0; CHUNK];

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn angle_of(ws: &[(f64, f64)]) -> f64 {
        let mut t = Turns::default();
        for &(r, i) in ws {
            t.mul(r, i);
            t.rescale();
        }
        t.angle()
    }

    #[test]
    fn products_count_whole_turns() {
        // Arguments summing far past ±π, and factors straddling the cut.
        let mut s = 0x9e37_79b9_7f4a_7c15u64;
        for _ in 0..200 {
            let mut ws = Vec::new();
            let mut sum = 0.0;
            for _ in 0..50 {
                s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                let th = ((s >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 2.0 * PI * 0.999;
                let th = if th.abs() < 1e-300 { 0.1 } else { th };
                let mag = 1e-3 + (s & 0xffff) as f64;
                ws.push((mag * th.cos(), mag * th.sin()));
                sum += (mag * th.sin()).atan2(mag * th.cos());
            }
            assert!((angle_of(&ws) - sum).abs() < 1e-12, "{} vs {sum}", angle_of(&ws));
        }
        // Just above and below the negative real axis, many times over.
        let up = (-1.0, 1e-17);
        let down = (-1.0, -1e-17);
        assert!((angle_of(&[up; 7]) - 7.0 * PI).abs() < 1e-12);
        assert!((angle_of(&[down; 7]) + 7.0 * PI).abs() < 1e-12);
        assert!((angle_of(&[up, down, up, up]) - 2.0 * PI).abs() < 1e-12);
    }

    #[test]
    fn a_tree_product_counts_the_turns_of_a_chain() {
        let mut s = 0x2545_f491_4f6c_dd1du64;
        for _ in 0..500 {
            let (mut wr, mut wi) = ([0.0; CHUNK], [0.0; CHUNK]);
            let mut sum = 0.0;
            for j in 0..CHUNK {
                s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                // Many factors near the negative real axis, from either side.
                let th = if s % 3 == 0 {
                    PI * (1.0 - 1e-9 * ((s >> 40) as f64 / 16e6))
                        * if s % 2 == 0 { 1.0 } else { -1.0 }
                } else {
                    ((s >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 2.0 * PI * 0.999
                };
                let mag = 1.0 + (s & 0xff) as f64 / 256.0;
                (wr[j], wi[j]) = (mag * th.cos(), mag * th.sin());
                sum += wi[j].atan2(wr[j]);
            }
            let mut t = Turns::default();
            t.mul_turns(&product(&wr, &wi));
            assert!((t.angle() - sum).abs() < 1e-12, "{} vs {sum}", t.angle());
        }
    }

    #[test]
    fn factor_matches_atan2_and_flattens_the_plane() {
        let (a, b, c) = ([1.0, 0.0, -0.5], [0.0, 1.0, -0.5], [-1.0, -1.0, -0.5]);
        let (r, i) = factor(a, b, c);
        assert!((1.0..2.0).contains(&r.abs().max(i.abs())));
        let half = crate::solid_angle::solid_angle(
            nalgebra::Point3::origin(),
            [a.into(), b.into(), c.into()].map(|v: nalgebra::Vector3<f64>| v.into()),
        ) / 2.0;
        assert!((i.atan2(r) - half).abs() < 1e-15);
        // The query on the triangle itself: argument 0, not ±π.
        assert_eq!(factor([1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [-1.0, -1.0, 0.0]), (1.0, 0.0));
        // At a vertex.
        assert_eq!(factor([0.0; 3], [0.0, 1.0, 0.0], [-1.0, -1.0, 0.0]), (1.0, 0.0));
    }
}
