//! Uniform B-splines of degree 1 and 2 on the dyadic grids of the octree, their values and the
//! 1D integrals (mass, stiffness, gradient coupling, boundary traces) from which every 3D
//! integral is a tensor product.
//!
//! Coordinates: at depth `d` a unit cube has `N = 2^d` cells; `t = x·N` is the coordinate in
//! cell units. Degree 1 functions sit on the grid points (`N + 1` per axis, function `j` centred
//! at `t = j`); degree 2 functions on the cell centres, including the ring just outside whose
//! support reaches into the cube (`N + 2` per axis, function `j` centred at `t = j − 0.5`).

/// The B-spline degree of the octree basis.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Degree {
    /// Piecewise trilinear functions on the grid points.
    One,
    /// Piecewise triquadratic functions on the cell centres (PoissonRecon's default).
    #[default]
    Two,
}

impl Degree {
    /// Functions per axis at `n` cells.
    pub(crate) fn count(self, n: i64) -> i64 {
        match self {
            Degree::One => n + 1,
            Degree::Two => n + 2,
        }
    }

    /// Centre of function `j` in cell units.
    #[inline]
    pub(crate) fn centre(self, j: i64) -> f64 {
        match self {
            Degree::One => j as f64,
            Degree::Two => j as f64 - 0.5,
        }
    }

    /// Largest index offset at which two functions' supports overlap.
    pub(crate) fn reach(self) -> i64 {
        match self {
            Degree::One => 1,
            Degree::Two => 2,
        }
    }

    /// Functions (per axis) whose support contains `t`: the first index and the weights.
    #[inline]
    pub(crate) fn weights(self, t: f64) -> (i64, [f64; 3]) {
        match self {
            Degree::One => {
                let j = t.floor();
                let f = t - j;
                (j as i64, [1.0 - f, f, 0.0])
            }
            Degree::Two => {
                // Nearest centre j − 0.5 to t: j = round(t + 0.5).
                let j = (t + 0.5).round();
                let s = t - (j - 0.5);
                let w = [0.5 * (0.5 - s) * (0.5 - s), 0.75 - s * s, 0.5 * (0.5 + s) * (0.5 + s)];
                (j as i64 - 1, w)
            }
        }
    }

    /// Functions per axis that [`Degree::weights`] returns.
    pub(crate) fn width(self) -> usize {
        match self {
            Degree::One => 2,
            Degree::Two => 3,
        }
    }

    /// Value of the centred function at offset `s` (cell units).
    fn value(self, s: f64) -> f64 {
        let a = s.abs();
        match self {
            Degree::One => (1.0 - a).max(0.0),
            Degree::Two => {
                if a <= 0.5 {
                    0.75 - a * a
                } else if a < 1.5 {
                    0.5 * (1.5 - a) * (1.5 - a)
                } else {
                    0.0
                }
            }
        }
    }

    /// Derivative of the centred function at offset `s` (cell units).
    fn slope(self, s: f64) -> f64 {
        let a = s.abs();
        let g = match self {
            Degree::One => {
                if a < 1.0 {
                    -1.0
                } else {
                    0.0
                }
            }
            Degree::Two => {
                if a <= 0.5 {
                    -2.0 * a
                } else if a < 1.5 {
                    -(1.5 - a)
                } else {
                    0.0
                }
            }
        };
        g * s.signum()
    }

    /// Half-width of the support in cell units.
    fn radius(self) -> f64 {
        match self {
            Degree::One => 1.0,
            Degree::Two => 1.5,
        }
    }

    /// Two-scale relation: coarse function `k` is `Σ_j w(j − 2k + shift) · fine j`; returns
    /// `(shift, lowest offset, weights)`.
    pub(crate) fn refinement(self) -> (i64, i64, &'static [f64]) {
        match self {
            Degree::One => (0, -1, &[0.5, 1.0, 0.5]),
            Degree::Two => (1, -1, &[0.25, 0.75, 0.75, 0.25]),
        }
    }
}

