//! Our side and the peers of the deformation benchmark cases (listed in
//! [`super::cases::CASES`]).
//!
//! The input is the parameterization cases' cap: `camelhead.off` midpoint-subdivided once
//! (90,816 faces; libigl's side makes the same mesh with `igl.upsample`). The handles are the
//! validation rule (`meridian_deformation::testing::end_handles`: the lowest and highest 4% along
//! the longest axis, the high end turned 0.5 rad), found by position so that the other vertex
//! numbering of `igl.upsample` selects the same vertices. Timed: from `V, F` to the deformed
//! positions (a fresh `TriMesh`, operators, factorisation, solve or iterations), except the
//! further pose (one solve of a prefactored solver).
//!
//! The armadillo cases read `armadillo.obj` as it is (43,243 vertices): ARAP with the same end
//! handles against Open3D, and bounded biharmonic weights of 10 point handles chosen by
//! farthest-point sampling ([`farthest_points`], the same rule as the peer script's).

use std::path::Path;

use anyhow::Result;
use meridian_deformation::skinning::{BbwParams, bounded_biharmonic_weights};
use meridian_deformation::testing::end_handles;
use meridian_deformation::{ArapEnergy, ArapParams, ArapSolver, KHarmonic, KHarmonicParams};
use meridian_mesh_core::TriMesh;
use meridian_mesh_core::nalgebra::{Point3, Vector3};

use super::cases::{Peer, Timed};

/// libigl's `harmonic(V, F, b, bc, 2)`.
pub const IGL_BIHARMONIC: Peer =
    Peer { label: "libigl", script: "bench_deformation.py", case: "biharmonic_igl" };
/// libigl's `arap_precomputation` + `arap_solve` with `max_iter = 10`.
pub const IGL_ARAP: Peer =
    Peer { label: "libigl", script: "bench_deformation.py", case: "arap_igl" };

/// libigl's `arap_precomputation` + `arap_solve` with `max_iter = 50` (the energy the Anderson
/// run is timed to).
pub const IGL_ARAP_50: Peer =
    Peer { label: "libigl", script: "bench_deformation.py", case: "arap50_igl" };
/// libigl's `min_quad_with_fixed_solve` of the k = 2 system, precomputed in the setup.
pub const IGL_KHARMONIC_POSE: Peer =
    Peer { label: "libigl min_quad_with_fixed", script: "bench_deformation.py", case: "pose_igl" };
/// Open3D's `deform_as_rigid_as_possible` (spokes energy, 10 iterations).
pub const O3D_ARAP: Peer =
    Peer { label: "open3d", script: "bench_deformation.py", case: "arap_open3d" };
/// libigl's `bbw(V, F, b, I)` with its defaults.
pub const IGL_BBW: Peer = Peer { label: "libigl", script: "bench_deformation.py", case: "bbw_igl" };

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

/// The number of Anderson iterations the cap needs to reach the energy of 50 plain iterations
/// (found in the untimed setup; our plain energies equal libigl's within 1e-6 relative, the
/// validation's check).
fn anderson_iterations(m: &TriMesh, handles: &[u32], targets: &[Point3<f64>]) -> Result<usize> {
    let plain = ArapSolver::new(m, handles, &ArapParams::plain(50))?.deform(targets)?.energy();
    let fast = ArapSolver::new(m, handles, &anderson(50))?.deform(targets)?;
    let n = fast.energies.iter().position(|&e| e <= plain).map_or(50, |i| i + 1);
    eprintln!("anderson reaches the energy of 50 plain iterations ({plain:.9e}) at iteration {n}");
    Ok(n)
}

/// The default (accelerated) solver run for exactly `n` iterations.
fn anderson(n: usize) -> ArapParams {
    ArapParams { max_iterations: n, tolerance: 0.0, ..ArapParams::default() }
}

