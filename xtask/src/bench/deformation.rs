//! Our side and the peers of the deformation benchmark cases (listed in
//! [`super::cases::CASES`]).
//!
//! The input is the parameterization cases' cap: `camelhead.off` midpoint-subdivided once
//! (90,816 faces; libigl's side makes the same mesh with `igl.upsample`). The handles are the
//! validation rule (`meridian_deformation::testing::end_handles`: the lowest and highest 4% along
//! the longest axis, the high end turned 0.5 rad), found by position so that the other vertex
//! numbering of `igl.upsample` selects the same vertices. Timed: from `V, F` to the deformed
//! positions (a fresh `TriMesh`, operators, factorisation, solve or iterations).

use std::path::Path;

use anyhow::Result;
use meridian_deformation::testing::end_handles;
use meridian_deformation::{ArapParams, ArapSolver, KHarmonic, KHarmonicParams};
use meridian_mesh_core::TriMesh;

use super::cases::{Peer, Timed};

/// libigl's `harmonic(V, F, b, bc, 2)`.
pub const IGL_BIHARMONIC: Peer =
    Peer { label: "libigl", script: "bench_deformation.py", case: "biharmonic_igl" };
/// libigl's `arap_precomputation` + `arap_solve` with `max_iter = 10`.
pub const IGL_ARAP: Peer =
    Peer { label: "libigl", script: "bench_deformation.py", case: "arap_igl" };

fn cap(path: &Path) -> Result<TriMesh> {
    Ok(meridian_mesh_core::subdivide::midpoint(&meridian_mesh_core::io::read(path)?)?)
}

/// Biharmonic deformation of the cap: operator, factorisation and one pose.
pub fn biharmonic_cap(path: &Path) -> Result<Timed> {
    let m = cap(path)?;
    let (handles, targets) = end_handles(&m, 0.04, 0.5);
    Ok(Box::new(move || {
        let m = super::data::cold(&m)?;
        let s = KHarmonic::new(&m, &handles, &KHarmonicParams::with_k(2))?;
        std::hint::black_box(s.deform(&targets)?);
        Ok(())
    }))
}

/// ARAP of the cap: precomputation and 10 plain iterations (libigl's default count).
pub fn arap_cap(path: &Path) -> Result<Timed> {
    let m = cap(path)?;
    let (handles, targets) = end_handles(&m, 0.04, 0.5);
    Ok(Box::new(move || {
        let m = super::data::cold(&m)?;
        let s = ArapSolver::new(&m, &handles, &ArapParams::plain(10))?;
        std::hint::black_box(s.deform(&targets)?);
        Ok(())
    }))
}
