//! The [`PointCloud`] value type.

use std::sync::{Arc, OnceLock};

use nalgebra::{Isometry3, Point3, Vector3};

use super::normals::{NormalParams, estimate_normals};
use crate::error::{MeshError, Result};
use crate::geometry::{BoundingBox, points_bounding_box, points_centroid};
use crate::mesh::TriMesh;
use crate::spatial::KdTree;

/// A point cloud: `f64` positions with optional unit normals and optional colours, one per
/// point.
///
/// Like [`TriMesh`], a `PointCloud` is valid by construction and cheap to clone (the arrays are
/// reference-counted): it has at least one point and at most `u32::MAX` (so that indices fit the
/// spatial layer's `u32`), every coordinate is finite, every present attribute has one entry per
/// point, every normal is a unit vector and every colour component is finite.
///
/// **Normals are normalised on construction.** Any finite, non-zero normal is accepted and
/// divided by its length (one already unit to within 4ε is kept bit for bit, so that files
/// round-trip exactly); a zero, NaN or infinite one is an error naming the point
/// ([`MeshError::InvalidNormal`]). The direction is what every consumer (point-to-plane ICP, the
/// point winding number, Poisson reconstruction) reads, and files carry normals that are unit
/// only to `f32` precision or are deliberately area-weighted (as some exporters write them);
/// rejecting those, or keeping their lengths, would make the "unit normals" promise either
/// unusable or untrue. Whether normals point *outwards* is the caller's knowledge: nothing here
/// can check it.
///
/// Colours are linear RGBA in `[0, 1]` as read from files (integer channels are scaled by
/// their type's maximum); only finiteness is checked, and writers clamp to `[0, 1]`.
///
/// The [`KdTree`] over the positions is built once on first use ([`PointCloud::kd_tree`]) and
/// shared by clones and by clouds that only changed their attributes.
///
/// ```
/// use meridian_mesh_core::nalgebra::{Point3, Vector3};
/// use meridian_mesh_core::point_cloud::PointCloud;
/// let cloud = PointCloud::new(vec![Point3::origin(), Point3::new(1.0, 0.0, 0.0)])?;
/// assert_eq!(cloud.len(), 2);
/// assert!(cloud.normals().is_none());
/// // Normals are normalised; a zero normal is an error that names the point.
/// let oriented = cloud.with_normals(vec![Vector3::new(0.0, 0.0, 2.0), Vector3::z()])?;
/// assert_eq!(oriented.normals().map(|n| n[0]), Some(Vector3::z()));
/// assert!(cloud.with_normals(vec![Vector3::z(), Vector3::zeros()]).is_err());
/// # Ok::<(), meridian_mesh_core::MeshError>(())
/// ```
#[derive(Clone, Debug)]
pub struct PointCloud {
    positions: Arc<Vec<Point3<f64>>>,
    normals: Option<Arc<Vec<Vector3<f64>>>>,
    colors: Option<Arc<Vec<[f32; 4]>>>,
    /// Built on first use; shared while the positions are unchanged.
    tree: Arc<OnceLock<KdTree>>,
}

impl PartialEq for PointCloud {
    fn eq(&self, other: &Self) -> bool {
        self.positions == other.positions
            && self.normals == other.normals
            && self.colors == other.colors
    }
}

impl PointCloud {
    /// A cloud of positions alone.
    ///
    /// # Errors
    /// [`MeshError::EmptyPointSet`] without points, [`MeshError::NonFinitePosition`] naming the
    /// first bad point, [`MeshError::TooManyVertices`] beyond `u32::MAX` points.
    pub fn new(positions: Vec<Point3<f64>>) -> Result<Self> {
        Self::with_attributes(positions, None, None)
    }

    /// A cloud with optional normals (normalised, see the type's docs) and colours.
    ///
    /// # Errors
    /// As [`PointCloud::new`], plus [`MeshError::LengthMismatch`] when an attribute does not
    /// have one entry per point, [`MeshError::InvalidNormal`] and [`MeshError::NonFiniteColor`]
    /// naming the first bad point.
    pub fn with_attributes(
        positions: Vec<Point3<f64>>,
        normals: Option<Vec<Vector3<f64>>>,
        colors: Option<Vec<[f32; 4]>>,
    ) -> Result<Self> {
        validate_positions(&positions)?;
        let n = positions.len();
        let normals = normals.map(|v| unit_normals(v, n)).transpose()?;
        let colors = colors.map(|c| checked_colors(c, n)).transpose()?;
        Ok(Self {
            positions: Arc::new(positions),
            normals: normals.map(Arc::new),
            colors: colors.map(Arc::new),
            tree: Arc::default(),
        })
    }