/// ARAP of the cap, accelerated: precomputation and the Anderson iterations until the energy
/// of 50 plain iterations.
pub fn arap_anderson_cap(path: &Path) -> Result<Timed> {
    let m = cap(path)?;
    let (handles, targets) = end_handles(&m, 0.04, 0.5);
    let n = anderson_iterations(&m, &handles, &targets)?;
    Ok(Box::new(move || {
        let m = super::data::cold(&m)?;
        let s = ArapSolver::new(&m, &handles, &anderson(n))?;
        std::hint::black_box(s.deform(&targets)?);
        Ok(())
    }))
}

/// A further pose of the prefactored biharmonic solver of the cap: one `deform` for handle
/// targets it has not seen (the setup factors and solves the validation's pose first).
pub fn k_harmonic_pose_cap(path: &Path) -> Result<Timed> {
    let m = cap(path)?;
    let (handles, targets) = end_handles(&m, 0.04, 0.5);
    let s = KHarmonic::new(&m, &handles, &KHarmonicParams::with_k(2))?;
    std::hint::black_box(s.deform(&targets)?);
    let (_, other) = end_handles(&m, 0.04, 0.8);
    let mut flip = false;
    Ok(Box::new(move || {
        // Alternate the two poses: every timed solve answers a new handle position.
        flip = !flip;
        std::hint::black_box(s.deform(if flip { &other } else { &targets })?);
        Ok(())
    }))
}

/// ARAP of the armadillo as Open3D's `deform_as_rigid_as_possible` runs it: the spokes energy,
/// 10 plain iterations from the rest shape (the first rotations are fitted to it, the handles
/// not yet on their targets: `snap_handles: false`).
pub fn arap_spokes_armadillo(path: &Path) -> Result<Timed> {
    let m = meridian_mesh_core::io::read(path)?;
    let (handles, targets) = end_handles(&m, 0.04, 0.5);
    let params =
        ArapParams { energy: ArapEnergy::Spokes, snap_handles: false, ..ArapParams::plain(10) };
    Ok(Box::new(move || {
        let m = super::data::cold(&m)?;
        let s = ArapSolver::new(&m, &handles, &params)?;
        std::hint::black_box(s.deform(&targets)?);
        Ok(())
    }))
}

/// `k` vertices by farthest-point sampling in Euclidean distance: the first is the lowest x
/// (lowest index on ties), each next one the vertex farthest from those chosen (lowest index on
/// ties). The peer script has the same rule, with distances summed in the same order.
pub fn farthest_points(p: &[Point3<f64>], k: usize) -> Vec<u32> {
    let sq = |a: &Point3<f64>, b: &Point3<f64>| {
        let d: Vector3<f64> = a - b;
        d.x * d.x + d.y * d.y + d.z * d.z
    };
    let argmax = |d: &[f64]| {
        d.iter().enumerate().fold(0, |best, (i, &x)| if x > d[best] { i } else { best })
    };
    let first = p.iter().enumerate().fold(0, |best, (i, q)| if q.x < p[best].x { i } else { best });
    let mut out = vec![first as u32];
    let mut d: Vec<f64> = p.iter().map(|q| sq(q, &p[first])).collect();
    while out.len() < k.min(p.len()) {
        let v = argmax(&d);
        out.push(v as u32);
        d.iter_mut().zip(p).for_each(|(x, q)| *x = x.min(sq(q, &p[v])));
    }
    out
}

/// Bounded biharmonic weights of 10 point handles on the armadillo (libigl's defaults: the
/// active set for 100 iterations, thresholds 1e-14), from `V, F` to the weights.
pub fn bbw_armadillo(path: &Path) -> Result<Timed> {
    let m = meridian_mesh_core::io::read(path)?;
    let handles = farthest_points(m.positions(), 10);
    let values = faer::Mat::<f64>::identity(handles.len(), handles.len());
    Ok(Box::new(move || {
        let m = super::data::cold(&m)?;
        let w = bounded_biharmonic_weights(&m, &handles, values.as_ref(), &BbwParams::default())?;
        std::hint::black_box(w);
        Ok(())
    }))
}
