//! What a remeshing operation did: faces before and after, triangle angles, distances to the
//! input.

use meridian_fairing::quality::{sampled_distances, triangle_quality};
use meridian_mesh_core::TriMesh;
use meridian_mesh_core::geometry::corner_angles;
use meridian_mesh_core::spatial::MeshBvh;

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
    /// Symmetric Hausdorff distance between output and input, sampled both ways at every
    /// vertex and at `k²` points per face through the BVH's closest points (a lower bound,
    /// tight for meshes of similar density).
    pub hausdorff: f64,
    /// Symmetric mean distance: the average of the two one-sided, area-weighted means over
    /// the faces' sample points ([`sampled_distances`]). Vertices alone would not do:
    /// remeshing projects every output vertex onto the input, so their distance is zero while
    /// the faces between them cut chords through the surface.
    pub mean_distance: f64,
    /// Symmetric RMS distance over the same samples.
    pub rms_distance: f64,
    /// Output triangles with zero area.
    pub degenerate: usize,
}

impl QualityReport {
    /// Measures `output` against `input`, sampling each face at its centroid
    /// ([`QualityReport::measure_with`] with `k = 1`).
    ///
    /// ```
    /// let s = meridian_mesh_core::shapes::icosphere(2)?;
    /// let r = meridian_remeshing::report::QualityReport::measure(&s, &s)?;
    /// assert_eq!((r.faces_before, r.faces_after), (320, 320));
    /// assert!(r.hausdorff < 1e-12); // the same surface, up to rounding
    /// assert!(r.min_angle > 50.0 && r.share_below_10 == 0.0);
    /// # Ok::<(), meridian_remeshing::RemeshError>(())
    /// ```
    ///
    /// # Errors
    /// Those of the closest-point queries (none for valid meshes).
    pub fn measure(input: &TriMesh, output: &TriMesh) -> Result<Self> {
        Self::measure_with(input, output, 1)
    }

    /// Measures `output` against `input` with `k²` distance samples per face (the centroids of
    /// its regular `k`-subdivision; `k = 4` is what `cargo xtask validate` compares with the
    /// peers).
    ///
    /// # Errors
    /// Those of the closest-point queries (none for valid meshes).
    pub fn measure_with(input: &TriMesh, output: &TriMesh, k: usize) -> Result<Self> {
        let to_in = sampled_distances(output, &MeshBvh::new(input), k)?;
        let to_out = sampled_distances(input, &MeshBvh::new(output), k)?;
        let q = triangle_quality(output);
        Ok(Self {
            faces_before: input.n_faces(),
            faces_after: output.n_faces(),
            min_angle: q.min_angle,
            share_below_10: share_below(output, 10.0),
            min_angle_before: triangle_quality(input).min_angle,
            share_below_10_before: share_below(input, 10.0),
            hausdorff: to_in.max.max(to_out.max),
            mean_distance: 0.5 * (to_in.mean + to_out.mean),
            rms_distance: (0.5 * (to_in.rms.powi(2) + to_out.rms.powi(2))).sqrt(),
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
