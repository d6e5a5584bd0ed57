//! Signed distance to any triangle mesh, closed or not.
//!
//! mesh-core's [`SignedDistance`] signs by angle-weighted pseudo-normals, which is exact and
//! cheap but only means something on a closed, consistently oriented mesh (it refuses any
//! other). Scans and CAD exports are often open, so this is the one place that picks the sign
//! rule: the pseudo-normal where it applies, otherwise the generalized winding number (inside
//! where `w > ½`), which is what libigl's `signed_distance` does for open
//! meshes with its default sign type. The CLI, the neural-sdf training data and the Python
//! bindings all sign through here, so they agree on every mesh.
//!
//! ```
//! use meridian_inside_outside::signed::{SignRule, signed_distances};
//! use meridian_mesh_core::{nalgebra::Point3, shapes};
//! let sphere = shapes::icosphere(3)?;
//! let (d, rule) = signed_distances(&sphere, &[Point3::origin(), Point3::new(0.0, 2.0, 0.0)])?;
//! assert_eq!(rule, SignRule::PseudoNormal);
//! assert!(d[0].distance < -0.9 && d[1].distance > 0.9);
//! # Ok::<(), meridian_inside_outside::InsideOutsideError>(())
//! ```

use meridian_mesh_core::TriMesh;
use meridian_mesh_core::spatial::signed::Signed;
use meridian_mesh_core::spatial::{MeshBvh, SignedDistance};
use nalgebra::Point3;

use crate::error::{InsideOutsideError, Result};
use crate::exact::WindingNumber;
use crate::field::{INSIDE_FROM, InsideOutside};

/// How the sign of a distance was decided.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SignRule {
    /// Angle-weighted pseudo-normals: the mesh is closed and consistently oriented.
    PseudoNormal,
    /// Generalized winding number (negative where `w > ½`): the mesh has boundary or
    /// non-manifold edges, or inconsistently oriented faces.
    WindingNumber,
}

impl SignRule {
    /// A short phrase for reports ("pseudo-normal", "winding number").
    pub fn describe(self) -> &'static str {
        match self {
            Self::PseudoNormal => "pseudo-normal",
            Self::WindingNumber => "winding number",
        }
    }
}

/// Signed distances (negative inside) from every point to `mesh`, with the closest point and
/// face of each, in input order, and the sign rule that was used (see the module docs).
///
/// # Errors
/// [`InsideOutsideError::NonFiniteQuery`] (or mesh-core's equivalent) for a NaN or infinite
/// coordinate.
pub fn signed_distances(mesh: &TriMesh, points: &[Point3<f64>]) -> Result<(Vec<Signed>, SignRule)> {
    if let Ok(sd) = SignedDistance::new(mesh) {
        return Ok((sd.signed_distances(points)?, SignRule::PseudoNormal));
    }
    let closest = MeshBvh::new(mesh).closest_points(points, None)?;
    let w = WindingNumber::new(mesh)?.values(points)?;
    let rows = closest
        .into_iter()
        .zip(w)
        .enumerate()
        .map(|(index, (c, w))| {
            // No distance limit was given, so every finite query has a closest point.
            let c = c.ok_or(InsideOutsideError::NonFiniteQuery { index })?;
            let d = c.distance_squared.sqrt();
            Ok(Signed { distance: if w > INSIDE_FROM { -d } else { d }, closest: c })
        })
        .collect::<Result<Vec<_>>>()?;
    Ok((rows, SignRule::WindingNumber))
}

#[cfg(test)]
mod tests {
    use meridian_mesh_core::shapes;

    use super::*;

    #[test]
    fn open_mesh_is_signed_by_winding_number() -> Result<()> {
        let sphere = shapes::icosphere(3)?;
        // Remove the last face: a hole, so the pseudo-normal rule no longer applies.
        let last = sphere.n_faces() - 1;
        let open = TriMesh::new(sphere.positions().to_vec(), sphere.faces()[..last].to_vec())?;
        let q = [Point3::new(0.05, 0.1, 0.0), Point3::new(0.0, 0.0, 3.0)];
        let (closed, r1) = signed_distances(&sphere, &q)?;
        let (holed, r2) = signed_distances(&open, &q)?;
        assert_eq!((r1, r2), (SignRule::PseudoNormal, SignRule::WindingNumber));
        for (a, b) in closed.iter().zip(&holed) {
            assert_eq!(a.distance.signum(), b.distance.signum());
            if a.closest.face as usize != last {
                assert!((a.distance - b.distance).abs() < 1e-12);
                assert_eq!(a.closest.face, b.closest.face);
            }
        }
        Ok(())
    }

    #[test]
    fn non_finite_queries_are_refused() -> Result<()> {
        let sphere = shapes::icosphere(1)?;
        assert!(signed_distances(&sphere, &[Point3::new(f64::NAN, 0.0, 0.0)]).is_err());
        Ok(())
    }
}
