//! What a remeshing operation did: faces before and after, triangle angles, distances to the
//! input.

use meridian_fairing::quality::{surface_distances, triangle_quality};
use meridian_mesh_core::TriMesh;
use meridian_mesh_core::geometry::corner_angles;

use crate::error::Result;

/// Quality of a remeshed surface against its input.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QualityReport {
    /// Faces of the input.
    pub faces_before: usize,
    /// Faces of the output.
    pub faces_after: usize,
    /// Smallest corner angle of the output, in degrees.
    pub min_angle: f64,
    /// Share (0–1) of the output's triangles with an angle under 10°.
    pub share_below_10: f64,
    /// Smallest corner angle of the input, in degrees.
    pub min_angle_before: f64,
    /// Share (0–1) of the input's triangles with an angle under 10°.
    pub share_below_10_before: f64,
    /// Symmetric Hausdorff distance between output and input, vertex-sampled both ways through
    /// the BVH's closest points (a lower bound, tight for meshes of similar density).
    pub hausdorff: f64,
    /// Mean distance from the output's vertices to the input surface.
    pub mean_distance: f64,
    /// RMS distance from the output's vertices to the input surface.
    pub rms_distance: f64,
    /// Output triangles with zero area.
    pub degenerate: usize,
}

impl QualityReport {
    /// Measures `output` against `input`.
    ///
    /// ```
    /// let s = meridian_mesh_core::shapes::icosphere(2)?;
    /// let r = meridian_remeshing::report::QualityReport::measure(&s, &s)?;
    /// assert_eq!((r.faces_before, r.faces_after, r.hausdorff), (320, 320, 0.0));
    /// assert!(r.min_angle > 50.0 && r.share_below_10 == 0.0);
    /// # Ok::<(), meridian_remeshing::RemeshError>(())
    /// ```
    ///
    /// # Errors
    /// Those of the closest-point queries (none for valid meshes).
    pub fn measure(input: &TriMesh, output: &TriMesh) -> Result<Self> {
        let d = surface_distances(output, input)?;
        let q = triangle_quality(output);
        Ok(Self {
            faces_before: input.n_faces(),
            faces_after: output.n_faces(),
            min_angle: q.min_angle,
            share_below_10: share_below(output, 10.0),
            min_angle_before: triangle_quality(input).min_angle,
            share_below_10_before: share_below(input, 10.0),
            hausdorff: d.hausdorff,
            mean_distance: d.mean,
            rms_distance: d.rms,
            degenerate: q.degenerate,
        })
    }
}

/// Share of the triangles of `mesh` with a corner angle under `degrees`.
pub fn share_below(mesh: &TriMesh, degrees: f64) -> f64 {
    let t = degrees.to_radians();
    let bad = corner_angles(mesh).iter().filter(|a| a.iter().any(|&x| x < t)).count();
    bad as f64 / mesh.n_faces().max(1) as f64
}
