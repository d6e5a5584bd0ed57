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
        return Err(DeformError::InvalidParameter { name: "tolerance", reason: format!(
            "the bone tolerance must be a non-negative distance, got {tolerance}"
        ) });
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

/// Distance from `p` to the segment `[a, b]` (`a ≠ b`).
fn segment_distance(p: &Point3<f64>, [a, b]: &[Point3<f64>; 2]) -> f64 {
    let ab = b - a;
    let t = ((p - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0);
    (p - (a + ab * t)).norm()
}
