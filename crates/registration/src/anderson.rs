//! Anderson acceleration of the ICP fixed-point iteration (Anderson 1965; for ICP: Pavlov et al.
//! 2018, "AA-ICP", and Zhang, Yao and Deng 2019, "Fast and robust iterative closest point").
//!
//! Plain ICP is a fixed-point map `x ↦ G(x)` on the motion; near the solution it converges
//! linearly, slowly when the surface lets the source slide (point-to-point ICP on smooth shapes
//! takes hundreds of iterations). Anderson acceleration extrapolates from the last `m` iterates:
//! with residuals `f_i = G(x_i) − x_i`, it finds the combination `θ` minimising
//! `|f_k − ΔF θ|` and proposes `G(x_k) − ΔG θ`. The caller keeps the proposal only if it lowers
//! the ICP energy, else it falls back to the plain step `G(x_k)` and calls [`Anderson::reset`]:
//! the energy still decreases every iteration.
//!
//! Motions are parametrised as 6-vectors: the rotation vector, and the displacement of the
//! source centroid `c` divided by the length scale `s` (so both halves are comparable and the
//! rotation is about the data, not the origin).

use meridian_mesh_core::nalgebra::{
    Isometry3, Point3, SMatrix, SVector, Translation3, UnitQuaternion, Vector3, Vector6,
};

/// History length.
pub const DEPTH: usize = 5;

type Cols = SMatrix<f64, 6, DEPTH>;

/// The state of the acceleration: the last iterate and map value, and up to [`DEPTH`]
/// differences, in fixed-size storage (nothing is allocated per iteration).
#[derive(Clone, Debug)]
pub struct Anderson {
    centre: Point3<f64>,
    scale: f64,
    prev: Option<(Vector6<f64>, Vector6<f64>)>,
    df: Cols,
    dg: Cols,
    count: usize,
    next: usize,
}

impl Anderson {
    /// A fresh state for motions of data centred at `centre` with length scale `scale`.
    pub fn new(centre: Point3<f64>, scale: f64) -> Self {
        Self { centre, scale, prev: None, df: Cols::zeros(), dg: Cols::zeros(), count: 0, next: 0 }
    }

    /// Forgets the differences (after a rejected proposal); the last pair stays as the base of
    /// the next difference.
    pub fn reset(&mut self) {
        self.count = 0;
        self.next = 0;
    }

    /// Given the current iterate `x = t` and the plain ICP step from it, `g = G(t)`, records
    /// them and returns the accelerated proposal (`g` itself while there is no history or the
    /// least-squares problem is singular).
    pub fn propose(&mut self, t: &Isometry3<f64>, g: &Isometry3<f64>) -> Isometry3<f64> {
        let (x, gx) = (self.encode(t), self.encode(g));
        let f = gx - x;
        if let Some((px, pg)) = self.prev {
            let pf = pg - px;
            self.df.set_column(self.next, &(f - pf));
            self.dg.set_column(self.next, &(gx - pg));
            self.next = (self.next + 1) % DEPTH;
            self.count = (self.count + 1).min(DEPTH);
        }
        self.prev = Some((x, gx));
        if self.count == 0 {
            return *g;
        }
        // Normal equations of min |f − ΔF θ| over the filled columns; unused columns get an
        // identity row so the fixed-size system stays regular. A small relative ridge keeps
        // nearly collinear histories (common once converged) from amplifying rounding.
        let mut a = SMatrix::<f64, DEPTH, DEPTH>::identity();
        let mut b = SVector::<f64, DEPTH>::zeros();
        let mut trace = 0.0;
        for i in 0..self.count {
            for j in 0..self.count {
                a[(i, j)] = self.df.column(i).dot(&self.df.column(j));
            }
            b[i] = self.df.column(i).dot(&f);
            trace += a[(i, i)];
        }
        if !(trace > 0.0 && trace.is_finite()) {
            return *g;
        }
        for i in 0..self.count {
            a[(i, i)] += 1e-10 * trace;
        }
        let Some(chol) = a.cholesky() else { return *g };
        let theta = chol.solve(&b);
        let mut y = gx;
        for i in 0..self.count {
            y -= self.dg.column(i) * theta[i];
        }
        if y.iter().all(|v| v.is_finite()) { self.decode(&y) } else { *g }
    }

    fn encode(&self, t: &Isometry3<f64>) -> Vector6<f64> {
        let w = t.rotation.scaled_axis();
        let u = (t * self.centre - self.centre) / self.scale;
        Vector6::new(w.x, w.y, w.z, u.x, u.y, u.z)
    }

    fn decode(&self, y: &Vector6<f64>) -> Isometry3<f64> {
        let r = UnitQuaternion::from_scaled_axis(Vector3::new(y[0], y[1], y[2]));
        let u = Vector3::new(y[3], y[4], y[5]) * self.scale;
        let t = self.centre.coords + u - r * self.centre.coords;
        Isometry3::from_parts(Translation3::from(t), r)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use meridian_mesh_core::nalgebra::Matrix6;

    #[test]
    fn encode_decode_round_trip() {
        let aa = Anderson::new(Point3::new(1.0, -2.0, 0.5), 3.0);
        let t = Isometry3::new(Vector3::new(0.3, 0.1, -0.2), Vector3::new(0.2, -0.4, 0.7));
        let back = aa.decode(&aa.encode(&t));
        assert!(back.rotation.angle_to(&t.rotation) < 1e-14);
        assert!((back.translation.vector - t.translation.vector).norm() < 1e-14);
    }

    #[test]
    fn accelerates_a_linear_contraction_to_its_fixed_point() {
        // G(x) = x* + M (x − x*) with a slow contraction: plain iteration needs ~1000 steps
        // for 1e-9; Anderson with 5 columns solves the 6-dimensional linear map in a few.
        let c = Point3::origin();
        let mut aa = Anderson::new(c, 1.0);
        let star = Vector6::new(0.1, -0.2, 0.05, 0.3, 0.2, -0.1);
        let m = Matrix6::from_diagonal(&Vector6::new(0.99, 0.98, 0.9, 0.5, 0.97, 0.95));
        let map = |x: &Vector6<f64>| star + m * (x - star);
        let mut x = Vector6::zeros();
        for _ in 0..20 {
            let t = aa.decode(&x);
            let g = aa.decode(&map(&aa.encode(&t)));
            let next = aa.propose(&t, &g);
            x = aa.encode(&next);
        }
        assert!((x - star).norm() < 1e-6, "{}", (x - star).norm());
    }
}
