//! Measures the Anderson target of issue 20 (the accelerated ARAP at the energy of 50 plain
//! iterations within 10) on the procedural cases of the tests and on real meshes:
//!
//! `cargo run --release --example anderson_target --features meridian-deformation/testing [MESH...]`
//!
//! Without arguments the real meshes are `camelhead.off` and `armadillo.obj` from
//! `$MERIDIAN_DATA` (or `../shared/meshes`). Handles: the validation rule
//! (`testing::end_handles(m, 0.04, 0.5)`) on real meshes, the tests' (`0.05, 0.8`) on the
//! procedural ones. Prints one Markdown row per mesh and energy; with `ANDERSON_TRACE` set, also
//! the relative gap `(E − E_plain50) / E_plain50` of the first 20 accelerated and plain
//! iterations.
//!
//! Measured (2026-12-24, 2 shared cores; iteration counts do not depend on the build): with the
//! default window (6) and energy (spokes and rims) the accelerated run reaches the energy of 50
//! plain iterations at iteration 15 (disk), 16 (capsule), 17 (bar), 15 (camel head, 10 of them
//! close 76% of the gap between 10 and 50 plain iterations) and 18 (armadillo, 74%); the issue
//! asks for 10. Tried without success: windows 3, 10, 20 (14-20 iterations); a start whose
//! rotations are interpolated harmonically from the handles (better on the disk, 13, worse on
//! the real meshes, 17 and 21); extrapolating along the accelerated step (no gain). Starting
//! the accelerated run without snapping the handles (`snap_handles: false`) is the closest:
//! 13, 15, 16, 13, 15 with spokes and rims, 8 and 10 with elements on the disk and capsule, but
//! the bar with elements then ends in a worse minimum (2.0e-2 against plain 1.6e-2), so the
//! default start is kept.
//!
//! Measured 2026-12-25 with mixing `β = 2` (the accelerated point `x̄ + 2 f̄`, now the default):
//! 13 (disk), 15 (capsule), 16 (bar), 14 (camel head, 10 close 79% of the gap) and 15
//! (armadillo, 64%: the over-relaxed run is slower in its first 10 iterations there and faster
//! after) with spokes and rims; 13, 15, 16 with spokes; 14, 19, 17 with elements. Still not the
//! issue's 10. Tried on top, without
//! reaching it (spokes and rims on disk, capsule, bar): starting the history at iteration 1
//! (15, 16, 18 at `β = 1`, 13, 16, 17 at `β = 2`); accepting the accelerated point only below
//! the plain image's energy (one more local step: 15, 16, 18); a nonmonotone acceptance against
//! the highest of the last 3 or 6 energies (recording the best so far: 15, 16, 17); clearing the
//! history on a rejection (15, 16, 17); Tikhonov regularisation `λ = 10⁻⁶…10⁻² · mean ‖Δf‖²`
//! (15-19); the least squares by SVD of the column-scaled `Δf` instead of the normal equations
//! (identical counts: conditioning is not the limit); residuals measured in the energy's metric
//! (`‖f‖²_{−L}` 16, 16, 18; `diag(−L)` 15, 16, 17) or on the rotations (`R(x) − z`, plain or
//! weighted by `Σ c ‖ε‖²`: 16-17, 17, 20); type-I Anderson (16, 15, 17; 14, 14, 16 at
//! `β = 1.5`); windows 8 and 10 at `β = 2` (13-16), 4 at `β = 1` (15-18); extrapolating the
//! rotations fed to the solve along their last change (breaks the history: 16-28). What
//! recombining the images already solved for can reach at best, measured (an experiment, not a
//! proof): minimising the true energy over the affine span of the last 11 images by 10 reduced
//! local-global steps per iteration (far over the budget, no Anderson step) still needs 12
//! (disk), 13 (capsule), 13 (bar); without snapping 11, 12, 12. The target seems to need better
//! images (better rotations fed into the solves), not better combinations of them.
//!
//! Within budget, the one such refinement measured: after the Anderson point, one reduced global
//! step (the energy for the Anderson point's rotations minimised over the affine span of the
//! last 7 images, an `m × m` system from `(−L)` edge products) and a second local step to take
//! the lower point: 12, 14, 15, 12 (camel head), 14 (armadillo) with spokes and rims; 12, 14, 14
//! with spokes; 11, 19, 16 with elements. Not adopted: it still misses 10, and when it was
//! measured the local step was not cheaper than a solve (armadillo, spokes and rims: local step
//! 0.085 s, back-substitution 0.04-0.07 s on the 2 shared cores), so the extra local step made an
//! iteration ~1.5× dearer and the energy of 50 plain iterations arrived later in wall time
//! (14 × 1.5 > 15). Since commit 62b43bd the local step is several times cheaper (on the
//! subdivided camel head about 8 ms against a 10-12 ms solve), which makes the refinement worth
//! re-measuring in wall time. Also no gain from the mixing
//! (all nine procedural rows): `β = 2` then 1 or 1.5 after 4 or 6 Anderson steps (13-22), then 3
//! (13-19), `β = 3` throughout (12-20; `β = 2`: 13-19).
//!
//! Measured 2026-12-25, L-BFGS on the energy (Liu, Bouaziz & Kavan 2017; now
//! `Acceleration::Lbfgs`, `ARAP_LBFGS=6` here): the gradient is `H (u − G(u))` with
//! `H = 2·mult·(−L)` (the residual of the iteration's one back-substitution; it equals the direct
//! `2·mult·((−L)u − rhs(R))` to 1e-14), the initial inverse Hessian `γ H⁻¹` costs no solve in
//! the two-loop recursion (`H⁻¹ Δg = Δ(u − G(u))`), and an iteration is still one
//! back-substitution, one local step at the trial point and one more per Armijo halving (at most
//! 2, then the plain image). Reached at (spokes and rims; disk, capsule, bar): `γ = 1` 16, 18,
//! 19; the usual scaling `sᵀy / yᵀH⁻¹y` 13, 14, 15; `γ = 1.5` 12, 14, 13; `γ = 2` 12, 11, 13
//! (the default; spokes 11, 11, 12; elements 10, 7, 46: on the bar it stalls); 2.5: 11, 13, 14;
//! 3: 12, 14, 13; 4: 13, 13, 14. Windows 6, 12, 25: the same counts (±1). Ten iterations close
//! 99-100% of the gap between 10 and 50 plain iterations, but the last percent still takes 1-3
//! more. Real meshes (spokes and rims, the validation handles): camel head 11 (94% at 10;
//! Anderson 14), armadillo 15 (73%; Anderson 15), and two unseen ones, `cow.obj` (closed) 11
//! (Anderson 14) and `beetle.off` (with boundary) 11 (Anderson 12). In wall time the two
//! modes' iterations cost about the same (one solve and one local step each; L-BFGS's two-loop
//! recursion against Anderson's Gram matrix); a time-to-target comparison at load 8-10 was
//! within the noise and is not recorded.
//!
//! Both modes without snapping the handles (`snap_handles: false` in the accelerated run only,
//! measured through a temporary switch in `testing::anderson_target`; the plain runs as
//! always): Anderson 11, 14, 14 (disk, capsule, bar), camel head 12, armadillo 13, cow 12,
//! beetle 12 (elements on the bar: > 50); L-BFGS 11, 13, 12, 11, 11, 10, 10 (elements on the
//! bar: 46). The closest any variant has come, and still not 10 on the procedural cases. L-BFGS therefore saves 1-3 iterations against Anderson where it saves
//! any and still misses the 10 everywhere but the disk with the elements energy. A secant extrapolation along the direction from the slope
//! at the accepted point (its gradient needs a right-hand side and a product, no solve; one more
//! local step): 11, 11, 13. Not tried (time box): several local steps per solve, Anderson over
//! rotations and positions jointly.

