//! Mean value coordinates of points with respect to a closed triangle cage, by the robust
//! evaluation of Ju, Schaefer & Warren 2005 (their Figure 4 pseudocode).
//!
//! For a point `x` with unit directions `u_j` and distances `d_j` to the cage vertices, each
//! triangle contributes through its spherical angles `θ_i = 2 asin(|u_{i+1} − u_{i−1}|/2)`,
//! `h = Σθ/2`, `c_i = 2 sin h sin(h − θ_i) / (sin θ_{i+1} sin θ_{i−1}) − 1` and
//! `s_i = sign(det[u₁ u₂ u₃]) √(1 − c_i²)` (the cosine and signed sine of the spherical
//! triangle's angle at corner `i`):
//! `w_i += (θ_i − c_{i+1} θ_{i−1} − c_{i−1} θ_{i+1}) / (d_i sin θ_{i+1} s_{i−1})`, and
//! `λ = w / Σw`. The angles come from sines and cosines of vector products rather than the
//! paper's `asin` and `√(1 − c_i²)` (which lose half the digits next to a face; see
//! `coordinates`). Points on the cage are handled exactly: a point on a cage vertex gets that
//! vertex's indicator, a point on a triangle (`π − h` below ε) the triangle's barycentric
//! coordinates, and triangles in the point's plane but away from it (`|s_i|` below ε) are
//! skipped (their contribution vanishes).

use faer::Mat;
use meridian_mesh_core::nalgebra::{Point3, Vector3};
use rayon::prelude::*;

use super::Cage;
use crate::error::{DeformError, Result};

/// Points inside the cage are what cage deformation is for; points outside get coordinates
/// too, but the user should ask for them.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Outside {
    /// Refuse a point outside the cage ([`DeformError::OutsideCage`]), the default.
    #[default]
    Refuse,
    /// Extend the coordinates outside (they still reproduce affine maps exactly).
    Allow,
}

/// Largest dense coordinate matrix [`mean_value_coordinates`] builds (points × cage vertices,
/// 512 MiB of `f64`); [`cage_deform`] needs no matrix.
pub const MAX_COORDINATES: usize = 1 << 26;

/// Angle tolerance of the on-a-triangle and in-its-plane tests (radians).
const ANGLE_EPS: f64 = 1e-12;
/// Distance tolerance of the on-a-vertex test, relative to the cage's bounding-box diagonal.
const DISTANCE_EPS: f64 = 1e-12;

/// The dense `points × cage vertices` mean value coordinates; each row sums to one.
///
/// ```
/// use meridian_deformation::cage::{mean_value_coordinates, Cage, Outside};
/// use meridian_mesh_core::nalgebra::Point3;
/// let cage = Cage::new(meridian_mesh_core::shapes::cube()?)?; // [−½, ½]³
/// let x = Point3::new(0.1, -0.2, 0.3);
/// let l = mean_value_coordinates(&cage, &[x], Outside::Refuse)?;
/// let back = (0..8).fold(Point3::origin(), |p, j| p + cage.mesh().positions()[j].coords * l[(0, j)]);
/// assert!((back - x).norm() < 1e-12); // linear precision
/// assert!((0..8).all(|j| l[(0, j)] > 0.0)); // positive inside a convex cage
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
/// [`DeformError::InvalidParameter`] when the matrix would exceed [`MAX_COORDINATES`] entries
/// (use [`cage_deform`]) or a point is not finite, [`DeformError::OutsideCage`] naming the
/// first point outside the cage under [`Outside::Refuse`], [`DeformError::NonFinite`] if the
/// coordinates of a point cannot be formed.
pub fn mean_value_coordinates(
    cage: &Cage,
    points: &[Point3<f64>],
    outside: Outside,
) -> Result<Mat<f64>> {
    let nc = cage.n_vertices();
    if points.len().saturating_mul(nc) > MAX_COORDINATES {
        return Err(DeformError::InvalidParameter {
            name: "points",
            reason: format!(
                "{} points × {nc} cage vertices exceed the dense coordinate limit of {MAX_COORDINATES} \
             entries: deform with cage_deform, which keeps no matrix",
                points.len()
            ),
        });
    }
    let rows = per_point(cage, points, outside, |l, _| l.to_vec())?;
    Ok(Mat::from_fn(points.len(), nc, |i, j| rows[i][j]))
}

/// Moves `points` with the cage: each point's mean value coordinates with respect to `cage`
/// applied to the cage vertices moved to `deformed` (one position per cage vertex).
///
/// # Errors
/// [`DeformError::LengthMismatch`] when `deformed` has not one position per cage vertex,
/// [`DeformError::InvalidParameter`] for a non-finite position, and as
/// [`mean_value_coordinates`] (without the size limit).
pub fn cage_deform(
    cage: &Cage,
    deformed: &[Point3<f64>],
    points: &[Point3<f64>],
    outside: Outside,
) -> Result<Vec<Point3<f64>>> {
    if deformed.len() != cage.n_vertices() {
        return Err(DeformError::LengthMismatch {
            what: "vertices of the deformed cage",
            expected: cage.n_vertices(),
            got: deformed.len(),
        });
    }
    if let Some(j) = deformed.iter().position(|p| !p.iter().all(|x| x.is_finite())) {
        return Err(DeformError::InvalidParameter {
            name: "deformed_cage",
            reason: format!("vertex {j} of the deformed cage is not finite"),
        });
    }
    per_point(cage, points, outside, |l, _| {
        l.iter().zip(deformed).fold(Point3::origin(), |p, (w, c)| p + c.coords * *w)
    })
}

