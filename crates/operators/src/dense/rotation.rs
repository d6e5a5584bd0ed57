//! The closest rotation to a 3 × 3 matrix (ARAP local steps, ICP).

use meridian_mesh_core::nalgebra::{Matrix3, Rotation3, Vector3};

use crate::error::{OperatorsError, Result};

/// The rotation `R` minimising `‖R − M‖_F` (orthogonal Procrustes): with `M = UΣVᵀ`,
/// `R = U·diag(1, 1, det(UVᵀ))·Vᵀ`, the sign flip on the smallest singular value removing a
/// reflection. For ARAP local steps pass the covariance `Σ wᵢ eᵢ' eᵢᵀ`; for ICP the
/// cross-covariance of the centred point sets.
///
/// ```
/// use meridian_mesh_core::nalgebra::{Matrix3, Rotation3, Vector3};
/// let r = Rotation3::from_axis_angle(&Vector3::z_axis(), 0.3);
/// let noisy = r.matrix() * 2.0 + Matrix3::identity() * 1e-3;
/// let back = meridian_operators::dense::closest_rotation(&noisy)?;
/// assert!((back.matrix() - r.matrix()).norm() < 1e-3);
/// # Ok::<(), meridian_operators::OperatorsError>(())
/// ```
///
/// Three paths, each equal to the SVD's answer to rounding (1e-12 in the tests): matrices with
/// one singular value well below the other two (the covariances of nearly flat neighbourhoods,
/// most of a surface's, and rank-2 ones) take an exact plane construction; near-isotropic ones
/// with a positive determinant the scaled Newton iteration for the polar factor (Higham 1986);
/// the rest (reflections whose two smallest singular values nearly coincide, rank 1) the SVD.
/// The first two are about ten times faster than the SVD.
///
/// # Errors
/// [`OperatorsError::NonFinite`] for non-finite input, [`OperatorsError::NoConvergence`] if the
/// SVD fails.
pub fn closest_rotation(m: &Matrix3<f64>) -> Result<Rotation3<f64>> {
    if !m.iter().all(|x| x.is_finite()) {
        return Err(OperatorsError::NonFinite { what: "3x3 matrix" });
    }
    // Most covariances of a surface neighbourhood are nearly planar (one singular value well
    // below the other two): the plane construction is exact and cheapest there. Near-isotropic
    // ones take Newton (a few steps); what neither takes well, the SVD.
    let a = m.transpose() * m;
    let (l3, gap) = smallest_eigenvalue(&a).unwrap_or((0.0, 0.0));
    if gap >= PLANE_PREFERRED_GAP {
        if let Some(q) = by_plane(m, &a, l3) {
            return Ok(Rotation3::from_matrix_unchecked(q));
        }
    }
    if let Some(q) = newton_polar(m) {
        return Ok(Rotation3::from_matrix_unchecked(q));
    }
    if gap >= PLANE_MIN_GAP {
        if let Some(q) = by_plane(m, &a, l3) {
            return Ok(Rotation3::from_matrix_unchecked(q));
        }
    }
    by_svd(m)
}

/// Below this `det M / (‖M‖_F / √3)³` (1 for a scaled rotation; about `1.8 σ₃ / σ₁` for two
/// equal large singular values) the Newton iteration is left to the SVD: its inverses lose
/// accuracy as `M` nears singularity, and a negative determinant needs the SVD's axis flip.
const NEWTON_MIN_DET_RATIO: f64 = 1e-3;

/// Newton steps before giving up on a matrix (to the SVD). From the ratio bound above, scaled
/// Newton converges in at most 7 or 8 steps.
const NEWTON_MAX_STEPS: usize = 16;

