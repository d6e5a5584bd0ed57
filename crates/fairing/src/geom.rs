//! Per-triangle quantities and their exact gradients: corner cotangents, corner angles, areas.
//!
//! Everything here is finite for every input, including zero-area and zero-length triangles: the
//! cotangent's denominator (twice the area) is clamped below at `COT_CLAMP · (|u|² + |v|²)`, which
//! bounds |cot| by about `1 / (2 · COT_CLAMP)`, and the clamped expression is differentiated as
//! written, so energy and gradient stay consistent (the finite-difference checks hold on either side
//! of the clamp). Angles use `atan2(|u × v|, u · v)`, exact near 0 and π; where the triangle is flat
//! the angle gradient is taken as zero (the angle is not differentiable there).
//!
//! These kernels are local because `meridian-operators` assembles matrices but does not
//! differentiate the cotangent weights, which the fully differentiated energies need.

use nalgebra::Vector3;

/// Relative floor of the cotangent denominator (see the module docs).
pub(crate) const COT_CLAMP: f64 = 1e-10;

/// Corner position `k` of a triangle, cyclic.
#[inline]
pub(crate) fn next(k: usize) -> usize {
    if k == 2 { 0 } else { k + 1 }
}

/// Corner position before `k`, cyclic.
#[inline]
pub(crate) fn prev(k: usize) -> usize {
    if k == 0 { 2 } else { k - 1 }
}

/// Cotangent of the angle at `p0` in triangle `(p0, p1, p2)`, with the clamp of the module docs.
#[inline]
pub(crate) fn cot(p0: &Vector3<f64>, p1: &Vector3<f64>, p2: &Vector3<f64>) -> f64 {
    let (u, v) = (p1 - p0, p2 - p0);
    let s = u.norm_squared() + v.norm_squared();
    if s == 0.0 {
        return 0.0;
    }
    let c = u.cross(&v).norm().max(COT_CLAMP * s);
    u.dot(&v) / c
}

/// Cotangent of the angle at `p0` and its gradient with respect to `p0`, `p1`, `p2`.
#[inline]
pub(crate) fn cot_grad(
    p0: &Vector3<f64>,
    p1: &Vector3<f64>,
    p2: &Vector3<f64>,
) -> (f64, [Vector3<f64>; 3]) {
    let (u, v) = (p1 - p0, p2 - p0);
    let s = u.norm_squared() + v.norm_squared();
    if s == 0.0 {
        return (0.0, [Vector3::zeros(); 3]);
    }
    let cross = u.cross(&v);
    let area2 = cross.norm();
    let floor = COT_CLAMP * s;
    // Gradients of the (clamped) denominator with respect to u and v.
    let (c, dc_du, dc_dv) = if area2 > floor {
        let n = cross / area2;
        (area2, v.cross(&n), n.cross(&u))
    } else {
        (floor, 2.0 * COT_CLAMP * u, 2.0 * COT_CLAMP * v)
    };
    let d = u.dot(&v);
    let cot = d / c;
    let du = (v - cot * dc_du) / c;
    let dv = (u - cot * dc_dv) / c;
    (cot, [-(du + dv), du, dv])
}

/// Angle at `p0` in triangle `(p0, p1, p2)`, in radians, in `[0, π]`.
#[inline]
pub(crate) fn angle(p0: &Vector3<f64>, p1: &Vector3<f64>, p2: &Vector3<f64>) -> f64 {
    let (u, v) = (p1 - p0, p2 - p0);
    u.cross(&v).norm().atan2(u.dot(&v))
}

/// Angle at `p0` and its gradient with respect to `p0`, `p1`, `p2` (zero where the triangle is
/// flat or a side has zero length).
#[inline]
pub(crate) fn angle_grad(
    p0: &Vector3<f64>,
    p1: &Vector3<f64>,
    p2: &Vector3<f64>,
) -> (f64, [Vector3<f64>; 3]) {
    let (u, v) = (p1 - p0, p2 - p0);
    let cross = u.cross(&v);
    let c = cross.norm();
    let d = u.dot(&v);
    let theta = c.atan2(d);
    let r = c * c + d * d; // = |u|²|v|²
    if c == 0.0 || r == 0.0 || !r.is_finite() {
        return (theta, [Vector3::zeros(); 3]);
    }
    let n = cross / c;
    // dθ = (d·dc − c·dd) / (c² + d²), dc/du = v × n, dd/du = v (and symmetrically for v).
    let du = (d * v.cross(&n) - c * v) / r;
    let dv = (d * n.cross(&u) - c * u) / r;
    (theta, [-(du + dv), du, dv])
}

