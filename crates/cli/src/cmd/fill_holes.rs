//! `meridian fill-holes MESH [--max-edges N] --out OUT`: closes the boundary loops of at most N
//! edges (Liepa 2003: minimum-weight triangulation, refinement, bi-Laplacian fairing) and says
//! what happened to each loop.

use std::path::PathBuf;

use meridian_mesh_core::io;
use meridian_remeshing::holes::{FillParams, HoleOutcome, SkipReason, fill_holes};

use crate::error::{CliError, CliResult};

/// Arguments of `meridian fill-holes`.
#[derive(clap::Args)]
pub struct Args {
    /// Input mesh (edge-manifold, consistently oriented).
    pub input: PathBuf,
    /// Output mesh (format from the extension; input vertices keep their indices).
    #[arg(long)]
    pub out: PathBuf,
    /// Loops with more edges stay open (the real boundaries of an open surface).
    #[arg(long, default_value_t = FillParams::default().max_edges)]
    pub max_edges: usize,
    /// Keep the coarse triangulation of each hole (no refinement, no fairing).
    #[arg(long)]
    pub coarse: bool,
    /// Print the summary as one JSON object.
    #[arg(long)]
    pub json: bool,
}

fn outcome_text(o: &HoleOutcome, max_edges: usize) -> String {
    match o {
        HoleOutcome::Filled { faces, new_vertices } => {
            format!("filled: {faces} faces, {new_vertices} new vertices")
        }
        HoleOutcome::Skipped(SkipReason::TooLarge) => {
            format!("kept open: more than --max-edges {max_edges} edges")
        }
        HoleOutcome::Skipped(SkipReason::NotSimple { vertex }) => {
            format!("kept open: the loop passes vertex {vertex} twice (split it to fill)")
        }
        HoleOutcome::Skipped(SkipReason::Open) => "kept open: the loop does not close".into(),
        HoleOutcome::Skipped(SkipReason::ExistingEdges) => {
            "kept open: every triangulation repeats an existing edge".into()
        }
        HoleOutcome::Skipped(_) => "kept open".into(),
    }
}

/// Runs `meridian fill-holes`.
pub fn run(args: &Args) -> CliResult {
    let mesh = io::read(&args.input)?;
    let params = FillParams { max_edges: args.max_edges, refine: !args.coarse, fair: !args.coarse };
    let out = fill_holes(&mesh, &params).map_err(CliError::algorithm(&args.input))?;
    io::write(&args.out, &out.mesh)?;
    let r = &out.report;
    let closed = out.mesh.topology().is_closed();
    if args.json {
        let holes: Vec<_> = out
            .holes
            .iter()
            .map(|h| {
                serde_json::json!({
                    "edges": h.edges,
                    "first_vertex": h.first_vertex,
                    "filled": matches!(h.outcome, HoleOutcome::Filled { .. }),
                    "outcome": outcome_text(&h.outcome, args.max_edges),
                })
            })
            .collect();
        let json = serde_json::json!({
            "input": args.input,
            "output": args.out,
            "loops": out.holes.len(),
            "filled": out.filled(),
            "closed": closed,
            "faces_before": r.faces_before,
            "faces_after": r.faces_after,
            "min_angle_after_deg": r.min_angle,
            "share_below_10deg_after": r.share_below_10,
            "hausdorff": r.hausdorff,
            "holes": holes,
        });
        println!("{}", serde_json::to_string_pretty(&json).map_err(CliError::json)?);
        return Ok(());
    }
    println!(
        "{}: {} boundary loop(s), {} filled; {} → {} faces; {}",
        args.input.display(),
        out.holes.len(),
        out.filled(),
        r.faces_before,
        r.faces_after,
        if closed { "closed" } else { "still open" }
    );
    for (i, h) in out.holes.iter().enumerate() {
        println!(
            "  loop {i}: {} edges (vertex {}): {}",
            h.edges,
            h.first_vertex,
            outcome_text(&h.outcome, args.max_edges)
        );
    }
    println!("min angle after: {:.3}°, Hausdorff to the input: {:.6e}", r.min_angle, r.hausdorff);
    println!("wrote {}", args.out.display());
    Ok(())
}
