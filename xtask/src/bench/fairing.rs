//! Our side and the peers of the fairing benchmark cases (listed in [`super::cases::CASES`]).
//!
//! - `fair_implicit_step`: one backward-Euler step `(M − λL) x′ = M x` on the ~1M-face mesh,
//!   assembly (cotangent Laplacian, Voronoi mass), factorisation and the three-column solve
//!   all timed, `λ` = mean edge length²; the peer builds the same system from libigl's
//!   `cotmatrix`/`massmatrix` and solves it with scipy's `spsolve`.
//! - `fair_energy_10k`, `fair_energy_164k`: ten energy-fairing iterations (membrane + bending +
//!   angle, cotangent weights, Armijo line search) on a noised icosphere of two sizes; no peer
//!   has this method, the pair shows that the cost per iteration is linear (vertices ×
//!   iterations per second = `n · 10 / time`).

use std::path::Path;

use anyhow::{Result, bail};
use meridian_fairing::descent::{Boundary, EnergyFairingParams, StopCriteria, fair_energy};
use meridian_fairing::energy::{Laplacian, TermWeights};
use meridian_fairing::implicit::{ImplicitParams, Mass, TimeStep, implicit_fairing};
use meridian_mesh_core::TriMesh;

use super::cases::{Peer, Timed};

/// libigl matrices + scipy's sparse LU.
pub const IGL_SCIPY_STEP: Peer =
    Peer { label: "libigl+scipy", script: "bench_fairing.py", case: "implicit_igl_spsolve" };

/// Energy-fairing iterations per timed run.
pub const ENERGY_ITERATIONS: usize = 10;

/// One implicit step, everything from the loaded mesh on.
pub fn implicit_step(path: &Path) -> Result<Timed> {
    let mesh = meridian_mesh_core::io::read(path)?;
    let p = mesh.positions();
    let ev = mesh.edges().vertices();
    let h = ev.iter().map(|&[a, b]| (p[a as usize] - p[b as usize]).norm()).sum::<f64>()
        / ev.len().max(1) as f64;
    let params = ImplicitParams {
        time: TimeStep::Absolute(h * h),
        mass: Mass::Voronoi,
        boundary: Boundary::Free,
        ..Default::default()
    };
    Ok(Box::new(move || {
        std::hint::black_box(implicit_fairing(&super::data::cold(&mesh)?, &params)?);
        Ok(())
    }))
}

fn energy_case(subdivisions: u32) -> Result<Timed> {
    let clean = meridian_mesh_core::shapes::icosphere(subdivisions)?;
    let noisy: TriMesh = meridian_fairing::noise::gaussian_noise(&clean, 0.01, 1)?;
    let params = EnergyFairingParams {
        weights: TermWeights { membrane: 1.0, bending: 0.01, angle: 0.05 },
        laplacian: Laplacian::Cotangent,
        stop: StopCriteria {
            max_iterations: ENERGY_ITERATIONS,
            energy_tolerance: 0.0,
            gradient_tolerance: 0.0,
        },
        ..Default::default()
    };
    Ok(Box::new(move || {
        let out = fair_energy(&super::data::cold(&noisy)?, &params)?;
        // The history holds the input and one record per iteration: all ten must have run.
        if out.history.len() != ENERGY_ITERATIONS + 1 {
            bail!("the descent stopped early ({:?})", out.stop);
        }
        std::hint::black_box(out);
        Ok(())
    }))
}

/// Ten iterations on a noised icosphere(5): 10,242 vertices.
pub fn energy_10k(_: &Path) -> Result<Timed> {
    energy_case(5)
}

/// Ten iterations on a noised icosphere(7): 163,842 vertices.
pub fn energy_164k(_: &Path) -> Result<Timed> {
    energy_case(7)
}
