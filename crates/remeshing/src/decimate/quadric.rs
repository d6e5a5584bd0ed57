//! The quadric error metric of Garland & Heckbert 1997: the weighted sum of squared distances of
//! a point to a set of planes, stored as the symmetric 4×4 matrix `Σ w·(n, d)(n, d)ᵀ`.

use meridian_mesh_core::nalgebra::{Matrix3, Point3, Vector3};

/// A quadric `Q(x) = xᵀAx + 2bᵀx + c`: the upper triangle of `A` (`a00 a01 a02 a11 a12 a22`),
/// `b` and `c`, plus the total plane weight (so that an error can be turned into a mean squared
/// distance).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Quadric {
    a: [f64; 6],
    b: [f64; 3],
    c: f64,
    weight: f64,
}

impl Quadric {
    /// The quadric of the plane through `point` with unit normal `normal`, weighted by `weight`.
    pub fn plane(point: &Point3<f64>, normal: &Vector3<f64>, weight: f64) -> Self {
        let [x, y, z] = [normal.x, normal.y, normal.z];
        let d = -normal.dot(&point.coords);
        let w = weight;
        Self {
            a: [w * x * x, w * x * y, w * x * z, w * y * y, w * y * z, w * z * z],
            b: [w * x * d, w * y * d, w * z * d],
            c: w * d * d,
            weight: w,
        }
    }

    /// The sum of two quadrics.
    #[inline]
    pub fn add(&self, o: &Self) -> Self {
        let mut r = *self;
        r.add_assign(o);
        r
    }

    /// Adds `o` in place.
    #[inline]
    pub fn add_assign(&mut self, o: &Self) {
        for (x, y) in self.a.iter_mut().zip(&o.a) {
            *x += y;
        }
        for (x, y) in self.b.iter_mut().zip(&o.b) {
            *x += y;
        }
        self.c += o.c;
        self.weight += o.weight;
    }

    /// The quadric `(p·g + d)²·w` of an affine function of the position (an attribute's linear
    /// interpolant over a face, Hoppe 1999), as the geometric part of an attribute quadric; it
    /// adds no plane weight.
    pub(crate) fn affine(g: &Vector3<f64>, d: f64, w: f64) -> Self {
        let [x, y, z] = [g.x, g.y, g.z];
        Self {
            a: [w * x * x, w * x * y, w * x * z, w * y * y, w * y * z, w * z * z],
            b: [w * x * d, w * y * d, w * z * d],
            c: w * d * d,
            weight: 0.0,
        }
    }

    /// Subtracts `(p·g + e)²/w`: eliminating an attribute whose optimal value at `p` is
    /// `(p·g + e)/w` (the Schur complement of Hoppe 1999, §5).
    pub(crate) fn eliminate(&mut self, g: &Vector3<f64>, e: f64, w: f64) {
        if w > 0.0 {
            let mut q = Self::affine(g, e, 1.0 / w);
            q.weight = 0.0;
            for x in &mut q.a {
                *x = -*x;
            }
            for x in &mut q.b {
                *x = -*x;
            }
            q.c = -q.c;
            self.add_assign(&q);
        }
    }

    /// The total plane weight.
    pub fn weight(&self) -> f64 {
        self.weight
    }

    /// `Q(p)`: the weighted sum of squared distances of `p` to the planes (clamped at 0 against
    /// rounding).
    #[inline]
    pub fn error(&self, p: &Point3<f64>) -> f64 {
        let [a00, a01, a02, a11, a12, a22] = self.a;
        let (x, y, z) = (p.x, p.y, p.z);
        let q = a00 * x * x
            + a11 * y * y
            + a22 * z * z
            + 2.0 * (a01 * x * y + a02 * x * z + a12 * y * z)
            + 2.0 * (self.b[0] * x + self.b[1] * y + self.b[2] * z)
            + self.c;
        q.max(0.0)
    }

    /// The minimiser of `Q`, or `None` when `A` is (near) singular: a flat or cylindrical
    /// neighbourhood, where the minimum is a plane or a line and the caller picks a point.
    ///
    /// Singularity is judged relative to the scale of `A` (its largest diagonal entry), so the
    /// test does not depend on the mesh's units.
    pub fn minimiser(&self) -> Option<Point3<f64>> {
        let [a00, a01, a02, a11, a12, a22] = self.a;
        let m = Matrix3::new(a00, a01, a02, a01, a11, a12, a02, a12, a22);
        let scale = a00.max(a11).max(a22);
        // Also refuses NaN.
        if scale.is_nan() || scale <= 0.0 {
            return None;
        }
        let det = m.determinant();
        // det is cubic in the scale of A: compare with scale³ (a relative condition bound).
        if det.abs() <= 1e-10 * scale * scale * scale {
            return None;
        }
        let x = m.try_inverse()? * -Vector3::new(self.b[0], self.b[1], self.b[2]);
        x.iter().all(|c| c.is_finite()).then(|| Point3::from(x))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn error_is_the_weighted_squared_distance_and_three_planes_meet_at_the_minimiser() {
        let p = Point3::new(1.0, 2.0, 3.0);
        let qx = Quadric::plane(&p, &Vector3::x(), 2.0);
        let qy = Quadric::plane(&p, &Vector3::y(), 1.0);
        let qz = Quadric::plane(&p, &Vector3::z(), 1.0);
        let q = qx.add(&qy).add(&qz);
        let x = Point3::new(4.0, 2.0, 1.0);
        // 2·3² + 0 + 2².
        assert!((q.error(&x) - 22.0).abs() < 1e-12);
        assert!((q.weight() - 4.0).abs() < 1e-15);
        let m = q.minimiser().expect("three independent planes");
        assert!((m - p).norm() < 1e-12);
        // Two planes meet in a line: no unique minimiser.
        assert!(qx.add(&qy).minimiser().is_none());
    }

    #[test]
    fn eliminating_an_attribute_gives_the_minimum_over_it() {
        // Q(p, s) = 3·(s − g·p − d)², one attribute: eliminating s at its optimum leaves 0.
        let (g, d, w) = (Vector3::new(0.3, -1.0, 2.0), 0.7, 3.0);
        let mut q = Quadric::affine(&g, d, w);
        // The (p, s) cross term is −2·s·w·(g·p + d) and the s² term w·s².
        q.eliminate(&(g * w), d * w, w);
        for p in [Point3::new(1.0, 2.0, 3.0), Point3::new(-4.0, 0.5, 0.0)] {
            assert!(q.error(&p) < 1e-9, "{}", q.error(&p));
        }
        // Plus a plane: the remainder is the plane's squared distance.
        let plane = Quadric::plane(&Point3::origin(), &Vector3::z(), 2.0);
        let total = plane.add(&q);
        assert!((total.error(&Point3::new(5.0, 1.0, 0.5)) - 0.5).abs() < 1e-9);
    }
}
