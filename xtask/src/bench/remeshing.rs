//! Our side and the peers of the remeshing benchmark cases (listed in
//! [`super::cases::CASES`]).
//!
//! Decimation: the 1M-face bench mesh to 10% of its faces (107,474), every side on the same
//! `V, F` with its quality measurement off. Isotropic remeshing: the armadillo at 1% of its
//! bounding-box diagonal, 10 iterations, 30° features, as `refs_remeshing_iso.py` compares the
//! quality. Timed: from `V, F` to the output mesh (ours: a fresh `TriMesh`, its adjacency, the
//! collapses or passes, the output).

use std::path::Path;

use anyhow::Result;
use meridian_mesh_core::geometry::bounding_box;
use meridian_remeshing::{DecimateParams, IsotropicParams, Target, decimate, isotropic_remesh};

use super::cases::{Peer, Timed};

/// Open3D's `simplify_quadric_decimation(target_number_of_triangles)`.
pub const O3D_DECIMATE: Peer =
    Peer { label: "open3d", script: "bench_remeshing.py", case: "decimate_open3d" };
/// libigl's `qslim` (Garland–Heckbert quadrics).
pub const IGL_QSLIM: Peer =
    Peer { label: "libigl qslim", script: "bench_remeshing.py", case: "decimate_qslim" };
/// libigl's `decimate` (shortest edge first, midpoint placement).
pub const IGL_DECIMATE: Peer =
    Peer { label: "libigl decimate", script: "bench_remeshing.py", case: "decimate_igl" };
/// PyMeshLab's `meshing_decimation_quadric_edge_collapse` with optimal placement.
pub const PML_DECIMATE: Peer =
    Peer { label: "pymeshlab", script: "bench_remeshing.py", case: "decimate_pymeshlab" };
/// PyMeshLab's `meshing_isotropic_explicit_remeshing`.
pub const PML_REMESH: Peer =
    Peer { label: "pymeshlab", script: "bench_remeshing.py", case: "remesh_pymeshlab" };

/// Share of the faces kept by the decimation case.
const RATIO: f64 = 0.1;

/// Quadric decimation of the 1M-face mesh to 10% of its faces.
pub fn decimate_1m(path: &Path) -> Result<Timed> {
    let m = meridian_mesh_core::io::read(path)?;
    let params = DecimateParams {
        measure: false,
        ..DecimateParams::to_faces((RATIO * m.n_faces() as f64).round() as usize)
    };
    Ok(Box::new(move || {
        let m = super::data::cold(&m)?;
        std::hint::black_box(decimate(&m, &params)?);
        Ok(())
    }))
}

/// Isotropic remeshing of the armadillo at 1% of its diagonal.
pub fn remesh_armadillo(path: &Path) -> Result<Timed> {
    let m = meridian_mesh_core::io::read(path)?;
    let params = IsotropicParams {
        measure: false,
        ..IsotropicParams::new(Target::EdgeLength(0.01 * bounding_box(&m).diagonal()))
    };
    Ok(Box::new(move || {
        let m = super::data::cold(&m)?;
        std::hint::black_box(isotropic_remesh(&m, &params)?);
        Ok(())
    }))
}
