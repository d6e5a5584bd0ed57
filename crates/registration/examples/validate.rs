//! Known motions on the dev meshes (whole and partial scans): recovered rotation and translation
//! errors per method, and the basin of convergence (largest rotation recovered about six fixed
//! axes, 10° steps, success = rotation error under 0.5°).
//!
//! `MERIDIAN_DATA=/work/shared/meshes cargo run --release -p meridian-registration --features testing --example validate [--basin | --no-basin] [MESH...]`
//!
//! The peers' side of the same cases: `scripts/peers_validate.py`.
#![allow(clippy::print_stdout)]

use std::path::PathBuf;

use meridian_mesh_core::geometry::transform_isometry;
use meridian_mesh_core::io;
use meridian_mesh_core::nalgebra::Vector3;
use meridian_registration::testing::synthetic::{extent, motion, motion_error, partial};
use meridian_registration::{IcpParams, Method, Sampling, Source, Target, register};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::env::var_os("MERIDIAN_DATA")
        .map(PathBuf::from)
        .unwrap_or_else(|| "/work/shared/meshes".into());
    let basin_only = std::env::args().any(|a| a == "--basin");
    let no_basin = std::env::args().any(|a| a == "--no-basin");
    println!(
        "| mesh | scan | method | motion | converged | iters | rot err (°) | trans err / diag | rmse / diag |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    let mut names: Vec<String> =
        std::env::args().skip(1).filter(|a| !a.starts_with("--")).collect();
    if names.is_empty() {
        names = ["spot.obj", "fandisk.off", "camelhead.off", "stanford-bunny.obj", "armadillo.obj"]
            .map(String::from)
            .into();
    }
    for name in &names {
        let mesh = io::read(dir.join(name))?;
        let (diag, centre) = extent(&mesh);
        let target = Target::mesh(&mesh)?;
        if !basin_only {
            for (scan, cut) in
                [("whole", None), ("partial", Some(Vector3::new(1.0, 0.2, 0.4).normalize()))]
            {
                let part = match cut {
                    Some(d) => partial(&mesh, &d, -0.05 * diag)?,
                    None => mesh.clone(),
                };
                for (deg, shift) in [(5.0, 0.05), (20.0, 0.1), (40.0, 0.2), (60.0, 0.2)] {
                    let g = motion(
                        &Vector3::new(0.3, 1.0, 0.2),
                        deg,
                        &centre,
                        &(Vector3::new(1.0, -0.5, 0.5).normalize() * shift * diag),
                    );
                    let source =
                        Source::mesh(&transform_isometry(&part, &g)?, 20_000, Sampling::Fixed, 1)?;
                    for method in [Method::PointToPoint, Method::PointToPlane] {
                        let opts =
                            IcpParams { method, max_iterations: 300, ..IcpParams::default() };
                        let r = register(&source, &target, &opts)?;
                        let (rot, tr) = motion_error(&r.transform, &g.inverse(), &(g * centre));
                        println!(
                            "| {name} | {scan} | {method:?} | {deg}°, {shift} diag | {} | {} | {rot:.2e} | {:.2e} | {:.2e} |",
                            r.converged,
                            r.iterations,
                            tr / diag,
                            r.rmse / diag
                        );
                    }
                }
            }
        }
        if no_basin {
            continue;
        }
        let axes = [
            Vector3::x(),
            Vector3::y(),
            Vector3::z(),
            Vector3::new(1.0, 1.0, 0.0),
            Vector3::new(1.0, -1.0, 1.0),
            Vector3::new(0.3, 1.0, -0.7),
        ];
        for method in [Method::PointToPoint, Method::PointToPlane] {
            let mut largest = Vec::new();
            for ax in &axes {
                let mut ok = 0;
                for step in 1..=18 {
                    let deg = 10.0 * step as f64;
                    let g = motion(ax, deg, &centre, &Vector3::zeros());
                    let source =
                        Source::mesh(&transform_isometry(&mesh, &g)?, 5000, Sampling::Fixed, 1)?;
                    let opts = IcpParams { method, max_iterations: 200, ..IcpParams::default() };
                    let r = register(&source, &target, &opts)?;
                    let (rot, _) = motion_error(&r.transform, &g.inverse(), &(g * centre));
                    if rot < 0.5 { ok = step * 10 } else { break }
                }
                largest.push(ok);
            }
            println!("basin {name} {method:?}: largest rotation recovered per axis {largest:?}");
        }
    }
    Ok(())
}