/// The orthogonal polar factor of `m` by the Frobenius-scaled Newton iteration
/// `X ← ½(γX + γ⁻¹X⁻ᵀ)`, `None` when `m` is not well-conditioned with a positive determinant
/// (see [`NEWTON_MIN_DET_RATIO`]) or the iteration does not settle. For `det M > 0` the polar
/// factor is the closest rotation.
fn newton_polar(m: &Matrix3<f64>) -> Option<Matrix3<f64>> {
    let scale = m.norm() / 3f64.sqrt();
    if !(scale > 0.0 && scale.is_finite()) {
        return None;
    }
    // Normalised so that a scaled rotation starts with unit singular values.
    let mut x = m * (1.0 / scale);
    if !(x.determinant() >= NEWTON_MIN_DET_RATIO) {
        return None;
    }
    for _ in 0..NEWTON_MAX_STEPS {
        let det = x.determinant();
        if !(det > 0.0) {
            return None;
        }
        let inv_t = cofactors(&x) * (1.0 / det);
        let delta_est = (x - inv_t).norm();
        // Higham's scaling speeds up the first steps; near convergence γ ≈ 1 and only adds
        // rounding, so it is dropped there.
        let gamma = if delta_est > 1e-2 { (inv_t.norm() / x.norm()).sqrt() } else { 1.0 };
        let next = x * (0.5 * gamma) + inv_t * (0.5 / gamma);
        let delta = (next - x).norm();
        x = next;
        // Quadratic convergence: a step of 1e-9 leaves an error of about 1e-18.
        if delta <= 1e-9 {
            return Some(x);
        }
    }
    None
}

/// Below this `(σ₂² − σ₃²) / σ₁²` [`by_plane`] leaves the matrix to the SVD: `λ₃` from the
/// cubic and then the smallest right singular vector carry an error of about `ε / gap²` into
/// the rotation (1e-12 at 0.03, measured). Only matrices Newton refuses get here: reflections
/// and near-singular ones.
const PLANE_MIN_GAP: f64 = 0.03;

/// From this gap on [`by_plane`] is tried before Newton: its error is then a few `ε`.
const PLANE_PREFERRED_GAP: f64 = 0.1;

/// The closest rotation of a matrix with a clearly smallest singular value (flat or nearly
/// flat neighbourhoods, whose covariance has rank 2 or close to it, and reflections of them):
/// with `v₃` the smallest right singular vector and `a, b` an orthonormal basis of its plane,
/// the rotation maps `a, b` to the orthogonal polar factor `[q_a q_b]` of the 3 × 2 matrix
/// `[Ma Mb]` and `v₃` to `q_a × q_b`. This equals the SVD's `U diag(1, 1, det UVᵀ) Vᵀ`
/// (`u₁v₁ᵀ + u₂v₂ᵀ + (u₁ × u₂)(v₁ × v₂)ᵀ`) whatever `σ₃` and the sign of the determinant.
/// `a = MᵀM` and `l3` its smallest eigenvalue, well separated from the next (the caller checks
/// the gap); `None` for degenerate input.
fn by_plane(m: &Matrix3<f64>, a: &Matrix3<f64>, l3: f64) -> Option<Matrix3<f64>> {
    // The null vector of MᵀM − λ₃I: the longest cross product of two of its rows.
    let b = *a - Matrix3::identity() * l3;
    let rows = [b.row(0).transpose(), b.row(1).transpose(), b.row(2).transpose()];
    let v3 = unit(
        [rows[0].cross(&rows[1]), rows[0].cross(&rows[2]), rows[1].cross(&rows[2])]
            .into_iter()
            .max_by(|x, y| x.norm_squared().total_cmp(&y.norm_squared()))?,
    )?;
    // A unit vector across v₃ from the axis it leans on least.
    let axis = Vector3::ith(v3.iamin(), 1.0);
    let pa = unit(v3.cross(&axis))?;
    let pb = v3.cross(&pa);
    let (ma, mb) = (m * pa, m * pb);
    // [q_a q_b] = [Ma Mb] G^(−1/2), G the 2 × 2 Gram matrix: √G = (G + √det G · I) / t, so
    // G^(−1/2) = t · adj(G + √det G · I) / det(G + √det G · I) (one division).
    let (g11, g12, g22) = (ma.dot(&ma), ma.dot(&mb), mb.dot(&mb));
    let sdet = (g11 * g22 - g12 * g12).max(0.0).sqrt();
    let t = (g11 + g22 + 2.0 * sdet).sqrt();
    let (p, r, q) = (g11 + sdet, g12, g22 + sdet);
    let det = p * q - r * r;
    if !(det > 0.0) {
        return None;
    }
    let scale = t / det;
    let qa = (ma * q - mb * r) * scale;
    let qb = (mb * p - ma * r) * scale;
    Some(qa * pa.transpose() + qb * pb.transpose() + qa.cross(&qb) * v3.transpose())
}