/// Computes every point's coordinates (one rayon task per point, own scratch) and maps them
/// with the cage's winding number at the point.
pub(super) fn per_point<T: Send>(
    cage: &Cage,
    points: &[Point3<f64>],
    outside: Outside,
    map: impl Fn(&[f64], f64) -> T + Sync,
) -> Result<Vec<T>> {
    if let Some(i) = points.iter().position(|p| !p.iter().all(|x| x.is_finite())) {
        return Err(DeformError::InvalidParameter {
            name: "points",
            reason: format!("point {i} is not finite"),
        });
    }
    let cp = cage.mesh().positions();
    let faces = cage.mesh().faces();
    let bb = meridian_mesh_core::geometry::bounding_box(cage.mesh());
    let eps = DISTANCE_EPS * (bb.max - bb.min).norm();
    let nc = cp.len();
    points
        .par_iter()
        .enumerate()
        .map_init(
            || (vec![0.0; nc], vec![Vector3::zeros(); nc], vec![0.0; nc]),
            |(d, u, l), (i, x)| {
                let winding = coordinates(cp, faces, eps, x, d, u, l)?;
                if outside == Outside::Refuse && winding < 0.5 {
                    return Err(DeformError::OutsideCage { point: i, winding });
                }
                Ok(map(l, winding))
            },
        )
        .collect()
}

/// Fills `l` with the coordinates of `x` and returns the cage's winding number at `x` (1 on
/// the cage itself).
fn coordinates(
    cp: &[Point3<f64>],
    faces: &[[u32; 3]],
    eps: f64,
    x: &Point3<f64>,
    d: &mut [f64],
    u: &mut [Vector3<f64>],
    l: &mut [f64],
) -> Result<f64> {
    l.fill(0.0);
    for (j, p) in cp.iter().enumerate() {
        let v = p - x;
        d[j] = v.norm();
        if d[j] < eps {
            l[j] = 1.0;
            return Ok(1.0);
        }
        u[j] = v / d[j];
    }
    let mut solid = 0.0;
    for f in faces {
        let [a, b, c] = f.map(|v| v as usize);
        let ids = [a, b, c];
        let (u1, u2, u3) = (u[a], u[b], u[c]);
        let det = u1.dot(&u2.cross(&u3));
        // Van Oosterom–Strackee: the signed solid angle of the triangle seen from x.
        solid += 2.0 * det.atan2(1.0 + u1.dot(&u2) + u2.dot(&u3) + u3.dot(&u1));
        // θ_i: the arc opposite corner i, from its sine and cosine (accurate at every size);
        // sin θ_i is also |u_{i+1} × u_{i−1}|.
        let mut theta = [0.0f64; 3];
        let mut sin_t = [0.0f64; 3];
        let mut normal = [Vector3::zeros(); 3];
        for i in 0..3 {
            let (a, b) = (ids[(i + 1) % 3], ids[(i + 2) % 3]);
            normal[i] = u[a].cross(&u[b]);
            sin_t[i] = normal[i].norm();
            theta[i] = sin_t[i].atan2(u[a].dot(&u[b]));
        }
        let h = 0.5 * (theta[0] + theta[1] + theta[2]);
        if std::f64::consts::PI - h < ANGLE_EPS {
            // x lies on this triangle: its barycentric coordinates.
            l.fill(0.0);
            let mut sum = 0.0;
            for i in 0..3 {
                let w = sin_t[i] * d[ids[(i + 2) % 3]] * d[ids[(i + 1) % 3]];
                l[ids[i]] += w;
                sum += w;
            }
            for i in 0..3 {
                l[ids[i]] /= sum;
            }
            return Ok(1.0);
        }
        if sin_t.iter().any(|&s| s <= ANGLE_EPS) {
            // x is on the line of an edge, outside the triangle, so in its plane: no
            // contribution.
            continue;
        }
        // c_i, s_i: cosine and signed sine of the spherical triangle's angle at corner i. The
        // paper gets c_i from the half-angle identity and s_i = ±√(1 − c_i²); near the face
        // c_i → −1 and that square root loses half the digits (errors ∝ ε/depth² in the
        // reproduced point), so both come from the corner's two edge normals instead:
        // cos = n₊·n₋ / (|n₊||n₋|), sin = det[u₁ u₂ u₃] / (|n₊||n₋|).
        let mut cc = [0.0f64; 3];
        let mut ss = [0.0f64; 3];
        let mut flat = false;
        for i in 0..3 {
            let (next, prev) = ((i + 1) % 3, (i + 2) % 3);
            // normal[prev] = u_i × u_{i+1} and normal[next] = u_{i−1} × u_i = −(u_i × u_{i−1}).
            let denom = sin_t[prev] * sin_t[next];
            cc[i] = (-normal[prev].dot(&normal[next]) / denom).clamp(-1.0, 1.0);
            ss[i] = det / denom;
            flat |= ss[i].abs() <= ANGLE_EPS;
        }
        if flat {
            // x is in the triangle's plane, outside it: no contribution.
            continue;
        }
        for i in 0..3 {
            let (next, prev) = ((i + 1) % 3, (i + 2) % 3);
            l[ids[i]] += (theta[i] - cc[next] * theta[prev] - cc[prev] * theta[next])
                / (d[ids[i]] * theta[next].sin() * ss[prev]);
        }
    }
    let sum: f64 = l.iter().sum();
    if !(sum.abs() > 0.0) || !sum.is_finite() {
        return Err(DeformError::NonFinite { what: "a mean value coordinate", iteration: 0 });
    }
    for w in l.iter_mut() {
        *w /= sum;
    }
    Ok(solid / (4.0 * std::f64::consts::PI))
}
