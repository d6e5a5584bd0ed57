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

/// The expansion of the elements (given twice: first for the centre, then for the moments) of a
/// node with box `lo..hi`.
pub(crate) fn expand<I, F>(elements: F, lo: [f64; 3], hi: [f64; 3], beta: f64) -> (Hot, Expansion)
where
    I: Iterator<Item = Element>,
    F: Fn() -> I,
{
    let mut area = 0.0;
    let mut c = [0.0; 3];
    for e in elements() {
        area += e.area;
        for d in 0..3 {
            c[d] += e.area * e.centroid[d];
        }
    }
    let c = if area > 0.0 {
        // Clamped into the box: rounding must not push the centre out of it.
        [0, 1, 2].map(|d| (c[d] / area).clamp(lo[d], hi[d]))
    } else {
        [0, 1, 2].map(|d| 0.5 * (lo[d] + hi[d]))
    };
    let mut x = Expansion { area, ..Default::default() };
    let mut s = [[0.0; 6]; 3];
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
                s[i][k] += an * q[k];
            }
        }
    }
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
