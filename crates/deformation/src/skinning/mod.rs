//! Skeleton skinning: a skeleton of bones ([`Skeleton`], libigl's `.tgf`), the mesh vertices
//! each bone holds ([`bone_conditions`]) or the region handle it drives through biharmonic
//! coordinates ([`bone_regions`]), bounded biharmonic weights
//! ([`bounded_biharmonic_weights`], libigl's `bbw`), and the posed mesh from per-bone
//! transforms by linear blend or dual quaternion skinning ([`linear_blend_skinning`],
//! [`dual_quaternion_skinning`]).
//!
//! ```
//! use meridian_deformation::skinning::*;
//! use meridian_mesh_core::nalgebra::{Point3, UnitQuaternion, Vector3};
//! // A strip with a two-bone skeleton along its middle line; bend the second bone up.
//! let strip = meridian_mesh_core::shapes::grid(8, 2)?;
//! let skeleton = Skeleton::new(
//!     vec![Point3::new(0.0, 0.5, 0.0), Point3::new(0.5, 0.5, 0.0), Point3::new(1.0, 0.5, 0.0)],
//!     vec![[0, 1], [1, 2]],
//! )?;
//! let c = bone_conditions(&strip, &skeleton, LIBIGL_BONE_TOLERANCE)?;
//! let mut w = bounded_biharmonic_weights(&strip, &c.vertices, c.values.as_ref(), &BbwParams::default())?
//!     .weights;
//! normalize_rows(w.as_mut());
//! let turn = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), -0.5);
//! let pose = [BoneTransform::identity(), BoneTransform::rotation_about(&turn, &skeleton.joints()[1])];
//! let posed = dual_quaternion_skinning(strip.positions(), w.as_ref(), &pose)?;
//! // The tip of the second bone turned with it.
//! let tip = c.vertices.iter().copied().find(|&v| strip.positions()[v as usize].x == 1.0).unwrap();
//! assert!((posed[tip as usize].z - 0.5 * 0.5f64.sin()).abs() < 1e-9);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod active_set;
mod bbw;
mod blend;
mod conditions;
mod pose;
mod skeleton;
#[cfg(test)]
mod tests;

pub use active_set::{ActiveSetParams, ActiveSetStatus};
pub use bbw::{BbwParams, BbwWeights, bounded_biharmonic_weights, normalize_rows};
pub use blend::{PARTITION_TOLERANCE, dual_quaternion_skinning, linear_blend_skinning};
pub use conditions::{
    BoneConditions, LIBIGL_BONE_TOLERANCE, REGION_MIN_VERTICES, REGION_SLACK, bone_conditions,
    bone_regions,
};
pub use pose::{BoneTransform, RIGID_TOLERANCE, parse_pose};
pub use skeleton::Skeleton;
