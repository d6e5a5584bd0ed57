use nalgebra::{Isometry3, Matrix3, Matrix4, Point3, Similarity3, Vector3};
use rayon::prelude::*;

use super::measures::{bounding_box, signed_volume, surface_centroid};
use crate::error::{MeshError, Result};
use crate::mesh::{TriMesh, VertexAttributes};

fn with_normals(
    mesh: TriMesh,
    map: impl Fn(&Vector3<f64>) -> Vector3<f64> + Sync,
) -> Result<TriMesh> {
    let Some(normals) = &mesh.attributes().normals else { return Ok(mesh) };
    let normals = normals
        .par_iter()
        .map(|n| {
            let m = map(n);
            let len = m.norm();
            if len > 0.0 { m / len } else { m }
        })
        .collect();
    let attributes = VertexAttributes { normals: Some(normals), ..mesh.attributes().clone() };
    mesh.with_vertex_attributes(attributes)
}

/// Applies an affine 4 × 4 matrix (column vectors: `p' = A p + t`) and returns a new mesh.
///
/// Normal attributes are mapped by the inverse transpose (through the cofactor matrix, so
/// singular maps work) and renormalised. A reflection (`det A < 0`) also reverses every face, so
/// CCW stays outward (as trimesh's `apply_transform`); otherwise the connectivity cache is kept.
///
/// ```
/// use meridian_mesh_core::{geometry::{transform, signed_volume}, nalgebra::Matrix4, shapes::cube};
/// let m = transform(&cube()?, &Matrix4::new_nonuniform_scaling(&[-2.0, 1.0, 1.0].into()))?;
/// assert!((signed_volume(&m) - 2.0).abs() < 1e-12);
/// # Ok::<(), meridian_mesh_core::MeshError>(())
/// ```
///
/// # Errors
/// [`MeshError::InvalidArgument`] when the last row is not `(0, 0, 0, 1)` or an entry is not
/// finite; [`MeshError::NonFinitePosition`] if a result overflows.
pub fn transform(mesh: &TriMesh, matrix: &Matrix4<f64>) -> Result<TriMesh> {
    let last = matrix.row(3);
    if !matrix.iter().all(|x| x.is_finite())
        || last[0] != 0.0
        || last[1] != 0.0
        || last[2] != 0.0
        || last[3] != 1.0
    {
        return Err(MeshError::InvalidArgument(format!(
            "transform needs a finite affine matrix with last row (0, 0, 0, 1), got {matrix}"
        )));
    }
    let a: Matrix3<f64> = matrix.fixed_view::<3, 3>(0, 0).into_owned();
    let t: Vector3<f64> = matrix.fixed_view::<3, 1>(0, 3).into_owned();
    let positions = mesh.positions().par_iter().map(|p| Point3::from(a * p.coords + t)).collect();
    let det = a.determinant();
    let (c0, c1, c2) = (a.column(0), a.column(1), a.column(2));
    let cofactor = Matrix3::from_columns(&[c1.cross(&c2), c2.cross(&c0), c0.cross(&c1)]);
    let cofactor = if det < 0.0 { -cofactor } else { cofactor };
    let moved = if det < 0.0 {
        let faces = mesh.faces().iter().map(|&[a, b, c]| [a, c, b]).collect();
        TriMesh::with_attributes(positions, faces, mesh.attributes().clone())?
    } else {
        mesh.with_positions(positions)?
    };
    with_normals(moved, |n| cofactor * n)
}

/// Applies a rigid motion; connectivity is kept, normal attributes are rotated.
///
/// # Errors
/// [`MeshError::NonFinitePosition`] if the isometry has non-finite entries.
pub fn transform_isometry(mesh: &TriMesh, iso: &Isometry3<f64>) -> Result<TriMesh> {
    let positions = mesh.positions().par_iter().map(|p| iso * p).collect();
    with_normals(mesh.with_positions(positions)?, |n| iso.rotation * n)
}

/// Applies a similarity (rotation, uniform positive scale, translation); connectivity is kept,
/// normal attributes are rotated.
///
/// # Errors
/// [`MeshError::NonFinitePosition`] if the similarity has non-finite entries.
pub fn transform_similarity(mesh: &TriMesh, sim: &Similarity3<f64>) -> Result<TriMesh> {
    let positions = mesh.positions().par_iter().map(|p| sim * p).collect();
    with_normals(mesh.with_positions(positions)?, |n| sim.isometry.rotation * n)
}

/// Translates the bounding-box centre to the origin and scales uniformly so that the longest
/// side is 1: the result fits `[−½, ½]³`.
///
/// ```
/// use meridian_mesh_core::{geometry::{bounding_box, normalize_to_unit_box}, shapes::torus};
/// let m = normalize_to_unit_box(&torus(3.0, 1.0, 16, 8)?)?;
/// assert!((bounding_box(&m).extent().max() - 1.0).abs() < 1e-12);
/// # Ok::<(), meridian_mesh_core::MeshError>(())
/// ```
///
/// # Errors
/// [`MeshError::InvalidArgument`] when all vertices coincide.
pub fn normalize_to_unit_box(mesh: &TriMesh) -> Result<TriMesh> {
    let b = bounding_box(mesh);
    let size = b.extent().max();
    if size <= 0.0 {
        return Err(MeshError::InvalidArgument(
            "cannot normalise a mesh whose vertices all coincide".into(),
        ));
    }
    let c = b.center();
    let positions = mesh.positions().par_iter().map(|p| Point3::from((p - c) / size)).collect();
    mesh.with_positions(positions)
}

/// Scales uniformly about the area-weighted surface centroid so that the signed volume becomes
/// `target`.
///
/// ```
/// use meridian_mesh_core::{geometry::{signed_volume, normalize_to_volume}, shapes::icosphere};
/// let m = normalize_to_volume(&icosphere(2)?, 1.0)?;
/// assert!((signed_volume(&m) - 1.0).abs() < 1e-12);
/// # Ok::<(), meridian_mesh_core::MeshError>(())
/// ```
///
/// # Errors
/// [`MeshError::InvalidArgument`] when `target` is not positive and finite or the mesh's signed
/// volume is not positive (open, inverted or flat: re-orient or close it first).
pub fn normalize_to_volume(mesh: &TriMesh, target: f64) -> Result<TriMesh> {
    if !(target > 0.0 && target.is_finite()) {
        return Err(MeshError::InvalidParameter {
            name: "target",
            reason: format!("target volume must be positive, got {target}"),
        });
    }
    let volume = signed_volume(mesh);
    if volume.is_nan() || volume <= 0.0 {
        return Err(MeshError::InvalidArgument(format!(
            "cannot scale to a volume: the signed volume is {volume} (not positive)"
        )));
    }
    let s = (target / volume).cbrt();
    let c = surface_centroid(mesh);
    let positions = mesh.positions().par_iter().map(|p| c + (p - c) * s).collect();
    mesh.with_positions(positions)
}
