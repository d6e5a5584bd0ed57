//! Per-face distortion of a map from the surface to the plane, and its area-weighted summary.
//!
//! The map's Jacobian `J` on each face (surface triangle to UV triangle, 2 × 2 in a local frame)
//! has singular values `σ₁ ≥ σ₂`. The UVs are first scaled by `√(A_surface / A_uv)` so that a map
//! that is isometric up to a global scale has no distortion.

use meridian_mesh_core::TriMesh;
use rayon::prelude::*;

use crate::error::{ParameterizationError, Result};

/// Distortion of one face (after the global scale normalisation).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FaceDistortion {
    /// Conformal (angle) error `σ₁/σ₂ − 1`: zero for a similarity.
    pub angle: f64,
    /// Area distortion `|ln(σ₁σ₂)|`: zero when the face keeps its (normalised) area.
    pub area: f64,
    /// Sander et al.'s (2001) L² stretch of the inverse map `√((1/σ₁² + 1/σ₂²)/2)`: one for an
    /// isometry.
    pub stretch_l2: f64,
    /// Sander's L∞ stretch `1/σ₂`.
    pub stretch_linf: f64,
    /// The UV triangle has non-positive signed area (flipped or collapsed).
    pub flipped: bool,
}

/// Area-weighted summary over all faces.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DistortionSummary {
    /// Faces.
    pub n_faces: usize,
    /// Faces with non-positive UV area.
    pub flipped: usize,
    /// Area-weighted mean of [`FaceDistortion::angle`].
    pub angle_mean: f64,
    /// Largest [`FaceDistortion::angle`] (over unflipped faces).
    pub angle_max: f64,
    /// Area-weighted mean of [`FaceDistortion::area`].
    pub area_mean: f64,
    /// Largest [`FaceDistortion::area`] (over unflipped faces).
    pub area_max: f64,
    /// Sander's global L² stretch `√(Σ A·s² / Σ A)`; one for an isometry.
    pub stretch_l2: f64,
    /// Largest L∞ stretch (over unflipped faces).
    pub stretch_linf: f64,
}

impl std::fmt::Display for DistortionSummary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(f, "faces           {}", self.n_faces)?;
        writeln!(f, "flipped         {}", self.flipped)?;
        writeln!(f, "angle  mean/max {:.6e} / {:.6e}", self.angle_mean, self.angle_max)?;
        writeln!(f, "area   mean/max {:.6e} / {:.6e}", self.area_mean, self.area_max)?;
        write!(f, "stretch L2/Linf {:.6} / {:.6}", self.stretch_l2, self.stretch_linf)
    }
}

/// Signed area of UV triangle `f`.
fn uv_area(uv: &[[f64; 2]], t: [u32; 3]) -> f64 {
    let (a, b, c) = (uv[t[0] as usize], uv[t[1] as usize], uv[t[2] as usize]);
    0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]))
}

