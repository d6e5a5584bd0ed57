//! Multipole (dipole) expansions of a cluster of oriented area elements (Barill et al. 2018).
//!
//! The winding number of an element `dA` with unit normal `n` at `x` is
//! `n·(x − q) / (4π |x − q|³) dA`. With `R = p̃ − q` (`p̃` the area-weighted centroid of the
//! cluster) and `δ = x − p̃`, the Taylor expansion in `δ` of `f(R + δ) = (R + δ)/(4π|R + δ|³)`
//! gives, with `r = |R|`,
//!
//! ```text
//! 4π w ≈ N·R/r³                                            order 0, N = ∫ n
//!      + tr(M)/r³ − 3 RᵀMR/r⁵                              order 1, M_ij = ∫ n_i δ_j
//!      + ½ (15 S(R,R,R)/r⁷ − 3 (2u + v)·R/r⁵)              order 2, S_ijk = ∫ n_i δ_j δ_k,
//!                                                            u_k = Σ_i S_iik, v_i = Σ_j S_ijj
//! ```
//!
//! For a triangle the integrals are exact: `∫ δδᵀ = a ((c − p̃)(c − p̃)ᵀ + Σ_v (v − c)(v − c)ᵀ/12)`.
//!
//! `ρ` is the distance from `p̃` to the farthest corner of the node's bounding box (libigl's
//! choice, so that `β` means the same in both).
//!
//! **Error bound.** If every point of the cluster is within `ρ` of `p̃` and `r > ρ`, the remainder
//! of the order-`p` expansion is at most `A (p + 2) ρ^(p+1) / (4π (r − ρ)^(p+3))`, `A = ∫ |dA|`
//! (the k-th derivative of `1/|x|` has multilinear norm `k!/|x|^(k+1)`, by Banach's theorem on
//! symmetric forms and `|P_k| ≤ 1` for Legendre polynomials).

// Index loops mirror the tensor notation of the formulas above.
#![allow(clippy::needless_range_loop)]

use std::f64::consts::PI;

/// What the traversal reads at every node: centre, threshold and links (48 bytes).
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Hot {
    /// Expansion centre `p̃`.
    pub c: [f64; 3],
    /// `(β ρ)²`: queries farther than this (squared) from `c` use the expansion.
    pub far2: f64,
    /// First primitive of the node.
    pub start: u32,
    /// One past the last primitive.
    pub end: u32,
    /// Right child; `0` for a leaf.
    pub right: u32,
}

/// The moments, read only when the expansion is used.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Expansion {
    /// `N = ∫ n dA`.
    pub n: [f64; 3],
    /// `M_ij = ∫ n_i δ_j`, row-major.
    pub m: [f64; 9],
    /// `tr M`.
    pub tr_m: f64,
    /// Coefficients of `S(R,R,R)` on the monomials `xxx yyy zzz xxy xxz xyy yyz xzz yzz xyz`.
    pub s: [f64; 10],
    /// `2u + v`.
    pub w: [f64; 3],
    /// Radius `ρ` of the ball about `c` holding the cluster.
    pub rho: f64,
    /// Total unsigned area `A`.
    pub area: f64,
}

/// One oriented element: area, unit normal, centroid, and its own second moment about the
/// centroid per unit area (`xx yy zz xy xz yz`).
pub(crate) struct Element {
    pub area: f64,
    pub normal: [f64; 3],
    pub centroid: [f64; 3],
    pub cov: [f64; 6],
}

/// Index of the symmetric pair `jk` in `xx yy zz xy xz yz`.
fn pair(j: usize, k: usize) -> usize {
    match (j.min(k), j.max(k)) {
        (0, 0) => 0,
        (1, 1) => 1,
        (2, 2) => 2,
        (0, 1) => 3,
        (0, 2) => 4,
        _ => 5,
    }
}

/// Index of the monomial `R_i R_j R_k` in `xxx yyy zzz xxy xxz xyy yyz xzz yzz xyz`.
fn monomial(i: usize, j: usize, k: usize) -> usize {
    let mut t = [i, j, k];
    t.sort_unstable();
    match t {
        [0, 0, 0] => 0,
        [1, 1, 1] => 1,
        [2, 2, 2] => 2,
        [0, 0, 1] => 3,
        [0, 0, 2] => 4,
        [0, 1, 1] => 5,
        [1, 1, 2] => 6,
        [0, 2, 2] => 7,
        [1, 2, 2] => 8,
        _ => 9,
    }
}

/// The raw moments of a cluster about its centre `c`: what two children merge into their
/// parent's. `sum` is `∫ x dA` (the centre before clamping), `s[i][jk] = ∫ n_i δ_j δ_k`.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Moments {
    area: f64,
    sum: [f64; 3],
    c: [f64; 3],
    n: [f64; 3],
    m: [f64; 9],
    s: [[f64; 6]; 3],
}

