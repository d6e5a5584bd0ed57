//! Our side and the peers of the geodesics benchmark cases (listed in [`super::cases::CASES`]).
//!
//! Heat method: precompute (operators + both factorisations) and the solve for one source, on
//! `armadillo.obj` and on the ~1M-face mesh, and 100 sources as one multi-column solve on the
//! armadillo. Our settings are the defaults (barycentric mass as potpourri3d, t = h², averaged
//! boundary conditions, which on these closed meshes are Neumann); the per-source cost of the
//! Voronoi mass (libigl's) is the same. Solves run sequentially inside the factor (`Par::Seq`, see
//! `SpdSolver::solve_in_place`): the multi-right-hand-side pitfall of faer's rayon solve.
//!
//! Exact geodesics: one source on the 81,920-face `icosphere(6)` against pygeodesic; our setup
//! writes that sphere to `target/bench-input/icosphere6.off`, which the peer reads (ours runs
//! first). And one source on the ~1M-face mesh, ours only, for its time and peak memory.

use std::path::{Path, PathBuf};

use anyhow::Result;
use meridian_geodesics::{ExactGeodesics, ExactParams, HeatParams, HeatSolver, SurfacePoint};
use meridian_mesh_core::{TriMesh, shapes};

use super::cases::{Peer, Timed};

/// Sources of the multi-source case.
pub const N_SOURCES: usize = 100;
/// Subdivision level of the exact case's sphere (81,920 faces).
pub const SPHERE_LEVEL: u32 = 6;

/// potpourri3d's heat method precompute (`use_robust=False`).
pub const PP3D_PRECOMPUTE: Peer =
    Peer { label: "potpourri3d", script: "bench_geodesics.py", case: "heat_precompute_pp3d" };
/// libigl's heat_geodesics_precompute.
pub const IGL_PRECOMPUTE: Peer =
    Peer { label: "libigl", script: "bench_geodesics.py", case: "heat_precompute_igl" };
/// potpourri3d: one source.
pub const PP3D_SOLVE: Peer =
    Peer { label: "potpourri3d", script: "bench_geodesics.py", case: "heat_solve_pp3d" };
/// libigl: one source.
pub const IGL_SOLVE: Peer =
    Peer { label: "libigl", script: "bench_geodesics.py", case: "heat_solve_igl" };
/// potpourri3d: 100 single-source solves (it has no multi-column solve).
pub const PP3D_100: Peer =
    Peer { label: "potpourri3d", script: "bench_geodesics.py", case: "heat_100_pp3d" };
/// libigl: 100 single-source solves.
pub const IGL_100: Peer =
    Peer { label: "libigl", script: "bench_geodesics.py", case: "heat_100_igl" };
/// pygeodesic's exact algorithm, one source.
pub const PYGEODESIC: Peer =
    Peer { label: "pygeodesic", script: "bench_geodesics.py", case: "exact_pygeodesic" };

fn mesh(path: &Path) -> Result<TriMesh> {
    Ok(meridian_mesh_core::io::read(path)?)
}

/// The `N_SOURCES` source vertices: evenly spaced indices (as `bench_geodesics.py`).
pub fn sources(n_vertices: usize) -> Vec<u32> {
    (0..N_SOURCES).map(|i| (i * n_vertices / N_SOURCES) as u32).collect()
}

/// Heat method precompute.
pub fn heat_precompute(path: &Path) -> Result<Timed> {
    let m = mesh(path)?;
    Ok(Box::new(move || {
        std::hint::black_box(HeatSolver::new(&super::data::cold(&m)?, &HeatParams::default())?);
        Ok(())
    }))
}

/// Heat method, one source vertex (vertex 0), factors prebuilt.
pub fn heat_solve(path: &Path) -> Result<Timed> {
    let solver = HeatSolver::new(&mesh(path)?, &HeatParams::default())?;
    Ok(Box::new(move || {
        std::hint::black_box(solver.distance(&[SurfacePoint::Vertex(0)])?);
        Ok(())
    }))
}

/// Heat method, 100 single-vertex source sets as one multi-column solve.
pub fn heat_100_sources(path: &Path) -> Result<Timed> {
    let m = mesh(path)?;
    let solver = HeatSolver::new(&m, &HeatParams::default())?;
    let sets: Vec<[SurfacePoint; 1]> =
        sources(m.n_vertices()).into_iter().map(|v| [SurfacePoint::Vertex(v)]).collect();
    Ok(Box::new(move || {
        let refs: Vec<&[SurfacePoint]> = sets.iter().map(|s| &s[..]).collect();
        std::hint::black_box(solver.distances(&refs)?);
        Ok(())
    }))
}

/// Where the exact case's sphere is written for the peer.
pub fn sphere_file() -> PathBuf {
    crate::workspace_root().join(format!("target/bench-input/icosphere{SPHERE_LEVEL}.off"))
}

/// Exact distances from vertex 0 of `icosphere(6)` (setup: surface precompute, and the OFF file
/// for the peer).
pub fn exact_sphere(_: &Path) -> Result<Timed> {
    let m = shapes::icosphere(SPHERE_LEVEL)?;
    let file = sphere_file();
    if let Some(dir) = file.parent() {
        std::fs::create_dir_all(dir)?;
    }
    meridian_mesh_core::io::write(&file, &m)?;
    exact_timed(&m)
}

/// Exact distances from vertex 0 of the input mesh.
pub fn exact_mesh(path: &Path) -> Result<Timed> {
    exact_timed(&mesh(path)?)
}

fn exact_timed(m: &TriMesh) -> Result<Timed> {
    let ex = ExactGeodesics::new(m)?;
    Ok(Box::new(move || {
        // Distances only, as pygeodesic: windows are freed behind the front.
        let params = ExactParams { distances_only: true, ..Default::default() };
        let f = ex.propagate(&[SurfacePoint::Vertex(0)], &params)?;
        std::hint::black_box(f.distances());
        Ok(())
    }))
}
