//! What a remeshing operation did: faces before and after, triangle angles, distances to the
//! input.

use meridian_fairing::quality::triangle_quality;
use meridian_mesh_core::TriMesh;
use meridian_mesh_core::geometry::corner_angles;
use meridian_mesh_core::nalgebra::Point3;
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
    /// vertex and face centroid through the BVH's closest points (a lower bound, tight for
    /// meshes of similar density).
    pub hausdorff: f64,
    /// Symmetric mean distance: the average of the two one-sided means over those samples.
    /// Vertices alone would not do: remeshing projects every output vertex onto the input, so
    /// their distance is zero while the faces between them cut chords through the surface.
    pub mean_distance: f64,
    /// Symmetric RMS distance over the same samples.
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
    /// assert_eq!((r.faces_before, r.faces_after), (320, 320));
    /// assert!(r.hausdorff < 1e-12); // the same surface, up to rounding
    /// assert!(r.min_angle > 50.0 && r.share_below_10 == 0.0);
    /// # Ok::<(), meridian_remeshing::RemeshError>(())
    /// ```
    ///
    /// # Errors
    /// Those of the closest-point queries (none for valid meshes).
    pub fn measure(input: &TriMesh, output: &TriMesh) -> Result<Self> {
        let (to_in, to_out) = (one_sided(output, input)?, one_sided(input, output)?);
        let mean = |d: &[f64], f: fn(f64) -> f64| {
            d.iter().map(|&x| f(x)).sum::<f64>() / d.len().max(1) as f64
        };
        let max = |d: &[f64]| d.iter().copied().fold(0.0, f64::max);
        let q = triangle_quality(output);
        Ok(Self {
            faces_before: input.n_faces(),
            faces_after: output.n_faces(),
            min_angle: q.min_angle,
            share_below_10: share_below(output, 10.0),
            min_angle_before: triangle_quality(input).min_angle,
            share_below_10_before: share_below(input, 10.0),
            hausdorff: max(&to_in).max(max(&to_out)),
            mean_distance: 0.5 * (mean(&to_in, |x| x) + mean(&to_out, |x| x)),
            rms_distance: (0.5 * (mean(&to_in, |x| x * x) + mean(&to_out, |x| x * x))).sqrt(),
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

/// Distances from the referenced vertices and the face centroids of `from` to the surface of
/// `to`, in vertex-then-face order (so sums over them are deterministic).
fn one_sided(from: &TriMesh, to: &TriMesh) -> Result<Vec<f64>> {
    let p = from.positions();
    let mut used = vec![false; p.len()];
    for f in from.faces() {
        for &v in f {
            used[v as usize] = true;
        }
    }
    let samples: Vec<Point3<f64>> = (0..p.len())
        .filter(|&v| used[v])
        .map(|v| p[v])
        .chain(from.faces().iter().map(|&[a, b, c]| {
            Point3::from((p[a as usize].coords + p[b as usize].coords + p[c as usize].coords) / 3.0)
        }))
        .collect();
    Ok(MeshBvh::new(to)
        .closest_points(&samples, None)?
        .iter()
        .flatten() // no limit: every query has a closest point
        .map(|c| c.distance_squared.sqrt())
        .collect())
}
