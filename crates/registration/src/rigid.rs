//! The two closed-form steps of ICP.
//!
//! - [`closest_rotation`] and [`kabsch`]: the rotation and translation that best map weighted
//!   points onto their partners in the least-squares sense (Kabsch 1976, Umeyama 1991): the SVD of
//!   the 3×3 cross-covariance, with the sign of the weakest singular direction flipped when the
//!   best orthogonal matrix would be a reflection.
//! - [`PlaneSystem`]: the 6×6 normal equations of point-to-plane ICP (Chen and Medioni 1992),
//!   linearising the rotation as `R ≈ I + [ω]×`. Coordinates are centred on the source centroid
//!   and divided by a length scale (the bounding-box diagonal), so rotation and translation
//!   unknowns have comparable units and the eigenvalues of the normal matrix measure how well
//!   each motion is constrained ([`Degeneracy`]). The system is solved in its eigenbasis,
//!   ignoring directions with eigenvalues below `1e-12·λ_max`: a plane or a cylinder has exactly
//!   unconstrained motions, and the minimum-norm step leaves them alone instead of amplifying
//!   rounding into a large slide.

use nalgebra::{
    Isometry3, Matrix3, Matrix6, Point3, Rotation3, SymmetricEigen, Translation3, UnitQuaternion,
    Vector3, Vector6,
};
use serde::Serialize;

use crate::reduce::Accumulate;

/// The rotation nearest to `m` in the Frobenius norm (`U·diag(1, 1, ±1)·Vᵀ` from the SVD
/// `m = U Σ Vᵀ`, the sign making the determinant +1): `meridian_operators`' closest-rotation
/// helper, shared with ARAP. `None` for a non-finite matrix or a failed SVD.
///
/// ```
/// use meridian_registration::rigid::closest_rotation;
/// use meridian_mesh_core::nalgebra::{Matrix3, Rotation3, Vector3};
/// let r = Rotation3::from_axis_angle(&Vector3::z_axis(), 0.3);
/// let noisy = r.matrix() * 2.0 + Matrix3::repeat(1e-9);
/// let back = closest_rotation(&noisy).expect("finite");
/// assert!(back.angle_to(&r) < 1e-8);
/// ```
pub fn closest_rotation(m: &Matrix3<f64>) -> Option<Rotation3<f64>> {
    meridian_operators::dense::closest_rotation(m).ok()
}

/// Weighted first and second moments of point pairs `(x, q)`, accumulated in two passes:
/// [`Centroids`] then [`CrossCovariance`] about those centroids (no cancellation far from the
/// origin).
#[derive(Clone, Copy, Debug, Default)]
pub struct Centroids {
    /// Sum of weights.
    pub weight: f64,
    /// Weighted sum of source points.
    pub x: Vector3<f64>,
    /// Weighted sum of target points.
    pub q: Vector3<f64>,
}

impl Accumulate for Centroids {
    fn merge(&mut self, o: &Self) {
        self.weight += o.weight;
        self.x += o.x;
        self.q += o.q;
    }
}

/// Weighted cross-covariance `Σ w (x − x̄)(q − q̄)ᵀ`.
#[derive(Clone, Copy, Debug, Default)]
pub struct CrossCovariance(pub Matrix3<f64>);

impl Accumulate for CrossCovariance {
    fn merge(&mut self, o: &Self) {
        self.0 += o.0;
    }
}

/// The rigid motion `T` minimising `Σ w |T x − q|²` from the centroids and the cross-covariance
/// about them. `None` when the weights sum to zero or the input is not finite.
pub fn kabsch(c: &Centroids, h: &CrossCovariance) -> Option<Isometry3<f64>> {
    if !crate::check::positive(c.weight) {
        return None;
    }
    let xm = c.x / c.weight;
    let qm = c.q / c.weight;
    // H = Σ (x − x̄)(q − q̄)ᵀ; R = closest rotation to Hᵀ.
    let r = closest_rotation(&h.0.transpose())?;
    let t = qm - r * xm;
    Some(Isometry3::from_parts(Translation3::from(t), UnitQuaternion::from_rotation_matrix(&r)))
}

/// The accumulated point-to-plane normal equations `A ξ = g` in centred, scaled coordinates.
#[derive(Clone, Copy, Debug, Default)]
pub struct PlaneSystem {
    /// `Σ w a aᵀ` with `a = [y × n, n]`, `y = (x − c)/s`.
    pub a: Matrix6<f64>,
    /// `Σ w a b` with `b = −(x − q)·n / s`.
    pub g: Vector6<f64>,
    /// Sum of weights.
    pub weight: f64,
}

impl Accumulate for PlaneSystem {
    fn merge(&mut self, o: &Self) {
        self.a += o.a;
        self.g += o.g;
        self.weight += o.weight;
    }
}

