//! Known-motion experiments: an asymmetric built-in shape, partial scans, random motions and the
//! error of a recovered motion. Used by the tests, the benches and `meridian demo`.

use meridian_mesh_core::nalgebra::{
    Isometry3, Point3, Translation3, Unit, UnitQuaternion, Vector3,
};
use meridian_mesh_core::{TriMesh, shapes};

use crate::error::Result;

/// A lumpy ellipsoid without rotational symmetry (an icosphere of `subdivisions`, stretched to
/// semi-axes 1, 0.7, 0.5 and bumped radially), so every rigid motion is recoverable.
///
/// # Errors
/// Only if the icosphere cannot be built.
pub fn lumpy(subdivisions: u32) -> Result<TriMesh> {
    let sphere = shapes::icosphere(subdivisions)?;
    let pos = sphere
        .positions()
        .iter()
        .map(|p| {
            let bump =
                1.0 + 0.15 * (3.0 * p.x + 1.0).sin() * (2.0 * p.y).cos() + 0.1 * (5.0 * p.z).sin();
            Point3::new(p.x * bump, 0.7 * p.y * bump, 0.5 * p.z * bump)
        })
        .collect();
    Ok(sphere.with_positions(pos)?)
}

/// The faces of `mesh` whose centroid `c` has `(c − centre)·dir ≥ offset`, `centre` the bounding
/// box centre: a one-sided partial "scan".
///
/// # Errors
/// When no face is kept.
pub fn partial(mesh: &TriMesh, dir: &Vector3<f64>, offset: f64) -> Result<TriMesh> {
    let (mut lo, mut hi) = (mesh.positions()[0].coords, mesh.positions()[0].coords);
    for p in mesh.positions() {
        lo = lo.inf(&p.coords);
        hi = hi.sup(&p.coords);
    }
    let centre = (lo + hi) / 2.0;
    let faces: Vec<[u32; 3]> = mesh
        .faces()
        .iter()
        .copied()
        .filter(|f| {
            let c =
                f.iter().fold(Vector3::zeros(), |a, &v| a + mesh.positions()[v as usize].coords)
                    / 3.0;
            (c - centre).dot(dir) >= offset
        })
        .collect();
    if faces.is_empty() {
        return Err(crate::RegistrationError::Empty(crate::Role::Source));
    }
    Ok(TriMesh::new(mesh.positions().to_vec(), faces)?)
}

/// A motion rotating by `degrees` about a unit `axis` through `centre`, then translating by
/// `shift`.
pub fn motion(
    axis: &Vector3<f64>,
    degrees: f64,
    centre: &Point3<f64>,
    shift: &Vector3<f64>,
) -> Isometry3<f64> {
    let r = UnitQuaternion::from_axis_angle(&Unit::new_normalize(*axis), degrees.to_radians());
    Translation3::from(centre.coords + shift) * r * Translation3::from(-centre.coords)
}

/// Rotation error (degrees) and translation error (length) of `got` against `truth`, the
/// translation compared at the point `at` (the shape's centre: independent of the origin).
pub fn motion_error(got: &Isometry3<f64>, truth: &Isometry3<f64>, at: &Point3<f64>) -> (f64, f64) {
    let rot = got.rotation.angle_to(&truth.rotation).to_degrees();
    ((rot), (got * at - truth * at).norm())
}

/// Bounding-box diagonal and centre of a mesh's vertices.
pub fn extent(mesh: &TriMesh) -> (f64, Point3<f64>) {
    let (mut lo, mut hi) = (mesh.positions()[0].coords, mesh.positions()[0].coords);
    for p in mesh.positions() {
        lo = lo.inf(&p.coords);
        hi = hi.sup(&p.coords);
    }
    ((hi - lo).norm(), Point3::from((lo + hi) / 2.0))
}
