//! Our side and the peers of the parameterization benchmark cases (listed in
//! [`super::cases::CASES`]).
//!
//! The ~100k-face cap is `camelhead.off` (the mesh of libigl's parameterization tutorials)
//! midpoint-subdivided once: 90,816 faces, one boundary loop; libigl's side makes the same mesh
//! with `igl.upsample` (same positions, another vertex numbering). Loading and subdivision are
//! untimed; the timed work is the whole map from `V, F` (a fresh `TriMesh` with an empty
//! adjacency cache, weights, boundary, factorisation, solve), as libigl's calls are. The
//! million-face disk is ours only: a 707 × 707 grid (999,698 faces) bent into a half cylinder,
//! so the map is not the identity.

use std::path::Path;

use anyhow::Result;
use meridian_mesh_core::TriMesh;
use meridian_parameterization::{BoundaryShape, Weights, fixed_boundary, lscm_with_pins};

use super::cases::{Peer, Timed};

/// libigl's `harmonic` with `boundary_loop` + `map_vertices_to_circle`.
pub const IGL_HARMONIC: Peer =
    Peer { label: "libigl", script: "bench_param.py", case: "harmonic_igl" };
/// libigl's `lscm` with the tutorial's two pins.
pub const IGL_LSCM: Peer = Peer { label: "libigl", script: "bench_param.py", case: "lscm_igl" };

/// Grid resolution of the million-face disk.
pub const DISK_1M: u32 = 707;

fn cap(path: &Path) -> Result<TriMesh> {
    Ok(meridian_mesh_core::subdivide::midpoint(&meridian_mesh_core::io::read(path)?)?)
}

fn disk_1m() -> Result<TriMesh> {
    let grid = meridian_mesh_core::shapes::grid(DISK_1M, DISK_1M)?;
    let bent: Vec<_> = grid
        .positions()
        .iter()
        .map(|p| {
            let a = std::f64::consts::PI * p.x;
            meridian_mesh_core::nalgebra::Point3::new(a.cos(), p.y, a.sin())
        })
        .collect();
    Ok(grid.with_positions(bent)?)
}

fn harmonic(m: TriMesh) -> Timed {
    Box::new(move || {
        let m = super::data::cold(&m)?;
        std::hint::black_box(fixed_boundary(&m, Weights::Cotangent, &BoundaryShape::Circle)?);
        Ok(())
    })
}

/// LSCM pinned as libigl's tutorial pins it: the boundary loop's first vertex and the one
/// half-way round, at (0, 0) and (1, 0).
fn lscm(m: TriMesh) -> Result<Timed> {
    Ok(Box::new(move || {
        let m = super::data::cold(&m)?;
        let lp = &meridian_parameterization::flattening_loops(&m)?[0];
        let pins = [(lp[0], [0.0, 0.0]), (lp[lp.len() / 2], [1.0, 0.0])];
        std::hint::black_box(lscm_with_pins(&m, &pins)?);
        Ok(())
    }))
}

/// Harmonic map of the subdivided camel head.
pub fn harmonic_cap(path: &Path) -> Result<Timed> {
    Ok(harmonic(cap(path)?))
}

/// LSCM of the subdivided camel head.
pub fn lscm_cap(path: &Path) -> Result<Timed> {
    lscm(cap(path)?)
}

/// Harmonic map of the million-face disk.
pub fn harmonic_disk_1m(_: &Path) -> Result<Timed> {
    Ok(harmonic(disk_1m()?))
}

/// LSCM of the million-face disk.
pub fn lscm_disk_1m(_: &Path) -> Result<Timed> {
    lscm(disk_1m()?)
}