impl PlaneSystem {
    /// Adds one pair: source point `x`, target point `q`, target normal `n`, weight `w`, about
    /// centre `c` with length scale `s`.
    #[inline]
    pub fn add(
        &mut self,
        x: &Point3<f64>,
        q: &Point3<f64>,
        n: &Vector3<f64>,
        w: f64,
        c: &Point3<f64>,
        s: f64,
    ) {
        let y = (x - c) / s;
        let yn = y.cross(n);
        let a = Vector6::new(yn.x, yn.y, yn.z, n.x, n.y, n.z);
        let b = -(x - q).dot(n) / s;
        // Only the upper triangle is accumulated; `symmetric` mirrors it.
        for j in 0..6 {
            let wa = w * a[j];
            for i in 0..=j {
                self.a[(i, j)] += wa * a[i];
            }
            self.g[j] += wa * b;
        }
        self.weight += w;
    }

    /// The full symmetric matrix from the accumulated upper triangle.
    pub fn symmetric(&self) -> Matrix6<f64> {
        let mut m = self.a;
        for j in 0..6 {
            for i in j + 1..6 {
                m[(i, j)] = m[(j, i)];
            }
        }
        m
    }

    /// Solves for the motion (minimum-norm in unconstrained directions) and measures its
    /// degeneracy. `c` and `s` must be those used in [`PlaneSystem::add`].
    pub fn solve(
        &self,
        c: &Point3<f64>,
        s: f64,
        threshold: f64,
    ) -> Option<(Isometry3<f64>, Degeneracy)> {
        if !crate::check::positive(self.weight) {
            return None;
        }
        let m = self.symmetric() / self.weight;
        if !m.iter().all(|x| x.is_finite()) {
            return None;
        }
        let eig = SymmetricEigen::new(m);
        let lmax = eig.eigenvalues.max();
        if !crate::check::positive(lmax) {
            return None;
        }
        let g = self.g / self.weight;
        let mut xi = Vector6::zeros();
        for k in 0..6 {
            let l = eig.eigenvalues[k];
            if l > 1e-12 * lmax {
                let v = eig.eigenvectors.column(k);
                xi += v * (v.dot(&g) / l);
            }
        }
        let omega = Vector3::new(xi[0], xi[1], xi[2]);
        let tau = Vector3::new(xi[3], xi[4], xi[5]) * s;
        // Exact rotation of the linearised step (the exponential map of ω), about c.
        let r = UnitQuaternion::from_scaled_axis(omega);
        let t = c.coords - r * c.coords + tau;
        Some((
            Isometry3::from_parts(Translation3::from(t), r),
            Degeneracy::new(&eig.eigenvalues, threshold),
        ))
    }
}

/// How well the surface pins down each rigid motion: the eigenvalues of the point-to-plane normal
/// matrix (per unit weight, in coordinates centred on the source and scaled by the target's
/// bounding-box diagonal), smallest first.
///
/// A plane leaves three motions free (two slides, one spin), a cylinder two (slide along and
/// spin about its axis), a sphere three spins: their smallest eigenvalues are zero to rounding.
/// `ratio = λ_min / λ_max`; the registration is flagged `degenerate` when the ratio is below the
/// threshold (default `1e-4`), and `weak_directions` counts the eigenvalues under
/// `threshold · λ_max`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Degeneracy {
    /// Eigenvalues, ascending.
    pub eigenvalues: [f64; 6],
    /// Smallest over largest eigenvalue.
    pub ratio: f64,
    /// Number of eigenvalues below `threshold · λ_max`.
    pub weak_directions: usize,
    /// `ratio < threshold`.
    pub degenerate: bool,
}

impl Degeneracy {
    /// From (unsorted) eigenvalues.
    pub fn new(values: &Vector6<f64>, threshold: f64) -> Self {
        let mut e: [f64; 6] = std::array::from_fn(|k| values[k].max(0.0));
        e.sort_by(f64::total_cmp);
        let lmax = e[5];
        let ratio = if lmax > 0.0 { e[0] / lmax } else { 0.0 };
        let weak_directions = e.iter().filter(|&&l| l < threshold * lmax).count();
        Self { eigenvalues: e, ratio, weak_directions, degenerate: ratio < threshold }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closest_rotation_fixes_reflections() {
        let reflect = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, -1.0));
        let r = closest_rotation(&reflect).expect("finite");
        assert!((r.matrix().determinant() - 1.0).abs() < 1e-12);
        assert!(closest_rotation(&Matrix3::repeat(f64::NAN)).is_none());
    }

    #[test]
    fn kabsch_recovers_an_exact_motion() {
        let truth = Isometry3::new(Vector3::new(0.3, -2.0, 5.0), Vector3::new(0.4, -0.2, 0.9));
        let xs: Vec<Point3<f64>> = (0..20)
            .map(|i| {
                let f = i as f64;
                Point3::new((f * 0.7).sin(), (f * 1.3).cos(), (f * 0.37).sin() * 2.0)
            })
            .collect();
        let mut c = Centroids::default();
        for x in &xs {
            let q = truth * x;
            c.weight += 1.0;
            c.x += x.coords;
            c.q += q.coords;
        }
        let (xm, qm) = (c.x / c.weight, c.q / c.weight);
        let mut h = CrossCovariance::default();
        for x in &xs {
            h.0 += (x.coords - xm) * ((truth * x).coords - qm).transpose();
        }
        let got = kabsch(&c, &h).expect("well posed");
        assert!(got.rotation.angle_to(&truth.rotation) < 1e-12);
        assert!((got.translation.vector - truth.translation.vector).norm() < 1e-12);
    }
}