/// Per-face distortion of `uv` (one per vertex).
///
/// # Errors
/// [`ParameterizationError::InvalidParameter`] when `uv` has the wrong length or non-finite
/// entries; [`ParameterizationError::Empty`] without faces; [`ParameterizationError::ZeroArea`]
/// with zero total surface or UV area.
pub fn face_distortion(mesh: &TriMesh, uv: &[[f64; 2]]) -> Result<Vec<FaceDistortion>> {
    if uv.len() != mesh.n_vertices() {
        return Err(ParameterizationError::InvalidParameter {
            name: "uv",
            reason: format!("{} UVs for {} vertices", uv.len(), mesh.n_vertices()),
        });
    }
    if let Some(v) = uv.iter().position(|q| !q.iter().all(|x| x.is_finite())) {
        return Err(ParameterizationError::InvalidParameter {
            name: "uv",
            reason: format!(
                "the UV of vertex {v} is not finite (the map is degenerate: check for \
                 zero-area faces)"
            ),
        });
    }
    if mesh.n_faces() == 0 {
        return Err(ParameterizationError::Empty);
    }
    let a3 = meridian_mesh_core::geometry::total_area(mesh);
    if a3.is_nan() || a3 <= 0.0 {
        return Err(ParameterizationError::ZeroArea("the mesh"));
    }
    let auv: f64 = mesh.faces().iter().map(|&t| uv_area(uv, t).abs()).sum();
    if auv.is_nan() || auv <= 0.0 {
        return Err(ParameterizationError::ZeroArea("the UV map"));
    }
    let s = (a3 / auv).sqrt();
    let p = mesh.positions();
    Ok(mesh
        .faces()
        .par_iter()
        .map(|&t| {
            let (p0, p1, p2) = (p[t[0] as usize], p[t[1] as usize], p[t[2] as usize]);
            let (e1, e2) = (p1 - p0, p2 - p0);
            // Local orthonormal frame: x along e1.
            let l1 = e1.norm();
            let x2 = e1.dot(&e2) / l1;
            let y2 = e1.cross(&e2).norm() / l1;
            let (q0, q1, q2) = (uv[t[0] as usize], uv[t[1] as usize], uv[t[2] as usize]);
            let d1 = [s * (q1[0] - q0[0]), s * (q1[1] - q0[1])];
            let d2 = [s * (q2[0] - q0[0]), s * (q2[1] - q0[1])];
            // J maps (l1, 0) → d1 and (x2, y2) → d2.
            let j00 = d1[0] / l1;
            let j10 = d1[1] / l1;
            let j01 = (d2[0] - j00 * x2) / y2;
            let j11 = (d2[1] - j10 * x2) / y2;
            // Closed-form 2 × 2 singular values: J = conformal part (q) + anti-conformal (r).
            let q = (0.5 * (j00 + j11)).hypot(0.5 * (j10 - j01));
            let r = (0.5 * (j00 - j11)).hypot(0.5 * (j10 + j01));
            let (s1, s2) = (q + r, q - r);
            if s2.is_nan() || s2 <= 0.0 || !s1.is_finite() {
                return FaceDistortion {
                    angle: f64::INFINITY,
                    area: f64::INFINITY,
                    stretch_l2: f64::INFINITY,
                    stretch_linf: f64::INFINITY,
                    flipped: true,
                };
            }
            FaceDistortion {
                angle: 2.0 * r / s2,
                area: (s1 * s2).ln().abs(),
                stretch_l2: ((1.0 / (s1 * s1) + 1.0 / (s2 * s2)) / 2.0).sqrt(),
                stretch_linf: 1.0 / s2,
                flipped: false,
            }
        })
        .collect())
}

/// Area-weighted summary of [`face_distortion`] (means over unflipped faces; flipped ones are
/// counted).
///
/// # Errors
/// As [`face_distortion`].
pub fn summarize(mesh: &TriMesh, uv: &[[f64; 2]]) -> Result<DistortionSummary> {
    let per = face_distortion(mesh, uv)?;
    let areas = meridian_mesh_core::geometry::face_areas(mesh);
    let mut s = DistortionSummary { n_faces: per.len(), ..Default::default() };
    let (mut wsum, mut st) = (0.0, 0.0);
    for (d, &a) in per.iter().zip(&areas) {
        if d.flipped {
            s.flipped += 1;
            continue;
        }
        wsum += a;
        s.angle_mean += a * d.angle;
        s.area_mean += a * d.area;
        st += a * d.stretch_l2 * d.stretch_l2;
        s.angle_max = s.angle_max.max(d.angle);
        s.area_max = s.area_max.max(d.area);
        s.stretch_linf = s.stretch_linf.max(d.stretch_linf);
    }
    if wsum > 0.0 {
        s.angle_mean /= wsum;
        s.area_mean /= wsum;
        s.stretch_l2 = (st / wsum).sqrt();
    }
    Ok(s)
}
