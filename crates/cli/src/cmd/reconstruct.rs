//! `meridian reconstruct POINTS OUT [--depth D] [--degree 1|2] [--screening A] [--boundary
//! neumann|dirichlet] [--trim Q] [--max-memory SIZE] [--k K]`: screened Poisson surface
//! reconstruction.
//!
//! POINTS without normals get them estimated (PCA) and oriented (minimum spanning tree and
//! winding number); normals in the file are used as they are. OUT is any mesh format; a `.ply`
//! also carries the per-vertex sample density as a `density` property. The octree's memory bound
//! is the global `--max-memory` (default: half the available memory, see
//! `mesh_core::memory`); when the requested depth would exceed it, the depth is lowered and the
//! report says so.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::time::Instant;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use meridian_mesh_core::MeshError;
use meridian_mesh_core::io::points::read_points;
use meridian_mesh_core::io::values::{Column, write_values};
use meridian_mesh_core::memory;
use meridian_reconstruction::{Boundary, Degree, PoissonParams, TrimParams, reconstruct, trim};

use super::normals::{Orient, describe, estimate, named};
use crate::error::{CliError, CliResult};

/// Arguments of `meridian reconstruct`.
#[derive(clap::Args)]
pub struct Args {
    /// The point set (normals used when present).
    pub points: PathBuf,
    /// The output mesh.
    pub out: PathBuf,
    /// Print the summary (normals, depth, iso, memory, topology, time) as one JSON object.
    #[arg(long)]
    pub json: bool,
    /// Maximum octree depth (1..=16).
    #[arg(long, default_value_t = 8)]
    pub depth: u32,
    /// B-spline degree, 1 or 2.
    #[arg(long, default_value_t = 2)]
    pub degree: u8,
    /// Screening weight α.
    #[arg(long, default_value_t = 4.0)]
    pub screening: f64,
    /// `neumann` or `dirichlet`.
    #[arg(long, default_value = "neumann")]
    pub boundary: String,
    /// Remove triangles below this density quantile (0..1), then islands below 0.1% of the area.
    #[arg(long)]
    pub trim: Option<f64>,
    /// Neighbours for normal estimation and orientation.
    #[arg(long, default_value_t = 10)]
    pub k: usize,
}

fn invalid(msg: String) -> CliError {
    CliError::Mesh(MeshError::InvalidArgument(msg))
}

fn stages(n: u64) -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::with_draw_target(Some(n), ProgressDrawTarget::stderr());
    if let Ok(style) = ProgressStyle::with_template("[{bar:20}] {pos}/{len} {elapsed} {msg}") {
        bar.set_style(style.progress_chars("#>-"));
    }
    bar
}

/// Runs the command.
pub fn run(args: &Args) -> CliResult {
    let degree = match args.degree {
        1 => Degree::One,
        2 => Degree::Two,
        d => return Err(invalid(format!("--degree {d}: use 1 or 2"))),
    };
    let boundary = match args.boundary.to_ascii_lowercase().as_str() {
        "neumann" => Boundary::Neumann,
        "dirichlet" => Boundary::Dirichlet,
        b => return Err(invalid(format!("--boundary {b}: use neumann or dirichlet"))),
    };
    // `--max-memory` as given; by default half the available memory, leaving room for the
    // mesh extraction that follows the solve.
    let limit = memory::limit();
    let max_memory = Some(match limit.source {
        memory::LimitSource::Set => limit.bytes,
        _ => limit.bytes / 2,
    });
    let t0 = Instant::now();
    let bar = stages(if args.trim.is_some() { 5 } else { 4 });
    bar.set_message("reading");
    let cloud = read_points(&args.points)?;
    bar.inc(1);
    bar.set_message("normals");
    let (normals, report) = match cloud.normals() {
        Some(n) => (n.to_vec(), super::normals::NormalsReport { estimated: false, oriented: None }),
        None => estimate(&args.points, &cloud, args.k, Orient::Mst)?,
    };
    bar.inc(1);
    bar.set_message("screened Poisson");
    let params = PoissonParams {
        depth: args.depth,
        degree,
        screening: args.screening,
        boundary,
        max_memory,
        ..PoissonParams::default()
    };
    let rec = reconstruct(cloud.positions(), &normals, &params).map_err(named(&args.points))?;
    bar.inc(1);
    let (mesh, density) = match args.trim {
        Some(q) => {
            bar.set_message("trimming");
            let t =
                trim(&rec.mesh, &rec.density, &TrimParams { quantile: q, ..TrimParams::default() })
                    .map_err(named(&args.points))?;
            bar.inc(1);
            (t.mesh, t.density)
        }
        None => (rec.mesh.clone(), rec.density.clone()),
    };
    bar.set_message("writing");
    let is_ply = args
        .out
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("ply"));
    if is_ply {
        write_values(&args.out, &[Column { name: "density", values: &density }], Some(&mesh))?;
    } else {
        crate::output::write_mesh(&args.out, &mesh)?;
    }
    bar.inc(1);
    bar.finish_and_clear();
    let topo = mesh.topology();
    if args.json {
        let json = serde_json::json!({
            "points": args.points,
            "count": cloud.len(),
            "normals": super::normals::report_json(&report),
            "notes": rec.notes,
            "depth": rec.depth,
            "depth_asked": args.depth,
            "iso": rec.iso,
            "memory_estimate_bytes": rec.memory_estimate,
            "vertices": mesh.n_vertices(),
            "faces": mesh.n_faces(),
            "closed": topo.is_closed(),
            "edge_manifold": topo.is_edge_manifold(),
            "genus": topo.genus(),
            "out": args.out,
            "seconds": t0.elapsed().as_secs_f64(),
        });
        println!("{}", serde_json::to_string_pretty(&json).map_err(CliError::json)?);
        return Ok(());
    }
    println!("{}: {} points, {}", args.points.display(), cloud.len(), describe(&report));
    for note in &rec.notes {
        println!("note: {note}");
    }
    println!(
        "depth {} (asked {}), iso {:.4}, memory estimate {} MB; {} vertices, {} faces, closed {}, edge-manifold {}, genus {} -> {} ({:.2} s)",
        rec.depth,
        args.depth,
        rec.iso,
        rec.memory_estimate >> 20,
        mesh.n_vertices(),
        mesh.n_faces(),
        topo.is_closed(),
        topo.is_edge_manifold(),
        topo.genus().map_or("-".to_string(), |g| g.to_string()),
        args.out.display(),
        t0.elapsed().as_secs_f64()
    );
    Ok(())
}