/// `v / ‖v‖` by one division, `None` for a zero vector.
fn unit(v: Vector3<f64>) -> Option<Vector3<f64>> {
    let n2 = v.norm_squared();
    (n2 > 0.0 && n2.is_finite()).then(|| v * (1.0 / n2.sqrt()))
}

/// The smallest eigenvalue `λ₃` of a symmetric positive semi-definite 3 × 3 matrix and the
/// gap `(λ₂ − λ₃) / λ₁` to the next, `None` when they could not be told apart (a zero matrix,
/// or no convergence: never for a well separated `λ₃`).
///
/// Newton's method on the characteristic polynomial `q(λ) = λ³ − c₂λ² + c₁λ − c₀` from 0:
/// `q` increases and is concave on `[0, λ₃]` (`λ₃ ≤ tr/3`), so the iterates rise monotonically
/// to `λ₃`, quadratically, and the first one, `c₀/c₁`, is already close when `λ₃` is well
/// separated. Cheaper than the trigonometric closed form (no `acos`, `cos`) and as accurate
/// for a separated `λ₃`: about `ε λ₁`, the rounding of `a` itself.
fn smallest_eigenvalue(a: &Matrix3<f64>) -> Option<(f64, f64)> {
    let c2 = a.trace();
    let c1 = a[(0, 0)] * a[(1, 1)] - a[(0, 1)] * a[(1, 0)] + a[(0, 0)] * a[(2, 2)]
        - a[(0, 2)] * a[(2, 0)]
        + a[(1, 1)] * a[(2, 2)]
        - a[(1, 2)] * a[(2, 1)];
    let c0 = a.determinant();
    if !(c2 > 0.0 && c1 > 0.0) {
        return None;
    }
    let mut l = 0.0f64;
    let mut converged = false;
    for _ in 0..SMALLEST_EIGENVALUE_STEPS {
        let q = ((l - c2) * l + c1) * l - c0;
        let dq = (3.0 * l - 2.0 * c2) * l + c1;
        if !(dq > 0.0) {
            return None;
        }
        let step = q / dq;
        l -= step;
        // At the root the step is rounding: a few ε of the trace.
        if step.abs() <= 1e-14 * c2 {
            converged = true;
            break;
        }
    }
    if !converged {
        return None;
    }
    let l3 = l.max(0.0);
    // The other two from the deflated quadratic: λ₁ + λ₂ = c₂ − λ₃, λ₁λ₂ = c₁ − λ₃(λ₁ + λ₂).
    let sum = c2 - l3;
    let prod = c1 - l3 * sum;
    let l1 = 0.5 * (sum + (sum * sum - 4.0 * prod).max(0.0).sqrt());
    let l2 = sum - l1;
    Some((l3, (l2 - l3) / l1))
}

/// Newton steps for [`smallest_eigenvalue`]: a separated eigenvalue takes two or three, one
/// within 1% of the next about a dozen.
const SMALLEST_EIGENVALUE_STEPS: usize = 32;

/// The cofactor matrix: `cof(X) = det(X)·X⁻ᵀ`.
fn cofactors(x: &Matrix3<f64>) -> Matrix3<f64> {
    let c = |i: usize, j: usize| {
        let (i1, i2) = ((i + 1) % 3, (i + 2) % 3);
        let (j1, j2) = ((j + 1) % 3, (j + 2) % 3);
        x[(i1, j1)] * x[(i2, j2)] - x[(i1, j2)] * x[(i2, j1)]
    };
    Matrix3::new(c(0, 0), c(0, 1), c(0, 2), c(1, 0), c(1, 1), c(1, 2), c(2, 0), c(2, 1), c(2, 2))
}

