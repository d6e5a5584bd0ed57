//! The watertight ray–triangle test of Woop, Benthin and Wald ("Watertight ray/triangle
//! intersection", JCGT 2013) with the symbolic-perturbation tie break described in
//! [`super::ray`], on its own so that other crates that count crossings (inside-outside's ray
//! voting) make exactly the same decisions, bit for bit, as [`super::MeshBvh`]'s ray casting.

use nalgebra::Vector3;

/// The shear that makes a ray direction the `+z` axis (section 3 of the paper): the transformed
/// vertices are the same for every triangle that shares them, so no edge is lost.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shear {
    /// Axes of the sheared x, y and z; `k[2]` is the direction's dominant axis.
    pub k: [usize; 3],
    /// `d[kx]/d[kz]`, `d[ky]/d[kz]` and `1/d[kz]`.
    pub s: [f64; 3],
}

/// A crossing found by [`Shear::hit`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Crossing {
    /// Ray parameter of the crossing (never NaN; any sign: the caller applies its range).
    pub t: f64,
    /// The three edge functions (opposite vertices `a`, `b`, `c`); divided by [`Crossing::det`]
    /// they are the barycentric coordinates.
    pub edges: [f64; 3],
    /// Their sum, twice the signed area of the sheared triangle.
    pub det: f64,
}

impl Shear {
    /// The shear of direction `d` (finite and non-zero).
    pub fn new(d: &Vector3<f64>) -> Self {
        let d = [d.x, d.y, d.z];
        let mut kz = 0;
        for k in 1..3 {
            if d[k].abs() > d[kz].abs() {
                kz = k;
            }
        }
        let mut kx = (kz + 1) % 3;
        let mut ky = (kx + 1) % 3;
        if d[kz] < 0.0 {
            std::mem::swap(&mut kx, &mut ky);
        }
        Shear { k: [kx, ky, kz], s: [d[kx] / d[kz], d[ky] / d[kz], 1.0 / d[kz]] }
    }

    /// Whether the line through `org` along the direction crosses triangle `(a, b, c)`, and
    /// where. A line through a shared edge or vertex of a consistently oriented surface crosses
    /// exactly one of the triangles there.
    #[inline]
    pub fn hit(&self, org: &[f64; 3], a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> Option<Crossing> {
        let [kx, ky, kz] = self.k;
        let [sx, sy, sz] = self.s;
        let v = |p: [f64; 3]| {
            let q = [p[0] - org[0], p[1] - org[1], p[2] - org[2]];
            (q[kx] - sx * q[kz], q[ky] - sy * q[kz], sz * q[kz])
        };
        let (ax, ay, az) = v(a);
        let (bx, by, bz) = v(b);
        let (cx, cy, cz) = v(c);
        let u = cx * by - cy * bx;
        let vv = ax * cy - ay * cx;
        let w = bx * ay - by * ax;
        let det = u + vv + w;
        if det == 0.0 || !det.is_finite() {
            return None;
        }
        let sign = det.signum();
        // Edge directions: U is edge b→c, V is c→a, W is a→b.
        let edges = [(u, cx - bx, cy - by), (vv, ax - cx, ay - cy), (w, bx - ax, by - ay)];
        for (e, dx, dy) in edges {
            let e = e * sign;
            if e < 0.0 {
                return None;
            }
            if e == 0.0 {
                // Symbolic perturbation: E(p + (ε, ε²)) = E + ε·dy − ε²·dx.
                let (dx, dy) = (dx * sign, dy * sign);
                if !(dy > 0.0 || (dy == 0.0 && dx < 0.0)) {
                    return None;
                }
            }
        }
        let t = (u * az + vv * bz + w * cz) / det;
        if t.is_nan() {
            return None;
        }
        Some(Crossing { t, edges: [u, vv, w], det })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crossing_of_a_unit_triangle() {
        let s = Shear::new(&Vector3::new(0.0, 0.0, 2.0));
        let (a, b, c) = ([0.0, 0.0, 1.0], [1.0, 0.0, 1.0], [0.0, 1.0, 1.0]);
        let x = s.hit(&[0.25, 0.25, 0.0], a, b, c).expect("crossing");
        assert!((x.t - 0.5).abs() < 1e-15);
        let bary = x.edges.map(|e| e / x.det);
        assert!((bary[0] - 0.5).abs() < 1e-15 && (bary[1] - 0.25).abs() < 1e-15);
        assert!(s.hit(&[1.0, 1.0, 0.0], a, b, c).is_none());
        // Behind the origin: found, with a negative t for the caller to reject.
        assert!(s.hit(&[0.25, 0.25, 2.0], a, b, c).expect("line crossing").t < 0.0);
    }

    #[test]
    fn a_shared_edge_is_crossed_once() {
        let s = Shear::new(&Vector3::new(0.3, -0.2, 1.0));
        let (p, q) = ([0.0, 0.0, 0.0], [1.0, 1.0, 0.0]);
        let (l, r) = ([0.0, 1.0, 0.0], [1.0, 0.0, 0.0]);
        // The line through the edge's midpoint: exactly one of the two faces sharing it.
        let o = [0.5 - 0.3, 0.5 + 0.2, -1.0];
        let hits = [s.hit(&o, p, q, l), s.hit(&o, q, p, r)];
        assert_eq!(hits.iter().filter(|h| h.is_some()).count(), 1);
    }
}
