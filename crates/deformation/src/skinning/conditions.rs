//! Which mesh vertices a bone holds: libigl's `boundary_conditions` for bone handles.

use faer::Mat;
use meridian_mesh_core::TriMesh;
use meridian_mesh_core::nalgebra::Point3;
use rayon::prelude::*;

use super::Skeleton;
use crate::error::{DeformError, Result};

/// libigl's distance tolerance for a vertex on a bone: its `boundary_conditions` compares the
/// squared distance with `FLOAT_EPS = 1e-7`, i.e. a distance of `√1e-7 ≈ 3.2e-4` (absolute,
/// in mesh units).
pub const LIBIGL_BONE_TOLERANCE: f64 = 3.162_277_660_168_379_5e-4;

/// The handle vertices of a skeleton and their values, one column per bone: the input of
/// [`bounded_biharmonic_weights`](super::bounded_biharmonic_weights).
#[derive(Clone, Debug)]
pub struct BoneConditions {
    /// Handle vertices, increasing.
    pub vertices: Vec<u32>,
    /// `|vertices| × n_bones`: 1 in the column of the vertex's bone; a vertex within the
    /// tolerance of several bones (at a joint) has `1/count` in each, as libigl shares it.
    pub values: Mat<f64>,
}

/// The vertices within `tolerance` of each bone segment (libigl's `boundary_conditions` with
/// bones only; use [`LIBIGL_BONE_TOLERANCE`] for libigl's rule). Bones must pass through mesh
/// vertices: for a tetrahedral mesh the skeleton is usually embedded in it; for a surface mesh,
/// either the mesh has vertices on the bones or the tolerance reaches the surface around them.
///
/// ```
/// use meridian_deformation::skinning::{bone_conditions, Skeleton, LIBIGL_BONE_TOLERANCE};
/// use meridian_mesh_core::nalgebra::Point3;
/// let grid = meridian_mesh_core::shapes::grid(4, 4)?; // vertices at multiples of 1/4
/// let s = Skeleton::new(
///     vec![Point3::new(0.0, 0.5, 0.0), Point3::new(0.5, 0.5, 0.0), Point3::new(1.0, 0.5, 0.0)],
///     vec![[0, 1], [1, 2]],
/// )?;
/// let c = bone_conditions(&grid, &s, LIBIGL_BONE_TOLERANCE)?;
/// assert_eq!(c.vertices.len(), 5);
/// assert_eq!(c.values[(2, 0)], 0.5); // the middle joint is shared
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
/// [`DeformError::InvalidParameter`] for a negative or non-finite tolerance,
/// [`DeformError::BoneOffMesh`] naming the first bone with no vertex within the tolerance.
pub fn bone_conditions(
    mesh: &TriMesh,
    skeleton: &Skeleton,
    tolerance: f64,
) -> Result<BoneConditions> {
    if !(tolerance >= 0.0 && tolerance.is_finite()) {
        return Err(DeformError::InvalidParameter {
            name: "tolerance",
            reason: format!("the bone tolerance must be a non-negative distance, got {tolerance}"),
        });
    }
    let segments: Vec<[Point3<f64>; 2]> =
        (0..skeleton.n_bones()).map(|b| skeleton.bone_segment(b)).collect();
    let near: Vec<Vec<u32>> = mesh
        .positions()
        .par_iter()
        .map(|p| {
            (0..segments.len() as u32)
                .filter(|&b| segment_distance(p, &segments[b as usize]) <= tolerance)
                .collect()
        })
        .collect();
    let mut held = vec![false; segments.len()];
    for list in &near {
        for &b in list {
            held[b as usize] = true;
        }
    }
    if let Some(bone) = held.iter().position(|h| !h) {
        let [from, to] = skeleton.bones()[bone];
        return Err(DeformError::BoneOffMesh { bone, from, to, tolerance });
    }
    let vertices: Vec<u32> =
        (0..near.len() as u32).filter(|&v| !near[v as usize].is_empty()).collect();
    let mut values = Mat::<f64>::zeros(vertices.len(), segments.len());
    for (r, &v) in vertices.iter().enumerate() {
        let list = &near[v as usize];
        for &b in list {
            values[(r, b as usize)] = 1.0 / list.len() as f64;
        }
    }
    Ok(BoneConditions { vertices, values })
}

/// Relative slack of [`bone_regions`]: a vertex joins its bone's region when it lies within
/// `1 + REGION_SLACK` times the region's reference distance.
pub const REGION_SLACK: f64 = 0.1;

/// The fewest vertices [`bone_regions`] gives a bone: a region handle's affine map
/// (`x, y, z, 1`) needs four affinely independent vertices on a curved surface.
pub const REGION_MIN_VERTICES: usize = 4;

/// The part of a bone (segment parameters) whose nearest vertices form its region: the middle
/// half, so that the outer quarters blend with the neighbouring bones, extended to the end at
/// a joint no other bone shares (a tip), which then moves with its bone.
const REGION_SPAN: [f64; 2] = [0.25, 0.75];

