//! Triangulation of polygon faces by ear clipping in the polygon's best-fit plane.

use nalgebra::{Point3, Vector2, Vector3};

use crate::error::{MeshError, Result};

/// Triangulates one polygon (vertex indices into `positions`, in order) and appends the triangles
/// to `out`, keeping the polygon's orientation.
///
/// The polygon is projected onto its best-fit plane (Newell's normal), then ears are clipped, so
/// non-convex planar polygons come out right. A polygon whose projection has no ear (numerically
/// degenerate or self-intersecting) falls back to a fan from its first vertex for what is left.
///
/// # Errors
/// [`MeshError::PolygonTooSmall`] for fewer than three vertices (`polygon` names it in the error).
pub fn triangulate_polygon(
    positions: &[Point3<f64>],
    poly: &[u32],
    polygon: usize,
    out: &mut Vec<[u32; 3]>,
) -> Result<()> {
    match poly.len() {
        n if n < 3 => Err(MeshError::PolygonTooSmall { polygon, n }),
        3 => {
            out.push([poly[0], poly[1], poly[2]]);
            Ok(())
        }
        _ => {
            ear_clip(positions, poly, out);
            Ok(())
        }
    }
}

fn ear_clip(positions: &[Point3<f64>], poly: &[u32], out: &mut Vec<[u32; 3]>) {
    let p = |i: u32| positions[i as usize].coords;
    // Newell's normal: robust best-fit plane normal of a (possibly non-planar) polygon.
    let mut normal = Vector3::zeros();
    for (i, &a) in poly.iter().enumerate() {
        let (u, v) = (p(a), p(poly[(i + 1) % poly.len()]));
        normal += Vector3::new(
            (u.y - v.y) * (u.z + v.z),
            (u.z - v.z) * (u.x + v.x),
            (u.x - v.x) * (u.y + v.y),
        );
    }
    let len = normal.norm();
    if !(len > 0.0 && len.is_finite()) {
        fan(poly, out);
        return;
    }
    let n = normal / len;
    let helper = if n.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
    let ex = n.cross(&helper).normalize();
    let ey = n.cross(&ex);
    let pts: Vec<Vector2<f64>> =
        poly.iter().map(|&i| Vector2::new(p(i).dot(&ex), p(i).dot(&ey))).collect();
    // In this frame the polygon is counter-clockwise (positive area) because the frame's normal is
    // the polygon's own Newell normal.
    let mut idx: Vec<usize> = (0..poly.len()).collect();
    let cross = |a: Vector2<f64>, b: Vector2<f64>, c: Vector2<f64>| (b - a).perp(&(c - a));
    while idx.len() > 3 {
        let m = idx.len();
        let mut best: Option<(usize, f64)> = None;
        for i in 0..m {
            let (a, b, c) = (pts[idx[(i + m - 1) % m]], pts[idx[i]], pts[idx[(i + 1) % m]]);
            let turn = cross(a, b, c);
            if turn <= 0.0 {
                continue;
            }
            let blocked = idx.iter().enumerate().any(|(j, &q)| {
                if j == i || j == (i + m - 1) % m || j == (i + 1) % m {
                    return false;
                }
                let x = pts[q];
                cross(a, b, x) >= 0.0 && cross(b, c, x) >= 0.0 && cross(c, a, x) >= 0.0
            });
            if blocked {
                continue;
            }
            // Among valid ears prefer the best-shaped one (largest minimum angle proxy): it keeps
            // the triangulation free of needless slivers for convex polygons too.
            let quality =
                turn / ((b - a).norm_squared() + (c - b).norm_squared() + (a - c).norm_squared());
            if best.is_none_or(|(_, q)| quality > q) {
                best = Some((i, quality));
            }
        }
        let Some((i, _)) = best else {
            fan(&idx.iter().map(|&k| poly[k]).collect::<Vec<_>>(), out);
            return;
        };
        let m = idx.len();
        out.push([poly[idx[(i + m - 1) % m]], poly[idx[i]], poly[idx[(i + 1) % m]]]);
        idx.remove(i);
    }
    out.push([poly[idx[0]], poly[idx[1]], poly[idx[2]]]);
}

fn fan(poly: &[u32], out: &mut Vec<[u32; 3]>) {
    for k in 1..poly.len() - 1 {
        out.push([poly[0], poly[k], poly[k + 1]]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn area2d(positions: &[Point3<f64>], tris: &[[u32; 3]]) -> f64 {
        tris.iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| positions[i as usize]);
                0.5 * (b - a).cross(&(c - a)).z
            })
            .sum()
    }

    #[test]
    fn non_convex_l_shape() {
        // An L-shaped hexagon in z = 0 whose fan from vertex 1 would leave the polygon.
        let pos: Vec<Point3<f64>> = [(0., 0.), (2., 0.), (2., 1.), (1., 1.), (1., 2.), (0., 2.)]
            .iter()
            .map(|&(x, y)| Point3::new(x, y, 0.0))
            .collect();
        let poly = [1, 2, 3, 4, 5, 0];
        let mut out = vec![];
        triangulate_polygon(&pos, &poly, 0, &mut out).unwrap();
        assert_eq!(out.len(), 4);
        assert!((area2d(&pos, &out) - 3.0).abs() < 1e-12);
        for t in &out {
            let [a, b, c] = t.map(|i| pos[i as usize]);
            assert!((b - a).cross(&(c - a)).z > 0.0, "triangle {t:?} flipped");
        }
    }

    #[test]
    fn quad_and_too_small() {
        let pos: Vec<Point3<f64>> = [(0., 0.), (1., 0.), (1., 1.), (0., 1.)]
            .iter()
            .map(|&(x, y)| Point3::new(x, y, 0.0))
            .collect();
        let mut out = vec![];
        triangulate_polygon(&pos, &[0, 1, 2, 3], 0, &mut out).unwrap();
        assert_eq!(out.len(), 2);
        assert!((area2d(&pos, &out) - 1.0).abs() < 1e-12);
        assert!(matches!(
            triangulate_polygon(&pos, &[0, 1], 7, &mut out),
            Err(MeshError::PolygonTooSmall { polygon: 7, n: 2 })
        ));
    }
}
