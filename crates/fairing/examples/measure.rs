//! Measured quality of every fairing method:
//! `cargo run --release -p meridian-fairing --features testing --example measure [MESH]`.
//!
//! For the procedural shapes (icosphere, torus) noised with σ = 1% of the bounding-box diagonal
//! (seed 1): the RMS distance of the vertices to the analytic clean surface and the symmetric
//! Hausdorff distance to the clean triangulation, before and after, with the triangle quality and
//! the volume change. For a real mesh (default `$MERIDIAN_DATA/max-noisy.obj`, whose clean
//! counterpart is not available) it prints how far each method moved the surface from the input
//! and the triangle quality, since no distance to a clean surface can be measured.
#![allow(clippy::print_stdout)]

use std::path::PathBuf;

use meridian_fairing::method::fair;
use meridian_fairing::noise::gaussian_noise;
use meridian_fairing::quality::{analytic_distances, surface_distances, triangle_quality, volume};
use meridian_fairing::testing::{demo_methods, demo_shapes};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    println!(
        "| shape | method | RMS before → after | Hausdorff before → after | mean abs(θ−60°) before → after | min angle after | volume change |"
    );
    println!("|---|---|---|---|---|---|---|");
    for (shape, clean, surface) in demo_shapes()? {
        let noisy = gaussian_noise(&clean, 0.01, 1)?;
        let (rb, hb) = (
            analytic_distances(&noisy, &surface).rms,
            surface_distances(&noisy, &clean)?.hausdorff,
        );
        let qb = triangle_quality(&noisy);
        for (method, m) in demo_methods() {
            let out = fair(&noisy, &m)?.mesh;
            let qa = triangle_quality(&out);
            println!(
                "| {shape} | {method} | {rb:.5} → {:.5} | {hb:.5} → {:.5} | {:.2}° → {:.2}° | {:.2}° | {:+.2}% |",
                analytic_distances(&out, &surface).rms,
                surface_distances(&out, &clean)?.hausdorff,
                qb.mean_angle_deviation,
                qa.mean_angle_deviation,
                qa.min_angle,
                100.0 * (volume(&out) / volume(&noisy) - 1.0)
            );
        }
    }
    let path = std::env::args().nth(1).map(PathBuf::from).unwrap_or_else(|| {
        let data = std::env::var_os("MERIDIAN_DATA")
            .map_or_else(|| PathBuf::from("../shared/meshes"), PathBuf::from);
        data.join("max-noisy.obj")
    });
    let Ok(input) = meridian_mesh_core::io::read(&path) else {
        println!("\n({} not readable: real-mesh table skipped)", path.display());
        return Ok(());
    };
    let name = path.file_name().map_or_else(String::new, |n| n.to_string_lossy().into_owned());
    let diag = meridian_fairing::noise::bbox_diagonal(&input);
    println!(
        "\n{name}: no clean counterpart; distances are from the faired mesh to the input, in % of the bbox diagonal"
    );
    println!(
        "| mesh | method | RMS moved | Hausdorff to input | mean abs(θ−60°) before → after | min angle before → after | volume change |"
    );
    println!("|---|---|---|---|---|---|---|");
    let qb = triangle_quality(&input);
    for (method, m) in demo_methods() {
        let out = fair(&input, &m)?.mesh;
        let d = surface_distances(&out, &input)?;
        let qa = triangle_quality(&out);
        println!(
            "| {name} | {method} | {:.3}% | {:.3}% | {:.2}° → {:.2}° | {:.2}° → {:.2}° | {:+.2}% |",
            100.0 * d.rms / diag,
            100.0 * d.hausdorff / diag,
            qb.mean_angle_deviation,
            qa.mean_angle_deviation,
            qb.min_angle,
            qa.min_angle,
            100.0 * (volume(&out) / volume(&input) - 1.0)
        );
    }
    Ok(())
}
