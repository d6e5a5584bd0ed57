//! # meridian-reconstruction
//!
//! Surfaces from point clouds: consistent orientation of normals ([`orient_mst`],
//! [`orient_towards`]), screened Poisson surface reconstruction (Kazhdan and Hoppe 2013) on an
//! adaptive octree ([`reconstruct`]) and trimming of low-density regions ([`trim()`]).
//!
//! Layer L2: uses mesh-core (kd-tree, sparse marching cubes, topology) and inside-outside (the
//! point-cloud fast winding number that picks each part's global normal sign).
//!
//! ```
//! use meridian_reconstruction::{PoissonParams, reconstruct};
//! use meridian_mesh_core::nalgebra::{Point3, Vector3};
//! // 2,000 points on a unit sphere with outward normals.
//! let pts: Vec<Point3<f64>> = (0..2000).map(|i| {
//!     let z = 1.0 - 2.0 * (i as f64 + 0.5) / 2000.0;
//!     let t = i as f64 * 2.399_963;
//!     let r = (1.0 - z * z).sqrt();
//!     Point3::new(r * t.cos(), r * t.sin(), z)
//! }).collect();
//! let normals: Vec<Vector3<f64>> = pts.iter().map(|p| p.coords).collect();
//! let params = PoissonParams { depth: 5, ..PoissonParams::default() };
//! let rec = reconstruct(&pts, &normals, &params)?;
//! let topo = rec.mesh.topology();
//! assert!(topo.is_closed() && topo.is_edge_manifold());
//! assert_eq!(topo.euler_characteristic(), 2);
//! let worst = rec.mesh.positions().iter().map(|p| (p.coords.norm() - 1.0).abs()).fold(0.0, f64::max);
//! assert!(worst < 0.05, "{worst}");
//! # Ok::<(), meridian_reconstruction::ReconstructionError>(())
//! ```

mod bspline;
pub mod error;
mod extract;
mod level;
pub mod orient;
pub mod poisson;
pub mod trim;

use meridian_mesh_core::nalgebra::{Point3, Vector3};
use meridian_mesh_core::{PointCloud, TriMesh};
use rayon::prelude::*;

pub use bspline::Degree;
pub use error::{ReconstructionError, Result};
pub use orient::{
    ComponentSign, OrientParams, Oriented, orient_mst, orient_towards, orient_towards_cameras,
};
pub use poisson::{Boundary, DepthStats, MAX_DEPTH, PoissonParams};
pub use trim::{TrimParams, Trimmed, trim};

/// The output of [`reconstruct`].
#[derive(Clone, Debug)]
pub struct Reconstruction {
    /// The surface, oriented outwards; closed and edge-manifold unless the level set reaches the
    /// bounding cube.
    pub mesh: TriMesh,
    /// Sample density at each vertex (samples per cell of the density depth, B-spline smoothed).
    pub density: Vec<f64>,
    /// The finest depth solved (below the requested one when the memory bound stopped it).
    pub depth: u32,
    /// The iso-value: the area-weighted mean of the indicator at the samples.
    pub iso: f64,
    /// Per-depth solver statistics, coarse to fine.
    pub stats: Vec<DepthStats>,
    /// What was changed on the way (a lowered depth), one sentence each.
    pub notes: Vec<String>,
    /// Estimated peak bytes of the octree and its solver (the figure
    /// [`PoissonParams::max_memory`] bounds): the depths kept so far, the depth being solved
    /// with its solver vectors and aggregated samples, and the samples.
    pub memory_estimate: u64,
}

/// Screened Poisson reconstruction of a point cloud with outward normals (see [`reconstruct`]).
///
/// # Errors
/// [`ReconstructionError::MissingNormals`] when the cloud has none (estimate them with
/// `mesh_core::point_cloud::estimate_normals` and orient them with [`orient::orient_cloud`]); then as
/// [`reconstruct`].
pub fn reconstruct_cloud(cloud: &PointCloud, params: &PoissonParams) -> Result<Reconstruction> {
    let normals = cloud.normals().ok_or(ReconstructionError::MissingNormals)?;
    reconstruct(cloud.positions(), normals, params)
}