    /// The vertices of a mesh, with its per-vertex normals and colours when it has them
    /// (unreferenced vertices included, in the mesh's order).
    ///
    /// # Errors
    /// [`MeshError::InvalidNormal`] when a vertex normal of the mesh is zero or non-finite,
    /// [`MeshError::NonFiniteColor`] likewise for colours.
    pub fn from_mesh(mesh: &TriMesh) -> Result<Self> {
        let a = mesh.attributes();
        Self::with_attributes(mesh.positions().to_vec(), a.normals.clone(), a.colors.clone())
    }

    /// The same points with these normals (normalised, see the type's docs); colours and the
    /// cached kd-tree are kept.
    ///
    /// # Errors
    /// [`MeshError::LengthMismatch`], [`MeshError::InvalidNormal`].
    pub fn with_normals(&self, normals: Vec<Vector3<f64>>) -> Result<Self> {
        let normals = unit_normals(normals, self.len())?;
        Ok(Self { normals: Some(Arc::new(normals)), ..self.clone() })
    }

    /// The same points with normals estimated by PCA ([`estimate_normals`]); colours and the
    /// cached kd-tree are kept.
    ///
    /// ```
    /// use meridian_mesh_core::point_cloud::{NormalParams, PointCloud};
    /// let sphere = meridian_mesh_core::shapes::icosphere(3)?;
    /// let cloud = PointCloud::new(sphere.positions().to_vec())?
    ///     .with_estimated_normals(&NormalParams::default())?;
    /// // Outwards on a sphere: the default orientation points away from the centroid.
    /// let n = cloud.normals().expect("estimated");
    /// assert!(cloud.positions().iter().zip(n).all(|(p, n)| n.dot(&p.coords) > 0.99));
    /// # Ok::<(), meridian_mesh_core::MeshError>(())
    /// ```
    ///
    /// # Errors
    /// Those of [`estimate_normals`].
    pub fn with_estimated_normals(&self, params: &NormalParams) -> Result<Self> {
        let normals = estimate_normals(self, params)?;
        // Already unit: no second normalisation (which could change the last bit).
        Ok(Self { normals: Some(Arc::new(normals)), ..self.clone() })
    }

    /// The same points with these colours (linear RGBA); normals and the kd-tree are kept.
    ///
    /// # Errors
    /// [`MeshError::LengthMismatch`], [`MeshError::NonFiniteColor`].
    pub fn with_colors(&self, colors: Vec<[f32; 4]>) -> Result<Self> {
        let colors = checked_colors(colors, self.len())?;
        Ok(Self { colors: Some(Arc::new(colors)), ..self.clone() })
    }

    /// The same points without normals.
    pub fn without_normals(&self) -> Self {
        Self { normals: None, ..self.clone() }
    }

    /// The same points without colours.
    pub fn without_colors(&self) -> Self {
        Self { colors: None, ..self.clone() }
    }

    /// The same attributes on moved points (one per point, in the same order). Normals are kept
    /// as they are: use [`PointCloud::transformed`] for a rigid motion, which turns them too.
    ///
    /// # Errors
    /// [`MeshError::LengthMismatch`] when the count differs, [`MeshError::NonFinitePosition`].
    pub fn with_positions(&self, positions: Vec<Point3<f64>>) -> Result<Self> {
        if positions.len() != self.len() {
            return Err(MeshError::LengthMismatch {
                what: "positions",
                expected: self.len(),
                got: positions.len(),
            });
        }
        validate_positions(&positions)?;
        Ok(Self { positions: Arc::new(positions), tree: Arc::default(), ..self.clone() })
    }

    /// The cloud moved by a rigid motion: positions `x′ = T·x`, normals rotated.
    ///
    /// # Errors
    /// [`MeshError::NonFinitePosition`] when the motion is not finite or overflows.
    pub fn transformed(&self, motion: &Isometry3<f64>) -> Result<Self> {
        let positions = self.positions.iter().map(|p| motion * p).collect();
        let mut moved = self.with_positions(positions)?;
        if let Some(n) = &self.normals {
            let turned = n.iter().map(|v| motion.rotation * v).collect();
            moved.normals = Some(Arc::new(unit_normals(turned, self.len())?));
        }
        Ok(moved)
    }

