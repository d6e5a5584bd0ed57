//! Exact distances to analytic reference surfaces (the clean shapes behind the noised tests).

use meridian_mesh_core::TriMesh;
use rayon::prelude::*;

use super::distance::{Distances, summarise};

/// A surface with a closed-form distance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum AnalyticSurface {
    /// Sphere of the given radius about the origin.
    Sphere {
        /// Radius.
        radius: f64,
    },
    /// Torus about the z axis, as [`meridian_mesh_core::shapes::torus`].
    Torus {
        /// Distance from the axis to the tube centre.
        major: f64,
        /// Tube radius.
        minor: f64,
    },
}

impl AnalyticSurface {
    /// Unsigned distance from `p` to the surface.
    pub fn distance(&self, p: &meridian_mesh_core::nalgebra::Point3<f64>) -> f64 {
        match *self {
            Self::Sphere { radius } => (p.coords.norm() - radius).abs(),
            Self::Torus { major, minor } => {
                let q = (p.x * p.x + p.y * p.y).sqrt() - major;
                ((q * q + p.z * p.z).sqrt() - minor).abs()
            }
        }
    }
}

/// Point-to-surface distances from the vertices of `mesh` to an analytic surface. The
/// `hausdorff` field is the one-sided maximum (the surface side would need surface samples).
///
/// ```
/// use meridian_fairing::quality::{analytic_distances, AnalyticSurface};
/// let s = meridian_mesh_core::shapes::icosphere(2)?;
/// let d = analytic_distances(&s, &AnalyticSurface::Sphere { radius: 1.0 });
/// assert!(d.max < 1e-15);
/// # Ok::<(), meridian_mesh_core::MeshError>(())
/// ```
pub fn analytic_distances(mesh: &TriMesh, surface: &AnalyticSurface) -> Distances {
    let d: Vec<f64> = mesh.positions().par_iter().map(|p| surface.distance(p)).collect();
    summarise(&d, 0.0)
}
