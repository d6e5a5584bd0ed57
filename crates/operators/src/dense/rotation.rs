//! The closest rotation to a 3 × 3 matrix (ARAP local steps, ICP).

use meridian_mesh_core::nalgebra::{Matrix3, Rotation3};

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
/// # Errors
/// [`OperatorsError::NonFinite`] for non-finite input, [`OperatorsError::NoConvergence`] if the
/// SVD fails.
pub fn closest_rotation(m: &Matrix3<f64>) -> Result<Rotation3<f64>> {
    if !m.iter().all(|x| x.is_finite()) {
        return Err(OperatorsError::NonFinite { what: "3x3 matrix" });
    }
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
}