/// Screened Poisson reconstruction of oriented points (normals point outwards; they need not be
/// unit length).
///
/// # Errors
/// [`ReconstructionError::Empty`], [`ReconstructionError::LengthMismatch`],
/// [`ReconstructionError::NonFinitePoint`], [`ReconstructionError::InvalidNormal`],
/// [`ReconstructionError::Degenerate`] when all points coincide,
/// [`ReconstructionError::InvalidParameter`] for a depth outside `1..=16`, a negative or
/// non-finite screening weight, a scale below 1 or zero iterations,
/// [`ReconstructionError::MemoryBound`] when not even the coarsest depth fits,
/// [`ReconstructionError::NoSurface`] when the indicator has no level set near the samples.
///
/// Points all on a plane or a line are accepted: the result is the level set of what the
/// normals imply (for a plane, a sheet reaching the bounding cube, so an open mesh).
pub fn reconstruct(
    points: &[Point3<f64>],
    normals: &[Vector3<f64>],
    params: &PoissonParams,
) -> Result<Reconstruction> {
    let unit_normals = orient::check_inputs(points, normals)?;
    if params.depth == 0 || params.depth > MAX_DEPTH {
        return Err(ReconstructionError::InvalidParameter {
            name: "depth",
            reason: format!("depth {} is outside 1..={MAX_DEPTH}", params.depth),
        });
    }
    if !(params.screening.is_finite() && params.screening >= 0.0) {
        return Err(ReconstructionError::InvalidParameter {
            name: "screening",
            reason: format!(
                "the screening weight must be finite and non-negative, got {}",
                params.screening
            ),
        });
    }
    if !(params.scale.is_finite() && params.scale >= 1.0) {
        return Err(ReconstructionError::InvalidParameter {
            name: "scale",
            reason: format!("must be at least 1, got {}", params.scale),
        });
    }
    if params.iterations == 0 || params.tolerance.is_nan() || params.tolerance < 0.0 {
        return Err(ReconstructionError::InvalidParameter {
            name: "iterations",
            reason: format!(
                "iterations must be at least 1 and the tolerance non-negative, got {} and {}",
                params.iterations, params.tolerance
            ),
        });
    }
    let mut lo = points[0];
    let mut hi = points[0];
    for p in points {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    let extent = (hi - lo).max();
    if extent.is_nan() || extent <= 0.0 {
        return Err(ReconstructionError::Degenerate(
            "all points coincide: there is no surface to fit".into(),
        ));
    }
    let side = extent * params.scale;
    let centre = nalgebra::center(&lo, &hi);
    let cube = poisson::Cube { origin: centre - Vector3::repeat(0.5 * side), side };
    let unit: Vec<[f64; 3]> = points.par_iter().map(|p| cube.unit(p)).collect();
    let (chi, samples) = poisson::solve_indicator(unit, &unit_normals, params)?;
    let values: Vec<f64> = samples.unit.par_iter().map(|p| chi.eval(p)).collect();
    let wsum: f64 = samples.areas.iter().sum();
    let iso = if wsum > 0.0 {
        values.iter().zip(&samples.areas).map(|(v, a)| v * a).sum::<f64>() / wsum
    } else {
        values.iter().sum::<f64>() / values.len() as f64
    };
    if !iso.is_finite() {
        return Err(ReconstructionError::NoSurface);
    }
    let mesh = extract::extract(&chi, &cube, &samples.unit, iso)?;
    let density = extract::vertex_density(&chi, &cube, mesh.positions());
    Ok(Reconstruction {
        mesh,
        density,
        depth: chi.depth(),
        iso,
        stats: chi.stats.clone(),
        notes: chi.notes.clone(),
        memory_estimate: chi.peak_bytes,
    })
}

use meridian_mesh_core::nalgebra;