/// The closest rotation from the SVD, for any matrix.
fn by_svd(m: &Matrix3<f64>) -> Result<Rotation3<f64>> {
    let svd = m.svd(true, true);
    let (Some(u), Some(vt)) = (svd.u, svd.v_t) else {
        return Err(OperatorsError::NoConvergence { what: "3x3 SVD", iterations: 0 });
    };
    let mut d = Matrix3::identity();
    if (u * vt).determinant() < 0.0 {
        // Flip the axis of the smallest singular value (nalgebra sorts them decreasingly).
        let smallest = (0..3)
            .min_by(|&a, &b| svd.singular_values[a].total_cmp(&svd.singular_values[b]))
            .unwrap_or(2);
        d[(smallest, smallest)] = -1.0;
    }
    Ok(Rotation3::from_matrix_unchecked(u * d * vt))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reflection_is_removed() {
        let m = Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, -0.5);
        let r = closest_rotation(&m).unwrap();
        assert!((r.matrix().determinant() - 1.0).abs() < 1e-12);
        assert!((r.matrix() - Matrix3::identity()).norm() < 1e-12);
        assert!(closest_rotation(&Matrix3::from_element(f64::NAN)).is_err());
        // Rank-deficient input still gives a proper rotation.
        let r = closest_rotation(&Matrix3::zeros()).unwrap();
        assert!((r.matrix().determinant() - 1.0).abs() < 1e-12);
    }

    /// The Newton path agrees with the SVD to rounding on matrices of every conditioning it
    /// accepts, and the ones it refuses (reflections, near-singular) still get the SVD's answer.
    #[test]
    fn newton_path_matches_the_svd() {
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut rnd = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        let (mut newton, mut plane, mut svd) = (0, 0, 0);
        for i in 0..4000 {
            let r = Rotation3::from_scaled_axis(meridian_mesh_core::nalgebra::Vector3::new(
                3.0 * rnd(),
                3.0 * rnd(),
                3.0 * rnd(),
            ));
            // Stretch by singular values from 1 down to 1e-4, some sign-flipped.
            // σ₃ from 1 down to 1e-4, then exactly 0 and 1e-13 (flat neighbourhoods).
            let s3 = match i % 42 {
                40 => 0.0,
                41 => 1e-13,
                k => 10f64.powf(-4.0 * k as f64 / 39.0),
            };
            let d = Matrix3::from_diagonal(&meridian_mesh_core::nalgebra::Vector3::new(
                2.0,
                1.0 + rnd().abs(),
                if i % 7 == 0 { -s3 } else { s3 },
            ));
            let noise = Matrix3::from_fn(|_, _| 1e-3 * rnd());
            let w = Rotation3::from_scaled_axis(meridian_mesh_core::nalgebra::Vector3::new(
                3.0 * rnd(),
                3.0 * rnd(),
                3.0 * rnd(),
            ));
            // Every third one nearly a scaled rotation (the Newton path).
            let d = if i % 3 == 1 {
                Matrix3::from_diagonal(&meridian_mesh_core::nalgebra::Vector3::new(
                    1.0,
                    1.0 - 0.04 * rnd().abs(),
                    1.0 - 0.04 * rnd().abs(),
                ))
            } else {
                d
            };
            let d = if s3 < 1e-12 { d } else { d + noise };
            let m = r.matrix() * d * w.matrix() * 0.7;
            let fast = closest_rotation(&m).unwrap();
            let slow = by_svd(&m).unwrap();
            let q = fast.matrix();
            assert!((q - slow.matrix()).norm() < 1e-12, "{m} {q} {}", slow.matrix());
            assert!((q.transpose() * q - Matrix3::identity()).norm() < 1e-13);
            assert!((q.determinant() - 1.0).abs() < 1e-13);
            let a = m.transpose() * m;
            let (l3, gap) = smallest_eigenvalue(&a).unwrap_or((0.0, 0.0));
            if gap >= PLANE_PREFERRED_GAP {
                plane += 1
            } else if newton_polar(&m).is_some() {
                newton += 1
            } else if gap >= PLANE_MIN_GAP {
                plane += 1
            } else {
                svd += 1
            }
            // Each path on its own agrees with the SVD wherever it applies.
            if let Some(q) = newton_polar(&m) {
                assert!((q - slow.matrix()).norm() < 1e-12, "newton {m}");
            }
            if gap >= PLANE_MIN_GAP {
                let q = by_plane(&m, &a, l3).unwrap();
                assert!((q - slow.matrix()).norm() < 1e-12, "plane {m}");
            }
        }
        // A σ₂ of 1e-3 of σ₁ leaves the rotation to the SVD.
        let m = Matrix3::from_diagonal(&meridian_mesh_core::nalgebra::Vector3::new(1.0, 1e-3, 0.0));
        assert!(newton_polar(&m).is_none());
        assert!((closest_rotation(&m).unwrap().matrix() - Matrix3::identity()).norm() < 1e-12);
        // The SVD only for reflections whose two smallest singular values nearly coincide.
        assert!(
            newton > 500 && plane > 2000 && svd <= 40,
            "newton {newton}, plane {plane}, svd {svd}"
        );
    }
}
