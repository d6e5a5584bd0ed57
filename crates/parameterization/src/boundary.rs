//! Where the boundary goes: the unit circle, the unit square or any convex polygon, by arc length.

use meridian_mesh_core::TriMesh;

use crate::error::{ParameterizationError, Result};

/// The convex shape the boundary loop is mapped onto.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum BoundaryShape {
    /// The unit circle, as libigl's `map_vertices_to_circle`: the loop's first vertex at angle 0,
    /// angles proportional to arc length, counter-clockwise.
    #[default]
    Circle,
    /// The unit square `[0, 1]²`, starting at the origin, counter-clockwise.
    Square,
    /// A strictly convex, counter-clockwise polygon (at least three corners); the loop's first
    /// vertex goes to the first corner.
    Polygon(Vec<[f64; 2]>),
}

/// Cumulative arc length fractions `t_i ∈ [0, 1)` of a closed loop.
fn arc_fractions(mesh: &TriMesh, lp: &[u32]) -> Vec<f64> {
    let p = mesh.positions();
    let n = lp.len();
    let mut t = Vec::with_capacity(n);
    let mut acc = 0.0;
    for i in 0..n {
        t.push(acc);
        acc += (p[lp[(i + 1) % n] as usize] - p[lp[i] as usize]).norm();
    }
    if acc > 0.0 {
        t.iter_mut().for_each(|x| *x /= acc);
    }
    t
}

fn check_convex(poly: &[[f64; 2]]) -> Result<()> {
    let n = poly.len();
    if n < 3 {
        return Err(ParameterizationError::NotConvex(format!("{n} corner(s)")));
    }
    if poly.iter().flatten().any(|x| !x.is_finite()) {
        return Err(ParameterizationError::NotConvex("non-finite corner".into()));
    }
    let mut turn = 0.0;
    for i in 0..n {
        let (a, b, c) = (poly[i], poly[(i + 1) % n], poly[(i + 2) % n]);
        let cross = (b[0] - a[0]) * (c[1] - b[1]) - (b[1] - a[1]) * (c[0] - b[0]);
        if cross <= 0.0 {
            return Err(ParameterizationError::NotConvex(format!(
                "corner {} does not turn left",
                (i + 1) % n
            )));
        }
        let (u, v) = ([b[0] - a[0], b[1] - a[1]], [c[0] - b[0], c[1] - b[1]]);
        turn += cross.atan2(u[0] * v[0] + u[1] * v[1]);
    }
    // A star polygon turns left everywhere but winds more than once.
    if (turn - std::f64::consts::TAU).abs() > 1e-6 {
        return Err(ParameterizationError::NotConvex("the polygon winds more than once".into()));
    }
    Ok(())
}

/// Positions of the loop's vertices on `shape`, in loop order.
///
/// # Errors
/// [`ParameterizationError::NotConvex`] for a bad polygon.
pub fn map_to_shape(mesh: &TriMesh, lp: &[u32], shape: &BoundaryShape) -> Result<Vec<[f64; 2]>> {
    let t = arc_fractions(mesh, lp);
    let square = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
    let poly: &[[f64; 2]] = match shape {
        BoundaryShape::Circle => {
            return Ok(t
                .iter()
                .map(|&t| {
                    let a = std::f64::consts::TAU * t;
                    [a.cos(), a.sin()]
                })
                .collect());
        }
        BoundaryShape::Square => &square,
        BoundaryShape::Polygon(p) => {
            check_convex(p)?;
            p
        }
    };
    let n = poly.len();
    let seg: Vec<f64> = (0..n)
        .map(|i| {
            let (a, b) = (poly[i], poly[(i + 1) % n]);
            (b[0] - a[0]).hypot(b[1] - a[1])
        })
        .collect();
    let total: f64 = seg.iter().sum();
    let mut out = Vec::with_capacity(t.len());
    let (mut k, mut start) = (0usize, 0.0);
    for &ti in &t {
        let s = ti * total;
        while k + 1 < n && s > start + seg[k] {
            start += seg[k];
            k += 1;
        }
        let (a, b) = (poly[k], poly[(k + 1) % n]);
        let f = ((s - start) / seg[k]).clamp(0.0, 1.0);
        out.push([a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])]);
    }
    Ok(out)
}

/// Width of the shape's bounding box (components are laid out side by side).
pub(crate) fn shape_width(shape: &BoundaryShape) -> f64 {
    match shape {
        BoundaryShape::Circle => 2.0,
        BoundaryShape::Square => 1.0,
        BoundaryShape::Polygon(p) => {
            let (lo, hi) = p
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), q| (l.min(q[0]), h.max(q[0])));
            (hi - lo).max(0.0)
        }
    }
}