/// Region handles of a skeleton for [biharmonic coordinates](crate::biharmonic_coordinates),
/// one per bone, disjoint.
///
/// Each vertex belongs to its nearest bone (ties to the lower bone). Bone `b`'s candidates are
/// its vertices whose closest point on the bone lies in the middle half of the segment, or
/// beyond it up to an end that is a tip of the skeleton. Its region is the candidates within
/// `(1 + slack) · d_b` of the segment, with at least [`REGION_MIN_VERTICES`] of them (the
/// nearest). `d_b` is the smallest candidate distance that is not zero: vertices on the bone
/// itself are collinear, so the first ring around it sets the reach.
///
/// On a surface around a skeleton this gives the ring or tube of vertices closest to each
/// bone's middle, which then moves by the bone's affine map. The vertices around the joints
/// follow by the coordinates. Unlike [`bone_conditions`], the bones need not pass through mesh
/// vertices.
///
/// ```
/// use meridian_deformation::skinning::{bone_regions, Skeleton, REGION_SLACK};
/// use meridian_mesh_core::nalgebra::Point3;
/// let bar = meridian_mesh_core::shapes::cylinder(0.2, 2.0, 12, 20)?; // along z, |z| ≤ 1
/// let s = Skeleton::new(
///     vec![Point3::new(0.0, 0.0, -1.0), Point3::new(0.0, 0.0, 0.0), Point3::new(0.0, 0.0, 1.0)],
///     vec![[0, 1], [1, 2]],
/// )?;
/// let regions = bone_regions(&bar, &s, REGION_SLACK)?;
/// assert_eq!(regions.len(), 2);
/// assert!(regions.iter().all(|r| r.len() >= 4));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
/// [`DeformError::InvalidParameter`] for a negative or non-finite slack, or a bone with fewer
/// than [`REGION_MIN_VERTICES`] candidates.
pub fn bone_regions(mesh: &TriMesh, skeleton: &Skeleton, slack: f64) -> Result<Vec<Vec<u32>>> {
    if !(slack >= 0.0 && slack.is_finite()) {
        return Err(DeformError::InvalidParameter {
            name: "slack",
            reason: format!("the region slack must be a non-negative fraction, got {slack}"),
        });
    }
    let segments: Vec<[Point3<f64>; 2]> =
        (0..skeleton.n_bones()).map(|b| skeleton.bone_segment(b)).collect();
    let mut degree = vec![0usize; skeleton.joints().len()];
    for &[a, b] in skeleton.bones() {
        degree[a as usize] += 1;
        degree[b as usize] += 1;
    }
    let span: Vec<[f64; 2]> = skeleton
        .bones()
        .iter()
        .map(|&[a, b]| {
            let lo = if degree[a as usize] == 1 { f64::NEG_INFINITY } else { REGION_SPAN[0] };
            let hi = if degree[b as usize] == 1 { f64::INFINITY } else { REGION_SPAN[1] };
            [lo, hi]
        })
        .collect();
    // (nearest bone, distance, parameter along it) per vertex; `min_by` keeps the first of
    // equal distances.
    let nearest: Vec<(usize, f64, f64)> = mesh
        .positions()
        .par_iter()
        .map(|p| {
            (0..segments.len())
                .map(|b| {
                    let (d, t) = segment_distance_and_parameter(p, &segments[b]);
                    (b, d, t)
                })
                .min_by(|x, y| x.1.total_cmp(&y.1))
                .unwrap_or((0, f64::INFINITY, 0.0))
        })
        .collect();
    let mut by_bone: Vec<Vec<(f64, u32)>> = vec![Vec::new(); segments.len()];
    for (v, &(b, d, t)) in nearest.iter().enumerate() {
        if (span[b][0]..=span[b][1]).contains(&t) {
            by_bone[b].push((d, v as u32));
        }
    }
    by_bone
        .into_iter()
        .enumerate()
        .map(|(b, mut list)| {
            if list.len() < REGION_MIN_VERTICES {
                let [from, to] = skeleton.bones()[b];
                return Err(DeformError::InvalidParameter {
                    name: "skeleton",
                    reason: format!(
                        "bone {b} (joints {from}-{to}) is the nearest bone of {} vertices along \
                         its middle; a region handle needs at least {REGION_MIN_VERTICES}: move \
                         the bone inside the mesh or use bone weights (bbw, harmonic)",
                        list.len()
                    ),
                });
            }
            list.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
            let [a, c] = segments[b];
            let on_bone = 1e-9 * (c - a).norm();
            let d_ref = list.iter().map(|e| e.0).find(|&d| d > on_bone).unwrap_or(list[0].0);
            let reach = d_ref * (1.0 + slack);
            let mut region: Vec<u32> = list
                .iter()
                .enumerate()
                .take_while(|&(i, &(d, _))| i < REGION_MIN_VERTICES || d <= reach)
                .map(|(_, &(_, v))| v)
                .collect();
            region.sort_unstable();
            Ok(region)
        })
        .collect()
}

/// Distance from `p` to the segment `[a, b]` (`a ≠ b`), and the parameter of `p`'s projection
/// on the line (`0` at `a`, `1` at `b`, not clamped).
fn segment_distance_and_parameter(p: &Point3<f64>, [a, b]: &[Point3<f64>; 2]) -> (f64, f64) {
    let ab = b - a;
    let t = (p - a).dot(&ab) / ab.norm_squared();
    ((p - (a + ab * t.clamp(0.0, 1.0))).norm(), t)
}

/// Distance from `p` to the segment `[a, b]` (`a ≠ b`).
fn segment_distance(p: &Point3<f64>, segment: &[Point3<f64>; 2]) -> f64 {
    segment_distance_and_parameter(p, segment).0
}
