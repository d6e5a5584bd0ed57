//! Oriented point clouds: positions, unit normals and per-point areas.

use nalgebra::{Point3, Vector3};

use crate::error::{InsideOutsideError, Result};
use crate::point_areas::{DEFAULT_NEIGHBOURS, point_areas};

/// An oriented point cloud with per-point areas, the input of the point-cloud fast winding
/// number. Normals point outwards; they are normalised on construction.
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
    positions: Vec<Point3<f64>>,
    normals: Vec<Vector3<f64>>,
    areas: Vec<f64>,
}

impl OrientedPoints {
    /// Checks and normalises the input; `areas: None` estimates them with [`point_areas`] over
    /// the nearest neighbours.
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
        let mut normals = normals.ok_or(InsideOutsideError::MissingNormals)?;
        check_len("normals", positions.len(), normals.len())?;
        if let Some(index) = positions.iter().position(|p| !p.iter().all(|x| x.is_finite())) {
            return Err(InsideOutsideError::NonFinitePoint { index });
        }
        for (index, n) in normals.iter_mut().enumerate() {
            let len = n.norm();
            if !(len.is_finite() && len > 0.0) {
                return Err(InsideOutsideError::InvalidNormal { index });
            }
            *n /= len;
        }
        let areas = match areas {
            Some(a) => {
                check_len("areas", positions.len(), a.len())?;
                if let Some(index) = a.iter().position(|x| !(x.is_finite() && *x >= 0.0)) {
                    return Err(InsideOutsideError::InvalidArea { index });
                }
                a
            }
            None => point_areas(&positions, &normals, DEFAULT_NEIGHBOURS)?,
        };
        Ok(Self { positions, normals, areas })
    }

    /// Point positions.
    pub fn positions(&self) -> &[Point3<f64>] {
        &self.positions
    }

    /// Unit outward normals.
    pub fn normals(&self) -> &[Vector3<f64>] {
        &self.normals
    }

    /// Per-point areas.
    pub fn areas(&self) -> &[f64] {
        &self.areas
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.positions.len()
    }

    /// Always false: construction rejects empty clouds.
    pub fn is_empty(&self) -> bool {
        self.positions.is_empty()
    }
}

fn check_len(name: &'static str, expected: usize, got: usize) -> Result<()> {
    if expected == got {
        Ok(())
    } else {
        Err(InsideOutsideError::LengthMismatch { name, expected, got })
    }
}