/// The area-weighted centre `sum / area`, clamped into the box `lo..hi` (rounding must not push
/// it out); the box centre for a cluster of zero area.
fn centre(area: f64, sum: [f64; 3], lo: [f64; 3], hi: [f64; 3]) -> [f64; 3] {
    if area > 0.0 {
        [0, 1, 2].map(|d| (sum[d] / area).clamp(lo[d], hi[d]))
    } else {
        [0, 1, 2].map(|d| 0.5 * (lo[d] + hi[d]))
    }
}

impl Moments {
    /// The moments of the elements (given twice: first for the centre, then for the moments) of
    /// a node with box `lo..hi`.
    pub(crate) fn of<I, F>(elements: F, lo: [f64; 3], hi: [f64; 3]) -> Self
    where
        I: Iterator<Item = Element>,
        F: Fn() -> I,
    {
        let mut x = Self::default();
        for e in elements() {
            x.area += e.area;
            for d in 0..3 {
                x.sum[d] += e.area * e.centroid[d];
            }
        }
        let c = centre(x.area, x.sum, lo, hi);
        x.c = c;
        for e in elements() {
            let dl = [e.centroid[0] - c[0], e.centroid[1] - c[1], e.centroid[2] - c[2]];
            let q = [
                dl[0] * dl[0] + e.cov[0],
                dl[1] * dl[1] + e.cov[1],
                dl[2] * dl[2] + e.cov[2],
                dl[0] * dl[1] + e.cov[3],
                dl[0] * dl[2] + e.cov[4],
                dl[1] * dl[2] + e.cov[5],
            ];
            for i in 0..3 {
                let an = e.area * e.normal[i];
                x.n[i] += an;
                for j in 0..3 {
                    x.m[3 * i + j] += an * dl[j];
                }
                for k in 0..6 {
                    x.s[i][k] += an * q[k];
                }
            }
        }
        x
    }

    /// The moments of the union of two clusters, in the box `lo..hi`: each child's moments
    /// moved from its centre `c'` to the new one `c` (with `d = c' − c`, `δ = δ' + d`):
    /// `M_ij += N_i d_j` and `S_ijk += M_ij d_k + M_ik d_j + N_i d_j d_k`. The build is then
    /// linear in the elements instead of summing every element at every level.
    pub(crate) fn merge(a: &Self, b: &Self, lo: [f64; 3], hi: [f64; 3]) -> Self {
        let area = a.area + b.area;
        let sum = [0, 1, 2].map(|d| a.sum[d] + b.sum[d]);
        let c = centre(area, sum, lo, hi);
        let mut x = Self { area, sum, c, ..Self::default() };
        for y in [a, b] {
            let d = [y.c[0] - c[0], y.c[1] - c[1], y.c[2] - c[2]];
            let dd = [d[0] * d[0], d[1] * d[1], d[2] * d[2], d[0] * d[1], d[0] * d[2], d[1] * d[2]];
            for i in 0..3 {
                let m = [y.m[3 * i], y.m[3 * i + 1], y.m[3 * i + 2]];
                x.n[i] += y.n[i];
                for j in 0..3 {
                    x.m[3 * i + j] += m[j] + y.n[i] * d[j];
                }
                // Pair `jk` of `xx yy zz xy xz yz`: `M_ij d_k + M_ik d_j`.
                let cross = [
                    2.0 * m[0] * d[0],
                    2.0 * m[1] * d[1],
                    2.0 * m[2] * d[2],
                    m[0] * d[1] + m[1] * d[0],
                    m[0] * d[2] + m[2] * d[0],
                    m[1] * d[2] + m[2] * d[1],
                ];
                for k in 0..6 {
                    x.s[i][k] += y.s[i][k] + cross[k] + y.n[i] * dd[k];
                }
            }
        }
        x
    }

