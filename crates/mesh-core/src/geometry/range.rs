//! The coordinate range in which every crate computes safely, checked in one place.
//!
//! Meridian's algorithms form squared lengths, squared areas (`|e₁ × e₂|²`), volumes and
//! products of three lengths (winding numbers): fourth powers of the coordinates at most. In
//! `f64` these stay finite and normal for magnitudes between about `1e-77` and `1e77`, so the
//! policy is **refusal** with a message naming the extent and the safe range, not internal
//! rescaling: positions (of meshes and point clouds) must satisfy `|x| ≤` [`MAX_COORDINATE`], and
//! a mesh that is not a single point must span at least [`MIN_EXTENT`]; query points must
//! satisfy the same bound. [`check_positions`] runs in the validating constructors of
//! [`crate::TriMesh`] and [`crate::PointCloud`] (so no crate above ever sees such a mesh), and
//! [`check_queries`] in every spatial query. Users rescale their input (units are theirs; see
//! `docs/ARCHITECTURE.md`, "Coordinate range").

use nalgebra::Point3;

use crate::error::{MeshError, Result};

/// Largest coordinate magnitude accepted: its fourth power, 1e300, is still finite.
pub const MAX_COORDINATE: f64 = 1e75;

/// Smallest non-zero extent (largest side of the bounding box) accepted: its fourth power,
/// 1e-300, is still a normal `f64`.
pub const MIN_EXTENT: f64 = 1e-75;

/// Checks that every position is within [`MAX_COORDINATE`] and that the extent is zero or at
/// least [`MIN_EXTENT`]. Positions must be finite (checked before).
///
/// # Errors
/// [`MeshError::OutOfRange`] naming the first vertex beyond the bound, or the extent.
pub fn check_positions(positions: &[Point3<f64>]) -> Result<()> {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for (i, p) in positions.iter().enumerate() {
        let m = p.coords.amax();
        if m > MAX_COORDINATE {
            return Err(MeshError::OutOfRange { what: "vertex", index: i, magnitude: m });
        }
        for d in 0..3 {
            lo[d] = lo[d].min(p[d]);
            hi[d] = hi[d].max(p[d]);
        }
    }
    let extent = (0..3).map(|d| hi[d] - lo[d]).fold(0.0, f64::max);
    if extent > 0.0 && extent < MIN_EXTENT {
        return Err(MeshError::TooSmall { extent });
    }
    Ok(())
}

/// Checks that every query point is finite and within [`MAX_COORDINATE`].
///
/// # Errors
/// [`MeshError::NonFiniteQuery`] or [`MeshError::OutOfRange`] naming the first bad query.
pub fn check_queries(points: &[Point3<f64>]) -> Result<()> {
    for (index, p) in points.iter().enumerate() {
        if !(p.x.is_finite() && p.y.is_finite() && p.z.is_finite()) {
            return Err(MeshError::NonFiniteQuery { index });
        }
        let m = p.coords.amax();
        if m > MAX_COORDINATE {
            return Err(MeshError::OutOfRange { what: "query", index, magnitude: m });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{TriMesh, shapes};

    fn scaled(s: f64) -> Result<TriMesh> {
        let m = shapes::icosphere(1)?;
        TriMesh::new(m.positions().iter().map(|p| p * s).collect(), m.faces().to_vec())
    }

    #[test]
    fn meshes_beyond_the_range_are_refused_with_the_range() {
        for s in [1e74, 1.0, 1e-74] {
            assert!(scaled(s).is_ok(), "{s}");
        }
        let e = scaled(1e80).unwrap_err();
        assert!(matches!(e, MeshError::OutOfRange { what: "vertex", .. }), "{e}");
        assert!(e.to_string().contains("1e75"), "{e}");
        let e = scaled(1e-100).unwrap_err();
        assert!(matches!(e, MeshError::TooSmall { .. }), "{e}");
        assert!(e.to_string().contains("1e-75"), "{e}");
        // All vertices at one point: not this check's business (zero area is reported later).
        assert!(check_positions(&[Point3::new(1e-90, 0.0, 0.0); 3]).is_ok());
    }

    #[test]
    fn queries_beyond_the_range_are_refused() {
        assert!(check_queries(&[Point3::new(1e300, 0.0, 0.0)]).is_err());
        assert!(check_queries(&[Point3::new(0.0, f64::NAN, 0.0)]).is_err());
        assert!(check_queries(&[Point3::new(1e70, -1e70, 0.0)]).is_ok());
    }
}