// A measurement tool: its table is its output.
#![allow(clippy::print_stdout)]

use std::path::PathBuf;
use std::time::Instant;

use meridian_deformation::testing::{anderson_cases, anderson_target, end_handles};
use meridian_deformation::{Acceleration, ArapEnergy};
use meridian_mesh_core::TriMesh;

fn row(name: &str, m: &TriMesh, fraction: f64, angle: f64, energy: ArapEnergy) {
    let (handles, targets) = end_handles(m, fraction, angle);
    let t0 = Instant::now();
    // `ANDERSON_WINDOW` overrides the default window (for tuning); `ARAP_LBFGS=m` measures
    // L-BFGS with `m` pairs instead.
    let acceleration = std::env::var("ANDERSON_WINDOW")
        .ok()
        .and_then(|w| w.parse().ok())
        .map_or_else(Acceleration::default, Acceleration::Anderson);
    let acceleration = std::env::var("ARAP_LBFGS")
        .ok()
        .and_then(|w| w.parse().ok())
        .map_or(acceleration, Acceleration::Lbfgs);
    match anderson_target(m, &handles, &targets, energy, acceleration) {
        Ok(r) => {
            if std::env::var("ANDERSON_TRACE").is_ok() {
                // Relative gaps to the energy of 50 plain iterations: where the iterations go.
                let gaps = |es: &[f64]| -> String {
                    let g: Vec<String> = es
                        .iter()
                        .take(20)
                        .map(|e| format!("{:.1e}", (e - r.plain_50) / r.plain_50))
                        .collect();
                    g.join(" ")
                };
                println!("TRACE {name} {energy:?} accelerated {}", gaps(&r.accelerated));
                // With acceleration off, `accelerated` holds the plain energies.
                if let Ok(p) = anderson_target(m, &handles, &targets, energy, Acceleration::None) {
                    println!("TRACE {name} {energy:?} plain {}", gaps(&p.accelerated));
                }
            }
            let a10 = r.accelerated.get(9).copied().unwrap_or(f64::NAN);
            // How much of the gap from 10 to 50 plain iterations the 10 accelerated ones close.
            let closed = 100.0 * (r.plain_10 - a10) / (r.plain_10 - r.plain_50);
            println!(
                "| {name} | {} | {energy:?} | {:.6e} | {:.6e} | {:.6e} | {closed:.0}% | {} | {}/{} | {:.1} s |",
                m.n_vertices(),
                r.plain_10,
                r.plain_50,
                a10,
                r.reached_at.map_or_else(|| "> 50".to_string(), |i| i.to_string()),
                r.accepted,
                r.rejected,
                t0.elapsed().as_secs_f64()
            );
        }
        Err(e) => println!("| {name} | {} | {energy:?} | error: {e} |", m.n_vertices()),
    }
}

fn main() {
    println!(
        "| mesh | vertices | energy | plain 10 | plain 50 | accelerated 10 | gap closed | accelerated reaches plain 50 at | accepted/rejected | time (both runs) |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|");
    let energies = [ArapEnergy::SpokesAndRims, ArapEnergy::Spokes, ArapEnergy::Elements];
    for (name, m) in anderson_cases().unwrap_or_default() {
        for e in energies {
            row(name, &m, 0.05, 0.8, e);
        }
    }
    let mut paths: Vec<PathBuf> = std::env::args().skip(1).map(PathBuf::from).collect();
    if paths.is_empty() {
        let data = std::env::var_os("MERIDIAN_DATA")
            .map_or_else(|| PathBuf::from("../shared/meshes"), PathBuf::from);
        paths = vec![data.join("camelhead.off"), data.join("armadillo.obj")];
    }
    for p in paths {
        let name = p.file_name().map_or_else(String::new, |n| n.to_string_lossy().into_owned());
        match meridian_mesh_core::io::read(&p) {
            Ok(m) => row(&name, &m, 0.04, 0.5, ArapEnergy::SpokesAndRims),
            Err(e) => println!("| {name} | not readable: {e} |"),
        }
    }
}
