//! The measurements behind `meridian fair`'s default method:
//! `cargo run --release -p meridian-fairing --example default_choice [-- NOISE]`.
//!
//! Every candidate (Taubin at a few iteration counts, implicit fairing with the volume kept, the
//! three-term energy at a few weights, and the old default, membrane-only energy) on
//!
//! - `max-noisy.obj` (real geometry with noise, no clean counterpart): volume change, how far the
//!   surface moved from the input (symmetric Hausdorff, in % of the bounding-box diagonal: large
//!   means features gone), the median dihedral angle (the noise: the input's is 9.5°);
//! - spot, fandisk, the Stanford bunny (dev meshes) and a unit icosphere (4 subdivisions), each
//!   with seeded Gaussian noise of σ = NOISE × its mean edge length per coordinate (default 0.1,
//!   which gives spot and fandisk about max-noisy's median dihedral angle): volume change, RMS and
//!   Hausdorff distance to the clean mesh (in % of the diagonal);
//!
//! with the smallest triangle angle and the time. Prints markdown tables (`docs/fairing.md`).
#![allow(clippy::print_stdout, clippy::unwrap_used, missing_docs)]

use std::path::PathBuf;
use std::time::Instant;

use meridian_fairing::descent::{EnergyFairingParams, StopCriteria};
use meridian_fairing::energy::TermWeights;
use meridian_fairing::implicit::{ImplicitParams, TimeStep};
use meridian_fairing::method::{Method, fair};
use meridian_fairing::noise::{bbox_diagonal, gaussian_noise};
use meridian_fairing::quality::{Distances, surface_distances, triangle_quality, volume};
use meridian_fairing::smoothing::{TaubinParams, VolumeRescale};
use meridian_mesh_core::TriMesh;
use meridian_mesh_core::geometry::{dihedral_angles, mean_edge_length};

fn candidates() -> Vec<(String, Method)> {
    let mut out = vec![(
        "energy: membrane, 100 (old default)".to_string(),
        Method::Energy(EnergyFairingParams::default()),
    )];
    for (nu, it) in [(0.5, 10), (0.5, 20), (0.53, 10), (0.53, 20), (0.53, 50)] {
        out.push((
            format!("taubin λ 0.5 ν {nu}, {it}"),
            Method::Taubin(TaubinParams { nu, iterations: it, ..Default::default() }),
        ));
    }
    for (lambda, it) in [(1.0, 1), (1.0, 2), (0.5, 1)] {
        out.push((
            format!("implicit λ {lambda} h², {it}, volume kept"),
            Method::Implicit(ImplicitParams {
                time: TimeStep::EdgeScaled(lambda),
                iterations: it,
                volume: VolumeRescale::AlongNormals,
                ..Default::default()
            }),
        ));
    }
    for (m, b, a, it) in [(0.01, 1.0, 0.1, 50), (0.0, 1.0, 0.05, 30), (0.001, 1.0, 0.01, 100)] {
        out.push((
            format!("energy {m}/{b}/{a}, {it}"),
            Method::Energy(EnergyFairingParams {
                weights: TermWeights { membrane: m, bending: b, angle: a },
                stop: StopCriteria { max_iterations: it, ..Default::default() },
                ..Default::default()
            }),
        ));
    }
    out
}

fn data(name: &str) -> Option<TriMesh> {
    let root = std::env::var_os("MERIDIAN_DATA")
        .map_or_else(|| PathBuf::from("../shared/meshes"), PathBuf::from);
    let path = root.join(name);
    match meridian_mesh_core::io::read(&path) {
        Ok(m) => Some(m),
        Err(e) => {
            println!("({}: {e}; skipped)", path.display());
            None
        }
    }
}

/// `method` on `input`: the output, the time in seconds and the distances to `reference`; `None`
/// (with a table row saying why) when the method fails.
fn run(
    label: &str,
    m: &Method,
    input: &TriMesh,
    reference: &TriMesh,
) -> Option<(TriMesh, f64, Distances)> {
    let t = Instant::now();
    match fair(input, m) {
        Ok(o) => {
            let time = t.elapsed().as_secs_f64();
            let d = surface_distances(&o.mesh, reference).unwrap();
            Some((o.mesh, time, d))
        }
        Err(e) => {
            println!("| {label} | failed: {e} | | | | |");
            None
        }
    }
}

fn median_dihedral_deg(mesh: &TriMesh) -> f64 {
    let mut d: Vec<f64> =
        dihedral_angles(mesh).into_iter().flatten().map(|t| t.abs().to_degrees()).collect();
    d.sort_by(f64::total_cmp);
    d.get(d.len() / 2).copied().unwrap_or(0.0)
}

fn main() {
    let noise: f64 = std::env::args().nth(1).map_or(0.1, |s| s.parse().unwrap());
    if let Some(input) = data("max-noisy.obj") {
        let diag = bbox_diagonal(&input);
        println!(
            "\nmax-noisy.obj: input median dihedral {:.2}°, min angle {:.2}°",
            median_dihedral_deg(&input),
            triangle_quality(&input).min_angle
        );
        println!(
            "| method | volume change | Hausdorff to input | median dihedral | min angle | time (s) |"
        );
        println!("|---|---|---|---|---|---|");
        for (label, m) in candidates() {
            let Some((out, time, d)) = run(&label, &m, &input, &input) else { continue };
            println!(
                "| {label} | {:+.2}% | {:.3}% | {:.2}° | {:.2}° | {time:.3} |",
                100.0 * (volume(&out) / volume(&input) - 1.0),
                100.0 * d.hausdorff / diag,
                median_dihedral_deg(&out),
                triangle_quality(&out).min_angle,
            );
        }
    }
    let mut shapes: Vec<(&str, TriMesh)> = Vec::new();
    for name in ["spot.obj", "fandisk.off", "stanford-bunny.obj"] {
        if let Some(m) = data(name) {
            shapes.push((name, m));
        }
    }
    shapes.push(("icosphere(4)", meridian_mesh_core::shapes::icosphere(4).unwrap()));
    for (name, clean) in &shapes {
        let diag = bbox_diagonal(clean);
        let h = mean_edge_length(clean);
        let noisy = gaussian_noise(clean, noise * h / diag, 1).unwrap();
        let d0 = surface_distances(&noisy, clean).unwrap();
        println!(
            "\n{name} + noise σ = {noise} h: RMS {:.3}%, Hausdorff {:.3}% of the diagonal, median \
             dihedral {:.2}° (clean {:.2}°), min angle {:.2}°",
            100.0 * d0.rms / diag,
            100.0 * d0.hausdorff / diag,
            median_dihedral_deg(&noisy),
            median_dihedral_deg(clean),
            triangle_quality(&noisy).min_angle
        );
        println!(
            "| method | volume change | RMS to clean | Hausdorff to clean | min angle | time (s) |"
        );
        println!("|---|---|---|---|---|---|");
        for (label, m) in candidates() {
            let Some((out, time, d)) = run(&label, &m, &noisy, clean) else { continue };
            println!(
                "| {label} | {:+.2}% | {:.3}% | {:.3}% | {:.2}° | {time:.3} |",
                100.0 * (volume(&out) / volume(&noisy) - 1.0),
                100.0 * d.rms / diag,
                100.0 * d.hausdorff / diag,
                triangle_quality(&out).min_angle,
            );
        }
    }
}