    /// Positions.
    pub fn positions(&self) -> &[Point3<f64>] {
        &self.positions
    }

    /// Unit normals, one per point, when the cloud has them.
    pub fn normals(&self) -> Option<&[Vector3<f64>]> {
        self.normals.as_deref().map(Vec::as_slice)
    }

    /// Linear RGBA colours, one per point, when the cloud has them.
    pub fn colors(&self) -> Option<&[[f32; 4]]> {
        self.colors.as_deref().map(Vec::as_slice)
    }

    /// Number of points (at least one).
    pub fn len(&self) -> usize {
        self.positions.len()
    }

    /// Always false: construction rejects empty clouds.
    pub fn is_empty(&self) -> bool {
        self.positions.is_empty()
    }

    /// Axis-aligned bounding box of the positions.
    pub fn bounding_box(&self) -> BoundingBox {
        points_bounding_box(&self.positions)
    }

    /// Mean of the positions (summed in a fixed order: the same bits for any thread count).
    pub fn centroid(&self) -> Point3<f64> {
        points_centroid(&self.positions)
    }

    /// The kd-tree over the positions (input indices), built on first use and shared by clones
    /// and by clouds that changed only their attributes.
    ///
    /// # Errors
    /// None in practice: the checks of construction are those of [`KdTree::new`], whose errors
    /// are passed on.
    pub fn kd_tree(&self) -> Result<&KdTree> {
        if let Some(tree) = self.tree.get() {
            return Ok(tree);
        }
        let tree = KdTree::new(&self.positions)?;
        // Two threads may race to build it; both trees are identical and one is kept.
        Ok(self.tree.get_or_init(|| tree))
    }
}

fn validate_positions(positions: &[Point3<f64>]) -> Result<()> {
    if positions.is_empty() {
        return Err(MeshError::EmptyPointSet);
    }
    if positions.len() > u32::MAX as usize {
        return Err(MeshError::TooManyVertices { n: positions.len() });
    }
    if let Some(vertex) = positions.iter().position(|p| !p.coords.iter().all(|c| c.is_finite())) {
        return Err(MeshError::NonFinitePosition { vertex });
    }
    crate::geometry::range::check_positions(positions)
}

/// Normals whose length is within this of 1 count as unit and are kept bit for bit.
const UNIT_TOLERANCE: f64 = 4.0 * f64::EPSILON;

/// Checks the length and normalises every normal; zero or non-finite ones are errors.
fn unit_normals(mut normals: Vec<Vector3<f64>>, n: usize) -> Result<Vec<Vector3<f64>>> {
    if normals.len() != n {
        return Err(MeshError::LengthMismatch { what: "normals", expected: n, got: normals.len() });
    }
    for (index, v) in normals.iter_mut().enumerate() {
        if !v.iter().all(|c| c.is_finite()) {
            return Err(MeshError::InvalidNormal { index });
        }
        // Already unit to rounding: kept as is, so that a write/read round trip gives back the
        // same bits (dividing by a length of 1 ± ε would move the last bit).
        if (v.norm() - 1.0).abs() <= UNIT_TOLERANCE {
            continue;
        }
        // Scaled by the largest component first, so that neither tiny (1e-300) nor huge
        // (1e300) vectors under- or overflow the length.
        // Finite components: `amax` is finite and only zero for the zero vector.
        let m = v.amax();
        if m == 0.0 {
            return Err(MeshError::InvalidNormal { index });
        }
        let u = *v / m;
        *v = u / u.norm();
    }
    Ok(normals)
}

