use nalgebra::{Point3, Vector3};
use rayon::prelude::*;

use crate::mesh::TriMesh;
use crate::par::CHUNK;

/// Axis-aligned bounding box.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoundingBox {
    /// Component-wise minimum.
    pub min: Point3<f64>,
    /// Component-wise maximum.
    pub max: Point3<f64>,
}

impl BoundingBox {
    /// `max − min`.
    pub fn extent(&self) -> Vector3<f64> {
        self.max - self.min
    }

    /// Midpoint of the box.
    pub fn center(&self) -> Point3<f64> {
        nalgebra::center(&self.min, &self.max)
    }

    /// Length of the diagonal.
    pub fn diagonal(&self) -> f64 {
        self.extent().norm()
    }

    /// The smallest box containing both boxes.
    pub fn union(&self, other: &BoundingBox) -> BoundingBox {
        BoundingBox { min: self.min.inf(&other.min), max: self.max.sup(&other.max) }
    }
}

/// Bounding box of all vertices (unreferenced ones included, as libigl and trimesh do).
///
/// ```
/// let b = meridian_mesh_core::geometry::bounding_box(&meridian_mesh_core::shapes::cube()?);
/// assert_eq!(b.extent(), meridian_mesh_core::nalgebra::Vector3::new(1.0, 1.0, 1.0));
/// # Ok::<(), meridian_mesh_core::MeshError>(())
/// ```
pub fn bounding_box(mesh: &TriMesh) -> BoundingBox {
    points_bounding_box(mesh.positions())
}

/// Bounding box of `p`, which must not be empty (meshes and point clouds never are).
pub(crate) fn points_bounding_box(p: &[Point3<f64>]) -> BoundingBox {
    // min/max are exact, so the reduction order does not matter.
    let (min, max) = p
        .par_iter()
        .fold(|| (p[0], p[0]), |(lo, hi), q| (lo.inf(q), hi.sup(q)))
        .reduce(|| (p[0], p[0]), |(a, b), (c, d)| (a.inf(&c), b.sup(&d)));
    BoundingBox { min, max }
}

/// Sum of `term(i)` for `i in 0..n` over fixed chunks combined in order (deterministic).
fn ordered_sum<T, F>(n: usize, term: F) -> T
where
    T: Send + std::iter::Sum<T>,
    F: Fn(usize) -> T + Sync,
{
    let partial: Vec<T> = (0..n.div_ceil(CHUNK))
        .into_par_iter()
        .map(|c| (c * CHUNK..n.min((c + 1) * CHUNK)).map(&term).sum())
        .collect();
    partial.into_iter().sum()
}

/// Mean of all vertex positions (unreferenced vertices included).
pub fn vertex_centroid(mesh: &TriMesh) -> Point3<f64> {
    points_centroid(mesh.positions())
}

/// Mean of a non-empty point set, summed over fixed chunks in order (the same bits for any
/// thread count).
pub(crate) fn points_centroid(p: &[Point3<f64>]) -> Point3<f64> {
    let sum: Vector3<f64> = ordered_sum(p.len(), |i| p[i].coords);
    Point3::from(sum / p.len() as f64)
}

/// Area-weighted centroid of the surface: `Σ A_f c_f / Σ A_f` with `c_f` the face barycentre
/// (trimesh's `center_mass` of a surface shell). Falls back to [`vertex_centroid`] when the
/// total area is zero.
///
/// ```
/// let c = meridian_mesh_core::geometry::surface_centroid(&meridian_mesh_core::shapes::cube()?);
/// assert!(c.coords.norm() < 1e-15);
/// # Ok::<(), meridian_mesh_core::MeshError>(())
/// ```
pub fn surface_centroid(mesh: &TriMesh) -> Point3<f64> {
    let weighted: Vector3<f64> = ordered_sum(mesh.n_faces(), |f| {
        let [a, b, c] = mesh.triangle(f);
        let twice_area = (b - a).cross(&(c - a)).norm();
        (a.coords + b.coords + c.coords) * twice_area
    });
    let twice_total: f64 = ordered_sum(mesh.n_faces(), |f| {
        let [a, b, c] = mesh.triangle(f);
        (b - a).cross(&(c - a)).norm()
    });
    if twice_total > 0.0 {
        Point3::from(weighted / (3.0 * twice_total))
    } else {
        vertex_centroid(mesh)
    }
}

/// Signed volume by the divergence theorem: `Σ a · (b × c) / 6` over faces, with the origin as
/// the apex of the tetrahedra (as libigl and trimesh). Positive for closed meshes with outward
/// faces; for open meshes it depends on the origin.
///
/// ```
/// let v = meridian_mesh_core::geometry::signed_volume(&meridian_mesh_core::shapes::cube()?);
/// assert!((v - 1.0).abs() < 1e-15);
/// # Ok::<(), meridian_mesh_core::MeshError>(())
/// ```
pub fn signed_volume(mesh: &TriMesh) -> f64 {
    let six_v: f64 = ordered_sum(mesh.n_faces(), |f| {
        let [a, b, c] = mesh.triangle(f);
        a.coords.dot(&b.coords.cross(&c.coords))
    });
    six_v / 6.0
}
