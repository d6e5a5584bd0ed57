//! Input checks shared by sources and targets.

use meridian_mesh_core::nalgebra::{Matrix3, Point3, SymmetricEigen, Vector3};

use crate::error::{RegistrationError, Result, Role};

/// `x > 0`, false for NaN (named, so that `!positive(x)` reads as "not positive, or NaN").
#[inline]
pub(crate) fn positive(x: f64) -> bool {
    x > 0.0
}

/// Checks that `points` has at least 3 finite, non-collinear points; returns the bounding-box
/// diagonal and the centroid.
pub(crate) fn check_points(points: &[Point3<f64>], role: Role) -> Result<(f64, Point3<f64>)> {
    if points.is_empty() {
        return Err(RegistrationError::Empty(role));
    }
    if let Some(index) = points.iter().position(|p| !p.coords.iter().all(|x| x.is_finite())) {
        return Err(RegistrationError::NonFinite { role, index });
    }
    if points.len() < 3 {
        return Err(RegistrationError::TooFewPoints { role, n: points.len() });
    }
    let mut lo = points[0].coords;
    let mut hi = lo;
    let mut sum = Vector3::zeros();
    for p in points {
        lo = lo.inf(&p.coords);
        hi = hi.sup(&p.coords);
        sum += p.coords;
    }
    let centroid = Point3::from(sum / points.len() as f64);
    let diagonal = (hi - lo).norm();
    let mut cov = Matrix3::zeros();
    for p in points {
        let d = p - centroid;
        cov += d * d.transpose();
    }
    let mut e: Vec<f64> = SymmetricEigen::new(cov).eigenvalues.iter().copied().collect();
    e.sort_by(f64::total_cmp);
    // Collinear (or coincident): the middle principal variance vanishes next to the largest.
    if !crate::check::positive(diagonal) || e[1] <= 1e-20 * e[2] {
        return Err(RegistrationError::Collinear(role));
    }
    Ok((diagonal, centroid))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejects_bad_sets() {
        let line: Vec<_> = (0..10).map(|i| Point3::new(i as f64, 2.0 * i as f64, 0.0)).collect();
        assert!(matches!(check_points(&line, Role::Source), Err(RegistrationError::Collinear(_))));
        assert!(matches!(check_points(&[], Role::Target), Err(RegistrationError::Empty(_))));
        let two = [Point3::origin(), Point3::new(1.0, 0.0, 0.0)];
        assert!(matches!(
            check_points(&two, Role::Source),
            Err(RegistrationError::TooFewPoints { n: 2, .. })
        ));
        let nan = [Point3::origin(), Point3::new(f64::NAN, 0.0, 0.0), Point3::new(0.0, 1.0, 0.0)];
        assert!(matches!(
            check_points(&nan, Role::Source),
            Err(RegistrationError::NonFinite { index: 1, .. })
        ));
        let tri = [Point3::origin(), Point3::new(1.0, 0.0, 0.0), Point3::new(0.0, 1.0, 0.0)];
        assert!(check_points(&tri, Role::Source).is_ok());
    }
}
