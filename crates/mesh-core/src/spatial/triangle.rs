//! Closest point on one triangle, with the feature (face, edge, vertex) it lies on.
//!
//! The region tests follow Ericson, *Real-Time Collision Detection* (2005), §5.1.5: Voronoi regions
//! of the vertices, then of the edges, else the interior. A triangle of zero area (collinear or
//! coincident corners) has no interior region; it is answered as the nearest of its three edges,
//! so it still gives a finite, correct distance and never disturbs its neighbours.

use nalgebra::{Point3, Vector3};

/// The part of a triangle a closest point lies on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Feature {
    /// Strictly inside the triangle.
    Face,
    /// On the edge opposite corner `k` (between corners `k+1` and `k+2`, mod 3).
    Edge(u8),
    /// On corner `k`.
    Vertex(u8),
}

/// Closest point of a triangle to a query.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrianglePoint {
    /// The closest point.
    pub point: Point3<f64>,
    /// Its barycentric coordinates (sum to 1, each in `[0, 1]`).
    pub barycentric: [f64; 3],
    /// Squared distance from the query.
    pub distance_squared: f64,
    /// Feature the point lies on.
    pub feature: Feature,
}

/// Closest point of triangle `t` to `p`.
///
/// ```
/// use meridian_mesh_core::{nalgebra::Point3, spatial::{closest_on_triangle, Feature}};
/// let t = [Point3::new(0.0, 0.0, 0.0), Point3::new(1.0, 0.0, 0.0), Point3::new(0.0, 1.0, 0.0)];
/// let c = closest_on_triangle(&Point3::new(0.25, 0.25, 2.0), &t);
/// assert_eq!(c.feature, Feature::Face);
/// assert!((c.distance_squared - 4.0).abs() < 1e-15);
/// ```
pub fn closest_on_triangle(p: &Point3<f64>, t: &[Point3<f64>; 3]) -> TrianglePoint {
    let [a, b, c] = *t;
    let ab = b - a;
    let ac = c - a;
    let ap = p - a;
    let d1 = ab.dot(&ap);
    let d2 = ac.dot(&ap);
    if d1 <= 0.0 && d2 <= 0.0 {
        return at(p, a, [1.0, 0.0, 0.0], Feature::Vertex(0));
    }
    let bp = p - b;
    let d3 = ab.dot(&bp);
    let d4 = ac.dot(&bp);
    if d3 >= 0.0 && d4 <= d3 {
        return at(p, b, [0.0, 1.0, 0.0], Feature::Vertex(1));
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let v = d1 / (d1 - d3);
        return at(p, a + ab * v, [1.0 - v, v, 0.0], Feature::Edge(2));
    }
    let cp = p - c;
    let d5 = ab.dot(&cp);
    let d6 = ac.dot(&cp);
    if d6 >= 0.0 && d5 <= d6 {
        return at(p, c, [0.0, 0.0, 1.0], Feature::Vertex(2));
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let w = d2 / (d2 - d6);
        return at(p, a + ac * w, [1.0 - w, 0.0, w], Feature::Edge(1));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return at(p, b + (c - b) * w, [0.0, 1.0 - w, w], Feature::Edge(0));
    }
    let denom = va + vb + vc;
    // Interior region. A degenerate triangle (denom 0, or rounding making it tiny against the
    // edge lengths) falls through to the edges instead of dividing by ~0.
    let scale = ab.norm_squared() * ac.norm_squared();
    if denom > 1e-20 * scale && denom.is_finite() {
        let v = vb / denom;
        let w = vc / denom;
        let q = a + ab * v + ac * w;
        return at(p, q, [1.0 - v - w, v, w], Feature::Face);
    }
    degenerate(p, t)
}

fn at(p: &Point3<f64>, q: Point3<f64>, barycentric: [f64; 3], feature: Feature) -> TrianglePoint {
    TrianglePoint { point: q, barycentric, distance_squared: (p - q).norm_squared(), feature }
}

/// Nearest of the three edges (as segments) of a triangle with no interior.
fn degenerate(p: &Point3<f64>, t: &[Point3<f64>; 3]) -> TrianglePoint {
    let mut best: Option<TrianglePoint> = None;
    for k in 0..3 {
        let (i, j) = ((k + 1) % 3, (k + 2) % 3);
        let d: Vector3<f64> = t[j] - t[i];
        let len2 = d.norm_squared();
        let s = if len2 > 0.0 { ((p - t[i]).dot(&d) / len2).clamp(0.0, 1.0) } else { 0.0 };
        let mut bary = [0.0; 3];
        bary[i] = 1.0 - s;
        bary[j] = s;
        let feature = if s == 0.0 {
            Feature::Vertex(i as u8)
        } else if s == 1.0 {
            Feature::Vertex(j as u8)
        } else {
            Feature::Edge(k as u8)
        };
        let cand = at(p, t[i] + d * s, bary, feature);
        if best.is_none_or(|b| cand.distance_squared < b.distance_squared) {
            best = Some(cand);
        }
    }
    // Three candidates were produced; the fallback only satisfies the type checker.
    best.unwrap_or_else(|| at(p, t[0], [1.0, 0.0, 0.0], Feature::Vertex(0)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn brute(p: &Point3<f64>, t: &[Point3<f64>; 3]) -> f64 {
        // Dense sampling of the triangle: an upper bound that converges to the true distance.
        let n = 200;
        let mut best = f64::INFINITY;
        for i in 0..=n {
            for j in 0..=(n - i) {
                let (u, v) = (i as f64 / n as f64, j as f64 / n as f64);
                let q = t[0] + (t[1] - t[0]) * u + (t[2] - t[0]) * v;
                best = best.min((p - q).norm_squared());
            }
        }
        best
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        #[test]
        fn matches_dense_sampling(c in proptest::collection::vec(-1.0f64..1.0, 12)) {
            let t = [Point3::new(c[0], c[1], c[2]), Point3::new(c[3], c[4], c[5]), Point3::new(c[6], c[7], c[8])];
            let p = Point3::new(c[9], c[10], c[11]);
            let r = closest_on_triangle(&p, &t);
            let b = brute(&p, &t);
            prop_assert!(r.distance_squared <= b + 1e-12);
            prop_assert!(b.sqrt() - r.distance_squared.sqrt() < 0.02);
            let q = t[0] * r.barycentric[0] + t[1].coords * r.barycentric[1] + t[2].coords * r.barycentric[2];
            prop_assert!((q - r.point).norm() < 1e-12);
        }
    }

    #[test]
    fn degenerate_triangles_give_finite_answers() {
        let p = Point3::new(0.3, 0.7, -0.2);
        let line =
            [Point3::new(0.0, 0.0, 0.0), Point3::new(1.0, 0.0, 0.0), Point3::new(2.0, 0.0, 0.0)];
        let r = closest_on_triangle(&p, &line);
        assert!((r.distance_squared - (0.49 + 0.04)).abs() < 1e-14);
        let dot = [Point3::new(1.0, 1.0, 1.0); 3];
        let r = closest_on_triangle(&p, &dot);
        assert!((r.distance_squared - (p - dot[0]).norm_squared()).abs() < 1e-14);
        assert!(r.barycentric.iter().all(|b| b.is_finite()));
    }
}