fn checked_colors(colors: Vec<[f32; 4]>, n: usize) -> Result<Vec<[f32; 4]>> {
    if colors.len() != n {
        return Err(MeshError::LengthMismatch { what: "colors", expected: n, got: colors.len() });
    }
    match colors.iter().position(|c| !c.iter().all(|x| x.is_finite())) {
        Some(index) => Err(MeshError::NonFiniteColor { index }),
        None => Ok(colors),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pts() -> Vec<Point3<f64>> {
        vec![Point3::new(0.0, 0.0, 0.0), Point3::new(1.0, 0.0, 0.0), Point3::new(0.0, 1.0, 0.0)]
    }

    #[test]
    fn rejects_bad_input_naming_the_point() {
        assert!(matches!(PointCloud::new(vec![]), Err(MeshError::EmptyPointSet)));
        let mut p = pts();
        p[2].z = f64::INFINITY;
        assert!(matches!(PointCloud::new(p), Err(MeshError::NonFinitePosition { vertex: 2 })));
        let c = PointCloud::new(pts()).unwrap();
        assert!(matches!(
            c.with_normals(vec![Vector3::z(); 2]),
            Err(MeshError::LengthMismatch { what: "normals", expected: 3, got: 2 })
        ));
        for bad in
            [Vector3::zeros(), Vector3::new(f64::NAN, 0.0, 1.0), Vector3::x() * f64::INFINITY]
        {
            assert!(matches!(
                c.with_normals(vec![Vector3::z(), bad, Vector3::z()]),
                Err(MeshError::InvalidNormal { index: 1 })
            ));
        }
        assert!(matches!(
            c.with_colors(vec![[0.0; 4], [0.0; 4], [0.0, f32::NAN, 0.0, 1.0]]),
            Err(MeshError::NonFiniteColor { index: 2 })
        ));
        assert!(matches!(
            c.with_colors(vec![[0.0; 4]]),
            Err(MeshError::LengthMismatch { what: "colors", .. })
        ));
        assert!(c.with_positions(pts()[..2].to_vec()).is_err());
    }

    #[test]
    fn normals_are_normalised_and_attributes_kept() {
        let c = PointCloud::with_attributes(
            pts(),
            Some(vec![Vector3::new(0.0, 3.0, 4.0), Vector3::z() * 1e-300, -Vector3::x() * 1e300]),
            Some(vec![[0.5, 0.25, 1.0, 1.0]; 3]),
        )
        .unwrap();
        let n = c.normals().unwrap();
        assert_eq!(n[0], Vector3::new(0.0, 0.6, 0.8));
        assert_eq!(n[1], Vector3::z());
        assert!(n.iter().all(|v| (v.norm() - 1.0).abs() <= 2.0 * f64::EPSILON));
        let plain = c.without_normals();
        assert!(plain.normals().is_none() && plain.colors().is_some());
        assert!(c.without_colors().colors().is_none());
        assert_eq!(c.len(), 3);
        assert_eq!(c.bounding_box().max, Point3::new(1.0, 1.0, 0.0));
        assert!((c.centroid() - Point3::new(1.0 / 3.0, 1.0 / 3.0, 0.0)).norm() < 1e-15);
    }

    #[test]
    fn tree_is_shared_until_the_points_move() {
        let c = PointCloud::new(pts()).unwrap();
        let t = c.kd_tree().unwrap() as *const KdTree;
        let coloured = c.with_colors(vec![[1.0; 4]; 3]).unwrap();
        assert_eq!(t, coloured.kd_tree().unwrap() as *const KdTree);
        let moved = c.with_positions(pts().iter().map(|p| p * 2.0).collect()).unwrap();
        assert_ne!(t, moved.kd_tree().unwrap() as *const KdTree);
        assert_eq!(
            moved
                .kd_tree()
                .unwrap()
                .nearest(&Point3::new(2.0, 0.1, 0.0), None)
                .unwrap()
                .unwrap()
                .index,
            1
        );
    }

    #[test]
    fn rigid_motion_turns_normals() {
        let c = PointCloud::new(pts()).unwrap().with_normals(vec![Vector3::x(); 3]).unwrap();
        let quarter =
            Isometry3::new(Vector3::new(0.0, 0.0, 5.0), Vector3::z() * std::f64::consts::FRAC_PI_2);
        let m = c.transformed(&quarter).unwrap();
        assert!((m.positions()[1] - Point3::new(0.0, 1.0, 5.0)).norm() < 1e-15);
        assert!((m.normals().unwrap()[0] - Vector3::y()).norm() < 1e-15);
    }

    #[test]
    fn from_mesh_keeps_vertex_attributes() {
        let mesh = crate::shapes::icosphere(1).unwrap();
        let c = PointCloud::from_mesh(&mesh).unwrap();
        assert_eq!(c.positions(), mesh.positions());
        assert!(c.normals().is_none());
    }
}