/// Gauss–Legendre nodes and weights on [−1, 1], exact for polynomials of degree 9.
const GAUSS: [(f64, f64); 5] = [
    (0.0, 0.568_888_888_888_888_9),
    (-0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
    (0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
    (-0.906_179_845_938_664, 0.236_926_885_056_189_1),
    (0.906_179_845_938_664, 0.236_926_885_056_189_1),
];

/// The 1D integrals of one depth, in cell units over the cube `[0, N]`, for every function `j`
/// and offset `Δ ∈ [−reach, reach]` (row-major, `2·reach + 1` per function):
/// `mass = ∫ φ_j φ_{j+Δ}`, `stiff = ∫ φ_j' φ_{j+Δ}'`, `grad = ∫ φ_{j+Δ} φ_j'`,
/// `trace = φ_j φ_{j+Δ}` at both ends.
#[derive(Clone, Debug)]
pub(crate) struct Tables {
    pub reach: i64,
    pub mass: Vec<f64>,
    pub stiff: Vec<f64>,
    pub grad: Vec<f64>,
    pub trace: Vec<f64>,
}

impl Tables {
    pub(crate) fn new(degree: Degree, n: i64) -> Self {
        let count = degree.count(n);
        let reach = degree.reach();
        let stride = (2 * reach + 1) as usize;
        let mut t = Tables {
            reach,
            mass: vec![0.0; count as usize * stride],
            stiff: vec![0.0; count as usize * stride],
            grad: vec![0.0; count as usize * stride],
            trace: vec![0.0; count as usize * stride],
        };
        let r = degree.radius();
        // Functions far enough from both ends all have the translation-invariant integrals:
        // compute a few near each end and one interior row.
        let edge = 4i64;
        let interior = (count / 2).clamp(0, count - 1);
        let row = |j: i64| -> [Vec<f64>; 4] {
            let cj = degree.centre(j);
            let mut out =
                [vec![0.0; stride], vec![0.0; stride], vec![0.0; stride], vec![0.0; stride]];
            for delta in -reach..=reach {
                let k = j + delta;
                if k < 0 || k >= count {
                    continue;
                }
                let ck = degree.centre(k);
                let lo = (cj - r).max(ck - r).max(0.0);
                let hi = (cj + r).min(ck + r).min(n as f64);
                let s = (delta + reach) as usize;
                let (mut m, mut st, mut g) = (0.0, 0.0, 0.0);
                // Pieces between half-integers are polynomial for both degrees.
                let mut a = lo;
                while a < hi {
                    let b = ((a * 2.0).floor() / 2.0 + 0.5).min(hi);
                    let (mid, half) = (0.5 * (a + b), 0.5 * (b - a));
                    for (x, w) in GAUSS {
                        let t = mid + half * x;
                        let (vj, vk) = (degree.value(t - cj), degree.value(t - ck));
                        let (dj, dk) = (degree.slope(t - cj), degree.slope(t - ck));
                        m += w * half * vj * vk;
                        st += w * half * dj * dk;
                        g += w * half * vk * dj;
                    }
                    a = b;
                }
                out[0][s] = m;
                out[1][s] = st;
                out[2][s] = g;
                out[3][s] = degree.value(-cj) * degree.value(-ck)
                    + degree.value(n as f64 - cj) * degree.value(n as f64 - ck);
            }
            out
        };
        let mid = row(interior);
        for j in 0..count {
            let vals = if j < edge || j >= count - edge { row(j) } else { mid.clone() };
            let at = j as usize * stride;
            t.mass[at..at + stride].copy_from_slice(&vals[0]);
            t.stiff[at..at + stride].copy_from_slice(&vals[1]);
            t.grad[at..at + stride].copy_from_slice(&vals[2]);
            t.trace[at..at + stride].copy_from_slice(&vals[3]);
        }
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closed_form_interior_integrals() {
        let t = Tables::new(Degree::One, 16);
        let at = 8 * 3;
        assert!(
            (t.mass[at + 1] - 2.0 / 3.0).abs() < 1e-12 && (t.mass[at] - 1.0 / 6.0).abs() < 1e-12
        );
        assert!((t.stiff[at + 1] - 2.0).abs() < 1e-12 && (t.stiff[at + 2] + 1.0).abs() < 1e-12);
        assert!((t.grad[at + 2] + 0.5).abs() < 1e-12 && (t.grad[at] - 0.5).abs() < 1e-12);
        let t = Tables::new(Degree::Two, 16);
        let at = 8 * 5;
        let m = [1.0 / 120.0, 13.0 / 60.0, 11.0 / 20.0, 13.0 / 60.0, 1.0 / 120.0];
        let s = [-1.0 / 6.0, -1.0 / 3.0, 1.0, -1.0 / 3.0, -1.0 / 6.0];
        for k in 0..5 {
            assert!((t.mass[at + k] - m[k]).abs() < 1e-12, "mass {k}");
            assert!((t.stiff[at + k] - s[k]).abs() < 1e-12, "stiff {k}");
        }
    }

    #[test]
    fn weights_are_a_partition_of_unity_and_refine() {
        for degree in [Degree::One, Degree::Two] {
            for t in [0.0, 0.3, 1.7, 5.5, 7.99] {
                let (j, w) = degree.weights(t);
                let sum: f64 = w[..degree.width()].iter().sum();
                assert!((sum - 1.0).abs() < 1e-12);
                for (i, wi) in w[..degree.width()].iter().enumerate() {
                    let v = degree.value(t - degree.centre(j + i as i64));
                    assert!((v - wi).abs() < 1e-12);
                }
                // Two-scale: a coarse function at coarse coordinate t/2 equals its fine children.
                let (shift, lo, ws) = degree.refinement();
                let k = 3i64;
                let coarse = degree.value(t / 2.0 - degree.centre(k));
                let fine: f64 = ws
                    .iter()
                    .enumerate()
                    .map(|(o, w)| {
                        let jf = 2 * k - shift + lo + o as i64;
                        w * degree.value(t - degree.centre(jf))
                    })
                    .sum();
                assert!((coarse - fine).abs() < 1e-12, "{degree:?} {t}");
            }
        }
    }
}