/// Area of a triangle and its gradient with respect to the three corners (zero gradient for a
/// zero-area triangle, where the area is not differentiable).
#[inline]
pub(crate) fn area_grad(p: &[Vector3<f64>; 3]) -> (f64, [Vector3<f64>; 3]) {
    let cross = (p[1] - p[0]).cross(&(p[2] - p[0]));
    let c = cross.norm();
    if c == 0.0 {
        return (0.0, [Vector3::zeros(); 3]);
    }
    let n = cross / c;
    // ∇_{p_k} A = ½ n × (p_{k+2} − p_{k+1}).
    let g = |k: usize| 0.5 * n.cross(&(p[prev(k)] - p[next(k)]));
    (0.5 * c, [g(0), g(1), g(2)])
}

/// Area of a triangle.
#[inline]
pub(crate) fn area(p: &[Vector3<f64>; 3]) -> f64 {
    0.5 * (p[1] - p[0]).cross(&(p[2] - p[0])).norm()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fd_check(
        f: impl Fn(&[Vector3<f64>; 3]) -> f64,
        g: impl Fn(&[Vector3<f64>; 3]) -> [Vector3<f64>; 3],
        p: [Vector3<f64>; 3],
    ) {
        let h = 1e-6;
        let an = g(&p);
        for k in 0..3 {
            for c in 0..3 {
                let mut a = p;
                let mut b = p;
                a[k][c] += h;
                b[k][c] -= h;
                let fd = (f(&a) - f(&b)) / (2.0 * h);
                assert!(
                    (fd - an[k][c]).abs() < 1e-6 * (1.0 + an[k][c].abs()),
                    "{fd} vs {}",
                    an[k][c]
                );
            }
        }
    }

    #[test]
    fn kernels_match_finite_differences() {
        let p = [
            Vector3::new(0.1, 0.2, -0.3),
            Vector3::new(1.1, 0.1, 0.2),
            Vector3::new(0.3, 0.9, 0.5),
        ];
        fd_check(|p| cot(&p[0], &p[1], &p[2]), |p| cot_grad(&p[0], &p[1], &p[2]).1, p);
        fd_check(|p| angle(&p[0], &p[1], &p[2]), |p| angle_grad(&p[0], &p[1], &p[2]).1, p);
        fd_check(area, |p| area_grad(p).1, p);
    }

    #[test]
    fn degenerate_triangles_stay_finite() {
        let o = Vector3::zeros();
        let x = Vector3::new(1.0, 0.0, 0.0);
        let cases = [[o, x, 2.0 * x], [o, o, x], [o, o, o], [o, x, x]];
        for p in cases {
            for k in 0..3 {
                let (a, b, c) = (&p[k], &p[next(k)], &p[prev(k)]);
                let (ct, gc) = cot_grad(a, b, c);
                let (th, ga) = angle_grad(a, b, c);
                assert!(ct.is_finite() && th.is_finite() && cot(a, b, c).is_finite());
                assert!(gc.iter().chain(ga.iter()).all(|g| g.iter().all(|v| v.is_finite())));
            }
            let (ar, ga) = area_grad(&p);
            assert_eq!(ar, 0.0);
            assert!(ga.iter().all(|g| g.iter().all(|v| v.is_finite())));
        }
    }

    #[test]
    fn equilateral_values() {
        let p = [
            Vector3::new(0.0, 0.0, 0.0),
            Vector3::new(1.0, 0.0, 0.0),
            Vector3::new(0.5, 3f64.sqrt() / 2.0, 0.0),
        ];
        assert!((cot(&p[0], &p[1], &p[2]) - 1.0 / 3f64.sqrt()).abs() < 1e-14);
        assert!((angle(&p[0], &p[1], &p[2]) - std::f64::consts::FRAC_PI_3).abs() < 1e-14);
        assert!((area(&p) - 3f64.sqrt() / 4.0).abs() < 1e-15);
    }
}
