//! Skinning: posed positions from per-vertex bone weights and per-bone transforms.
//!
//! - Linear blend skinning (libigl's `lbs_matrix` times the stacked transforms):
//!   `p' = Σ_b w_b (A_b p + t_b)`. Fast and exact for any affine maps, but blending rotation
//!   matrices shrinks the mesh where weights mix bones that turn apart (the "candy wrapper" of a
//!   twisted forearm).
//! - Dual quaternion skinning (Kavan, Collins, Žára & O'Sullivan 2008; libigl's `dqs`): the
//!   bones' unit dual quaternions are blended with the same weights, each taken in the
//!   hemisphere of the vertex's heaviest bone (a quaternion and its negation are the same
//!   rotation; mixing hemispheres would blend the long way round), normalised, and applied: the
//!   blend of rigid motions is rigid, so volume is kept far better. Needs rigid transforms.
//!
//! Each row of the weights must sum to one (see [`normalize_rows`](super::normalize_rows)), or
//! to zero: such a vertex (in a component no bone reaches) stays at rest.

use faer::MatRef;
use meridian_mesh_core::nalgebra::{DualQuaternion, Point3, UnitDualQuaternion};
use rayon::prelude::*;

use super::BoneTransform;
use crate::error::{DeformError, Result};

/// How far from one a row of weights may sum.
pub const PARTITION_TOLERANCE: f64 = 1e-6;

/// Linear blend skinning of the rest positions `rest` with weights `weights` (`n × bones`) and
/// one transform per bone.
///
/// ```
/// use meridian_deformation::skinning::{linear_blend_skinning, BoneTransform};
/// use meridian_mesh_core::nalgebra::{Point3, Vector3};
/// let rest = [Point3::new(1.0, 0.0, 0.0)];
/// let w = faer::Mat::from_fn(1, 2, |_, _| 0.5);
/// let t = [BoneTransform::identity(), BoneTransform { translation: Vector3::x(), ..Default::default() }];
/// let p = linear_blend_skinning(&rest, w.as_ref(), &t)?;
/// assert_eq!(p[0], Point3::new(1.5, 0.0, 0.0));
/// # Ok::<(), meridian_deformation::DeformError>(())
/// ```
///
/// # Errors
/// [`DeformError::SizeMismatch`] when the weights are not `n × transforms`,
/// [`DeformError::InvalidParameter`] naming the first vertex whose weights are not finite or sum
/// neither to one nor to zero.
pub fn linear_blend_skinning(
    rest: &[Point3<f64>],
    weights: MatRef<'_, f64>,
    transforms: &[BoneTransform],
) -> Result<Vec<Point3<f64>>> {
    check_weights(rest.len(), weights, transforms.len())?;
    Ok((0..rest.len())
        .into_par_iter()
        .map(|v| {
            let p = &rest[v];
            if row_sum(weights, v) == 0.0 {
                return *p;
            }
            let mut out = Point3::origin();
            for (b, t) in transforms.iter().enumerate() {
                let w = weights[(v, b)];
                if w != 0.0 {
                    out.coords += t.apply(p).coords * w;
                }
            }
            out
        })
        .collect())
}

/// Dual quaternion skinning (see the module docs).
///
/// ```
/// use meridian_deformation::skinning::{dual_quaternion_skinning, BoneTransform};
/// use meridian_mesh_core::nalgebra::{Point3, UnitQuaternion, Vector3};
/// // Half-way between no turn and a half turn about z: a quarter turn, radius kept.
/// let rest = [Point3::new(1.0, 0.0, 0.0)];
/// let w = faer::Mat::from_fn(1, 2, |_, _| 0.5);
/// let half = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 3.0);
/// let t = [BoneTransform::identity(), BoneTransform::rigid(&half, Vector3::zeros())];
/// let p = dual_quaternion_skinning(&rest, w.as_ref(), &t)?;
/// assert!((p[0].coords.norm() - 1.0).abs() < 1e-12 && (p[0].y - 1.5f64.sin()).abs() < 1e-12);
/// # Ok::<(), meridian_deformation::DeformError>(())
/// ```
///
/// # Errors
/// As [`linear_blend_skinning`], and [`DeformError::NonRigidTransform`] naming the first bone
/// whose transform is not a rotation plus a translation.
pub fn dual_quaternion_skinning(
    rest: &[Point3<f64>],
    weights: MatRef<'_, f64>,
    transforms: &[BoneTransform],
) -> Result<Vec<Point3<f64>>> {
    check_weights(rest.len(), weights, transforms.len())?;
    let dq: Vec<UnitDualQuaternion<f64>> = transforms
        .iter()
        .enumerate()
        .map(|(b, t)| t.to_dual_quaternion(b))
        .collect::<Result<_>>()?;
    let out: Vec<Point3<f64>> = (0..rest.len())
        .into_par_iter()
        .map(|v| {
            let p = &rest[v];
            if row_sum(weights, v) == 0.0 {
                return *p;
            }
            // The heaviest bone's hemisphere (the first of equal weights, so the choice is
            // deterministic).
            let pivot = (0..dq.len())
                .fold(0, |best, b| if weights[(v, b)] > weights[(v, best)] { b } else { best });
            let reference = dq[pivot].as_ref().real;
            let mut blend = DualQuaternion::from_real_and_dual(
                meridian_mesh_core::nalgebra::Quaternion::new(0.0, 0.0, 0.0, 0.0),
                meridian_mesh_core::nalgebra::Quaternion::new(0.0, 0.0, 0.0, 0.0),
            );
            for (b, q) in dq.iter().enumerate() {
                let w = weights[(v, b)];
                if w == 0.0 {
                    continue;
                }
                let q = q.as_ref();
                let s = if q.real.dot(&reference) < 0.0 { -w } else { w };
                blend.real += q.real * s;
                blend.dual += q.dual * s;
            }
            if !(blend.real.norm() > 0.0) {
                // Opposite weights cancelled: nothing sensible to apply; keep the rest position
                // rather than dividing by zero (only reachable with negative weights).
                return *p;
            }
            UnitDualQuaternion::new_normalize(blend).transform_point(p)
        })
        .collect();
    Ok(out)
}

fn row_sum(w: MatRef<'_, f64>, v: usize) -> f64 {
    (0..w.ncols()).map(|b| w[(v, b)]).sum()
}

fn check_weights(n: usize, weights: MatRef<'_, f64>, bones: usize) -> Result<()> {
    if weights.nrows() != n {
        return Err(DeformError::SizeMismatch {
            what: "weight rows (one per vertex)",
            expected: n,
            got: weights.nrows(),
        });
    }
    if weights.ncols() != bones {
        return Err(DeformError::SizeMismatch {
            what: "weight columns (one per bone transform)",
            expected: bones,
            got: weights.ncols(),
        });
    }
    for v in 0..n {
        let s = row_sum(weights, v);
        if !s.is_finite() || (s != 0.0 && (s - 1.0).abs() > PARTITION_TOLERANCE) {
            return Err(DeformError::InvalidParameter { name: "weights", reason: format!(
                "the weights of vertex {v} sum to {s}, not 1: normalise each row \
                 (skinning::normalize_rows)"
            ) });
        }
    }
    Ok(())
}
