//! The spatial layer's watertight ray–triangle decision (Woop, Benthin and Wald 2013, with its
//! symbolic-perturbation tie break), restated for rays over `t ∈ [0, ∞)` that only need a yes or
//! no, and the floating-point error bounds that let [`super::grid`] reject triangles without
//! running it.
//!
//! [`ShearExt::crosses`] is the spatial layer's own test ([`Shear::hit`], which its ray casting
//! runs), so it returns `true` exactly when that test reports a hit with `t ≥ 0`: the crossing
//! counts, ties on shared edges and vertices included, are the same bits.
//! `tests/rays_parity.rs` checks the two paths against each other.

pub(crate) use meridian_mesh_core::spatial::Shear;

/// Unit roundoff of `f64`.
pub(crate) const U: f64 = f64::EPSILON / 2.0;

/// What the grid asks of the spatial layer's [`Shear`] beyond its crossing test.
pub(crate) trait ShearExt {
    /// `+1` when the direction points along its dominant axis, `−1` against it: `sign·x[kz]`
    /// grows along the ray.
    fn depth_sign(&self) -> f64;
    /// Whether the ray from `org` crosses triangle `t` at some `t ≥ 0`: the spatial layer's
    /// watertight test itself, so the decisions are its bits.
    fn crosses(&self, org: &[f64; 3], t: &[[f64; 3]; 3]) -> bool;
    /// The projection of `p` onto the sheared plane, `(p[kx] − sx·p[kz], p[ky] − sy·p[kz])`,
    /// rounded; within [`Bounds::project`] of the exact value.
    fn project(&self, p: &[f64; 3]) -> [f64; 2];
}

impl ShearExt for Shear {
    fn depth_sign(&self) -> f64 {
        self.s[2].signum()
    }

    #[inline]
    fn crosses(&self, org: &[f64; 3], t: &[[f64; 3]; 3]) -> bool {
        self.hit(org, t[0], t[1], t[2]).is_some_and(|x| x.t >= 0.0)
    }

    #[inline]
    fn project(&self, p: &[f64; 3]) -> [f64; 2] {
        let [kx, ky, kz] = self.k;
        [p[kx] - self.s[0] * p[kz], p[ky] - self.s[1] * p[kz]]
    }
}

/// Error bounds of [`ShearExt::crosses`] for rays whose origin and triangles lie in one box.
///
/// With `S` the sum of the box's extents and `M` the sum of its largest absolute coordinates:
///
/// - [`ShearExt::crosses`] works on vertex coordinates relative to the origin, each within
///   `η = 8u·S` of the exact sheared difference `P − O` (two subtractions, a product by
///   `|sx| ≤ 1` — the dominant axis is `kz` — and a subtraction, each of relative error `u`, on
///   values bounded by the extents).
/// - Each of its three edge functions is `fl(fl(x₁y₂) − fl(y₁x₂))`, within `3u·S²` of the exact
///   function of its rounded inputs, and those within `4ηS` of the exact function of `P − O`:
///   within `T = 40u·S²` in all. Those exact functions are `λᵢ·D` with `λ` the barycentric
///   coordinates of `O` in the projected triangle and `D` its doubled signed area.
/// - A hit needs the three rounded edge functions to share the sign of their rounded sum. When
///   `|D| > 3T` that sign is the sign of `D`, so a hit implies `λᵢ ≥ −T/|D|` for all three, and
///   then `O` lies in the triangle's projected box grown by `2T/|D|` times its width (the
///   positive `λ` sum to at most `1 + 2T/|D|`).
///
/// [`super::grid`] grows each box by that, plus the error of projecting the vertices and the
/// origin ([`Bounds::project`] each), and tests the rest exactly.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Bounds {
    /// `T`, the bound on the edge-function error.
    pub(crate) edge: f64,
    /// Error of [`Shear::project`] for a point of the box.
    pub(crate) project: f64,
    /// Bound on the absolute coordinates of the box's points.
    pub(crate) magnitude: f64,
    /// Added to a triangle's largest depth so that a query beyond it is provably behind all
    /// three vertices by a margin no product in the `t` formula underflows on, given the
    /// smallest `|D|` the grid accepts.
    pub(crate) depth: f64,
}

impl Bounds {
    /// The bounds for points in the box `[lo, hi]`, or `None` when they would not be finite
    /// (coordinates so large or so small that the analysis does not cover them).
    pub(crate) fn new(lo: &[f64; 3], hi: &[f64; 3]) -> Option<Self> {
        let s: f64 = (0..3).map(|a| hi[a] - lo[a]).sum::<f64>() * (1.0 + 8.0 * U);
        let m: f64 = (0..3).map(|a| lo[a].abs().max(hi[a].abs())).sum::<f64>();
        let edge = 40.0 * U * s * s + f64::MIN_POSITIVE;
        let project = 2.1 * U * m + f64::MIN_POSITIVE;
        // |det| ≥ 3T ≥ 120uS² in the grid; |t| ≥ δ/3 is then normal when δ·uS² ≥ 2^-1015.
        let depth = 2f64.powi(-1015) * (1.0 + 1.0 / (U * s * s));
        let all = [s, m, edge, project, depth];
        (all.iter().all(|x| x.is_finite()) && m < 1e30).then_some(Bounds {
            edge,
            project,
            magnitude: m,
            depth,
        })
    }
}
