//! Bone transforms and pose files.
//!
//! A pose gives one transform per bone, mapping rest positions to posed ones: `p ↦ A p + t`
//! (absolute, in the mesh's frame, as libigl's `lbs_matrix` and `dqs` take them). A pose file
//! has one row per bone, in bone order, either 16 numbers (a 4×4 matrix, row-major, last row
//! `0 0 0 1`) or 7 numbers (a unit quaternion `w x y z` and a translation `x y z`); numbers are
//! separated by spaces, tabs or commas, empty lines and lines starting with `#` are skipped.

use meridian_mesh_core::io::escape;
use meridian_mesh_core::nalgebra::{
    Matrix3, Point3, Quaternion, Rotation3, Translation3, UnitDualQuaternion, UnitQuaternion,
    Vector3,
};

use crate::error::{DeformError, Result};

/// How far from orthonormal (largest entry of `AᵀA − I`) a rotation may be, and how far from one
/// the norm of a quaternion: pose files carry rounded numbers.
pub const RIGID_TOLERANCE: f64 = 1e-6;

/// One bone's transform `p ↦ linear · p + translation`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoneTransform {
    /// The linear part (a rotation for dual quaternion skinning; any matrix for linear blend
    /// skinning).
    pub linear: Matrix3<f64>,
    /// The translation.
    pub translation: Vector3<f64>,
}

impl Default for BoneTransform {
    fn default() -> Self {
        Self::identity()
    }
}

impl BoneTransform {
    /// The identity.
    pub fn identity() -> Self {
        Self { linear: Matrix3::identity(), translation: Vector3::zeros() }
    }

    /// A rotation followed by a translation.
    pub fn rigid(rotation: &UnitQuaternion<f64>, translation: Vector3<f64>) -> Self {
        Self { linear: *rotation.to_rotation_matrix().matrix(), translation }
    }

    /// The rotation by `rotation` about the point `pivot` (a joint).
    pub fn rotation_about(rotation: &UnitQuaternion<f64>, pivot: &Point3<f64>) -> Self {
        Self::rigid(rotation, pivot.coords - rotation * pivot.coords)
    }

    /// Applies the transform to a point.
    pub fn apply(&self, p: &Point3<f64>) -> Point3<f64> {
        Point3::from(self.linear * p.coords + self.translation)
    }

    /// The transform from one pose-file row: 16 numbers (4×4 row-major) or 7 (`w x y z` of a
    /// unit quaternion, then the translation).
    ///
    /// ```
    /// use meridian_deformation::skinning::BoneTransform;
    /// let t = BoneTransform::from_row(&[1.0, 0.0, 0.0, 0.0, 1.0, 2.0, 3.0]).unwrap();
    /// assert_eq!(t.translation.z, 3.0);
    /// assert!(BoneTransform::from_row(&[2.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]).is_err());
    /// ```
    ///
    /// # Errors
    /// A message saying what is wrong: another count, a non-finite number, a last matrix row
    /// other than `0 0 0 1`, a quaternion whose norm is not 1 (within [`RIGID_TOLERANCE`]).
    pub fn from_row(values: &[f64]) -> std::result::Result<Self, String> {
        if let Some(x) = values.iter().find(|x| !x.is_finite()) {
            return Err(format!("{x} is not a finite number"));
        }
        match values.len() {
            16 => {
                let last = &values[12..16];
                if last != [0.0, 0.0, 0.0, 1.0] {
                    return Err(format!(
                        "the last row of a 4x4 transform must be 0 0 0 1, got {last:?} \
                         (projective maps are not bone transforms)"
                    ));
                }
                let linear = Matrix3::from_fn(|i, j| values[4 * i + j]);
                let translation = Vector3::new(values[3], values[7], values[11]);
                Ok(Self { linear, translation })
            }
            7 => {
                let q = Quaternion::new(values[0], values[1], values[2], values[3]);
                if (q.norm() - 1.0).abs() > RIGID_TOLERANCE {
                    return Err(format!(
                        "the quaternion w x y z = {:?} has norm {}, not 1",
                        &values[..4],
                        q.norm()
                    ));
                }
                let t = Vector3::new(values[4], values[5], values[6]);
                Ok(Self::rigid(&UnitQuaternion::from_quaternion(q), t))
            }
            n => Err(format!(
                "expected 16 numbers (a 4x4 matrix, row-major) or 7 (quaternion w x y z and \
                 translation x y z), got {n}"
            )),
        }
    }

    /// The transform as a unit dual quaternion, for dual quaternion skinning.
    ///
    /// # Errors
    /// [`DeformError::NonRigidTransform`] naming `bone` when the linear part is not a rotation
    /// (not orthonormal within [`RIGID_TOLERANCE`], or a reflection).
    pub fn to_dual_quaternion(&self, bone: usize) -> Result<UnitDualQuaternion<f64>> {
        let a = self.linear;
        let off = (a.transpose() * a - Matrix3::identity()).abs().max();
        if !(off <= RIGID_TOLERANCE) {
            return Err(DeformError::NonRigidTransform {
                bone,
                reason: format!("AᵀA differs from the identity by {off:.1e}"),
            });
        }
        if !(a.determinant() > 0.0) {
            return Err(DeformError::NonRigidTransform {
                bone,
                reason: "it is a reflection (negative determinant)".into(),
            });
        }
        let r = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(a));
        Ok(UnitDualQuaternion::from_parts(Translation3::from(self.translation), r))
    }
}

/// Reads a pose file (see the module docs): one transform per row.
///
/// ```
/// let p = meridian_deformation::skinning::parse_pose("# bone 0\n1 0 0 0 0 0 0\n1,0,0,0, 0,0,1\n")?;
/// assert_eq!(p.len(), 2);
/// assert_eq!(p[1].translation.z, 1.0);
/// # Ok::<(), meridian_deformation::DeformError>(())
/// ```
///
/// # Errors
/// [`DeformError::PoseFile`] naming the line of a row [`BoneTransform::from_row`] refuses.
pub fn parse_pose(text: &str) -> Result<Vec<BoneTransform>> {
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let bad = |reason: String| DeformError::PoseFile { line: i + 1, reason: escape(&reason) };
        let values = line
            .split(|c: char| c.is_whitespace() || c == ',')
            .filter(|f| !f.is_empty())
            .map(|f| f.parse::<f64>().map_err(|_| bad(format!("`{f}` is not a number"))))
            .collect::<Result<Vec<f64>>>()?;
        out.push(BoneTransform::from_row(&values).map_err(bad)?);
    }
    Ok(out)
}