    /// The node's threshold and expansion, for the box `lo..hi` and accuracy `β`.
    pub(crate) fn finish(&self, lo: [f64; 3], hi: [f64; 3], beta: f64) -> (Hot, Expansion) {
        let (c, s) = (self.c, &self.s);
        let mut x = Expansion { area: self.area, n: self.n, m: self.m, ..Default::default() };
        x.tr_m = x.m[0] + x.m[4] + x.m[8];
        for k in 0..3 {
            // u_k = Σ_i S_i,ik and v_k = Σ_j S_k,jj.
            let u = (0..3).map(|i| s[i][pair(i, k)]).sum::<f64>();
            let v = s[k][0] + s[k][1] + s[k][2];
            x.w[k] = 2.0 * u + v;
        }
        for i in 0..3 {
            for j in 0..3 {
                for k in 0..3 {
                    x.s[monomial(i, j, k)] += s[i][pair(j, k)];
                }
            }
        }
        let mut rho2: f64 = 0.0;
        for corner in 0..8 {
            let p = [0, 1, 2].map(|d| if corner >> d & 1 == 0 { lo[d] } else { hi[d] });
            let d = [p[0] - c[0], p[1] - c[1], p[2] - c[2]];
            rho2 = rho2.max(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        }
        x.rho = rho2.sqrt();
        let hot = Hot { c, far2: beta * beta * rho2, ..Default::default() };
        (hot, x)
    }
}

/// The expansion of the elements (given twice: first for the centre, then for the moments) of a
/// node with box `lo..hi`.
#[cfg(test)]
pub(crate) fn expand<I, F>(elements: F, lo: [f64; 3], hi: [f64; 3], beta: f64) -> (Hot, Expansion)
where
    I: Iterator<Item = Element>,
    F: Fn() -> I,
{
    Moments::of(elements, lo, hi).finish(lo, hi, beta)
}

impl Expansion {
    /// `4π ×` the order-`P` far-field value at `q`, with `r = p̃ − q` and `r2 = |r|²`: the
    /// reference in double precision of the evaluation ([`super::far32`]).
    #[cfg(test)]
    pub fn far<const P: usize>(&self, r: [f64; 3], r2: f64) -> f64 {
        let ir2 = 1.0 / r2;
        let ir = ir2.sqrt();
        let ir3 = ir * ir2;
        let mut t = (self.n[0] * r[0] + self.n[1] * r[1] + self.n[2] * r[2]) * ir3;
        if P >= 1 {
            let m = &self.m;
            let rmr = r[0] * (m[0] * r[0] + m[1] * r[1] + m[2] * r[2])
                + r[1] * (m[3] * r[0] + m[4] * r[1] + m[5] * r[2])
                + r[2] * (m[6] * r[0] + m[7] * r[1] + m[8] * r[2]);
            let ir5 = ir3 * ir2;
            t += self.tr_m * ir3 - 3.0 * rmr * ir5;
            if P >= 2 {
                let (x, y, z) = (r[0], r[1], r[2]);
                let s = &self.s;
                let cub = x
                    * (x * (s[0] * x + s[3] * y + s[4] * z)
                        + y * (s[5] * y + s[9] * z)
                        + s[7] * z * z)
                    + y * (y * (s[1] * y + s[6] * z) + s[8] * z * z)
                    + s[2] * z * z * z;
                let wr = self.w[0] * x + self.w[1] * y + self.w[2] * z;
                t += 0.5 * (15.0 * cub * ir2 - 3.0 * wr) * ir5;
            }
        }
        t
    }

    /// The bound on the order-`p` truncation error at distance `r` (see the module docs).
    pub fn bound(&self, p: usize, r: f64) -> f64 {
        let gap = r - self.rho;
        if gap <= 0.0 {
            return f64::INFINITY;
        }
        self.area * (p as f64 + 2.0) * self.rho.powi(p as i32 + 1)
            / (4.0 * PI * gap.powi(p as i32 + 3))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn elements(seed: u64, n: usize) -> Vec<Element> {
        let mut s = seed;
        let mut next = || {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        (0..n)
            .map(|_| {
                let n = [next(), next(), next()];
                let l = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt().max(1e-3);
                let c = [next(), next(), next()];
                let e = [0.1 * next(), 0.1 * next(), 0.1 * next()];
                let cov =
                    [e[0] * e[0], e[1] * e[1], e[2] * e[2], e[0] * e[1], e[0] * e[2], e[1] * e[2]];
                Element { area: 0.1 + next().abs(), normal: n.map(|v| v / l), centroid: c, cov }
            })
            .collect()
    }

    fn copy(e: &Element) -> Element {
        Element { ..*e }
    }

    /// Merging two clusters' moments gives the moments of their union, to rounding.
    #[test]
    fn merged_moments_are_the_direct_ones() {
        let (lo, hi) = ([-0.6; 3], [0.6; 3]);
        for seed in 1..20 {
            let all = elements(seed, 13);
            let (a, b) = all.split_at(5);
            let left = Moments::of(|| a.iter().map(copy), [-0.6; 3], [0.0, 0.6, 0.6]);
            let right = Moments::of(|| b.iter().map(copy), [0.0, -0.6, -0.6], [0.6; 3]);
            let (h1, x1) = Moments::merge(&left, &right, lo, hi).finish(lo, hi, 2.0);
            let (h2, x2) = expand(|| all.iter().map(copy), lo, hi, 2.0);
            let close = |p: &[f64], q: &[f64]| {
                p.iter().zip(q).all(|(u, v)| (u - v).abs() <= 1e-13 * (1.0 + v.abs()))
            };
            assert!(close(&h1.c, &h2.c) && close(&[h1.far2], &[h2.far2]));
            assert!(close(&x1.n, &x2.n) && close(&x1.m, &x2.m) && close(&x1.s, &x2.s));
            assert!(
                close(&x1.w, &x2.w)
                    && close(&[x1.tr_m, x1.rho, x1.area], &[x2.tr_m, x2.rho, x2.area])
            );
        }
    }
}
