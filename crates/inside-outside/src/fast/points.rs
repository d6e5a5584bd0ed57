//! Oriented point clouds with per-point areas: the input of the point-cloud fast winding number.

use std::sync::Arc;

use meridian_mesh_core::MeshError;
use meridian_mesh_core::point_cloud::areas::DEFAULT_NEIGHBOURS;
use meridian_mesh_core::point_cloud::{PointCloud, point_areas};
use nalgebra::{Point3, Vector3};

use crate::error::{InsideOutsideError, Result};

/// A [`PointCloud`] that has normals, with an area per point: the input of the point-cloud fast
/// winding number. Normals point outwards (nothing can check that) and are unit (the cloud
/// normalises them).
///
/// ```
/// use meridian_inside_outside::OrientedPoints;
/// use nalgebra::{Point3, Vector3};
/// let p = vec![Point3::new(1.0, 0.0, 0.0), Point3::new(-1.0, 0.0, 0.0)];
/// let n = vec![Vector3::new(2.0, 0.0, 0.0), Vector3::new(-1.0, 0.0, 0.0)];
/// let cloud = OrientedPoints::new(p, Some(n), Some(vec![0.5, 0.5]))?;
/// assert_eq!(cloud.normals()[0], Vector3::new(1.0, 0.0, 0.0));
/// // Without normals: a typed error that says to estimate them.
/// let none = OrientedPoints::new(vec![Point3::origin()], None, None);
/// assert!(matches!(none, Err(meridian_inside_outside::InsideOutsideError::MissingNormals)));
/// # Ok::<(), meridian_inside_outside::InsideOutsideError>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct OrientedPoints {
    cloud: PointCloud,
    areas: Arc<Vec<f64>>,
}

impl OrientedPoints {
    /// Checks and normalises the input ([`PointCloud::with_attributes`]); `areas: None`
    /// estimates them with mesh-core's [`point_areas`] over the
    /// [`DEFAULT_NEIGHBOURS`] nearest neighbours.
    ///
    /// # Errors
    /// [`InsideOutsideError::Empty`] without points, [`InsideOutsideError::MissingNormals`] without
    /// normals, [`InsideOutsideError::LengthMismatch`], [`InsideOutsideError::NonFinitePoint`],
    /// [`InsideOutsideError::InvalidNormal`] (zero or non-finite), [`InsideOutsideError::InvalidArea`]
    /// (negative or non-finite).
    pub fn new(
        positions: Vec<Point3<f64>>,
        normals: Option<Vec<Vector3<f64>>>,
        areas: Option<Vec<f64>>,
    ) -> Result<Self> {
        if positions.is_empty() {
            return Err(InsideOutsideError::Empty { what: "the point cloud has no points" });
        }
        let normals = normals.ok_or(InsideOutsideError::MissingNormals)?;
        let cloud =
            PointCloud::with_attributes(positions, Some(normals), None).map_err(cloud_error)?;
        Self::from_cloud(cloud, areas)
    }

    /// An oriented cloud from a [`PointCloud`] with normals; `areas: None` estimates them as
    /// [`OrientedPoints::new`] does.
    ///
    /// # Errors
    /// [`InsideOutsideError::MissingNormals`] when the cloud has no normals,
    /// [`InsideOutsideError::LengthMismatch`] and [`InsideOutsideError::InvalidArea`] for the areas.
    pub fn from_cloud(cloud: PointCloud, areas: Option<Vec<f64>>) -> Result<Self> {
        if cloud.normals().is_none() {
            return Err(InsideOutsideError::MissingNormals);
        }
        let areas = match areas {
            Some(a) => {
                if a.len() != cloud.len() {
                    return Err(InsideOutsideError::LengthMismatch {
                        what: "areas",
                        expected: cloud.len(),
                        got: a.len(),
                    });
                }
                if let Some(index) = a.iter().position(|x| !(x.is_finite() && *x >= 0.0)) {
                    return Err(InsideOutsideError::InvalidArea { index });
                }
                a
            }
            None => point_areas(&cloud, DEFAULT_NEIGHBOURS).map_err(cloud_error)?,
        };
        Ok(Self { cloud, areas: Arc::new(areas) })
    }

    /// The point cloud (positions, normals, and colours if it had them).
    pub fn cloud(&self) -> &PointCloud {
        &self.cloud
    }

    /// Point positions.
    pub fn positions(&self) -> &[Point3<f64>] {
        self.cloud.positions()
    }

    /// Unit outward normals.
    pub fn normals(&self) -> &[Vector3<f64>] {
        // Construction guarantees normals; the empty slice is never returned.
        self.cloud.normals().unwrap_or_default()
    }

    /// Per-point areas.
    pub fn areas(&self) -> &[f64] {
        &self.areas
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.cloud.len()
    }

    /// Always false: construction rejects empty clouds.
    pub fn is_empty(&self) -> bool {
        self.cloud.is_empty()
    }
}

/// The point cloud's errors in this crate's words (the same conditions, the same names as
/// before the cloud moved to mesh-core).
fn cloud_error(e: MeshError) -> InsideOutsideError {
    match e {
        MeshError::EmptyPointSet => {
            InsideOutsideError::Empty { what: "the point cloud has no points" }
        }
        MeshError::NonFinitePosition { vertex } => {
            InsideOutsideError::NonFinitePoint { index: vertex }
        }
        MeshError::InvalidNormal { index } => InsideOutsideError::InvalidNormal { index },
        MeshError::LengthMismatch { what: "normals", expected, got } => {
            InsideOutsideError::LengthMismatch { what: "normals", expected, got }
        }
        MeshError::MissingNormals => InsideOutsideError::MissingNormals,
        other => InsideOutsideError::Mesh(other),
    }
}
