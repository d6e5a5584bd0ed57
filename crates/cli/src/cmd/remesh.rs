//! `meridian remesh MESH --edge-length L | --faces N [--features DEG] [--iterations K] --out OUT`:
//! isotropic remeshing (Botsch & Kobbelt 2004) towards equilateral triangles of edge length L,
//! keeping creases and boundaries, and the quality report before and after.

use std::path::PathBuf;

use meridian_mesh_core::io;
use meridian_remeshing::isotropic::{IsotropicParams, Target, isotropic_remesh};

use crate::error::{CliError, CliResult};

/// Arguments of `meridian remesh`.
#[derive(clap::Args)]
pub struct Args {
    /// Input mesh (edge-manifold, consistently oriented; boundaries are kept).
    pub input: PathBuf,
    /// Output mesh (format from the extension).
    #[arg(long)]
    pub out: PathBuf,
    /// Target edge length, in the units of the mesh.
    #[arg(long, conflicts_with = "faces", required_unless_present = "faces")]
    pub edge_length: Option<f64>,
    /// Target face count (converted to an edge length through the surface area).
    #[arg(long)]
    pub faces: Option<usize>,
    /// Keep edges whose faces' normals differ by more than DEG degrees (0 to 180; default 30,
    /// as PyMeshLab); `--features off` keeps only the boundary.
    #[arg(long, value_name = "DEG", default_value = "30")]
    pub features: String,
    /// Split–collapse–flip–smooth–project rounds.
    #[arg(long, default_value_t = 10)]
    pub iterations: usize,
    /// Print the summary as one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// Runs `meridian remesh`.
pub fn run(args: &Args) -> CliResult {
    let feature_angle = match args.features.as_str() {
        "off" | "none" => None,
        s => Some(s.parse::<f64>().map_err(|_| {
            CliError::Usage(format!(
                "--features: `{s}` is not an angle in degrees (give 0 to 180, or `off`)"
            ))
        })?),
    };
    let target = match (args.edge_length, args.faces) {
        (Some(l), _) => Target::EdgeLength(l),
        (None, Some(n)) => Target::Faces(n),
        (None, None) => {
            return Err(CliError::Usage("remesh: give --edge-length L or --faces N".into()));
        }
    };
    let mesh = io::read(&args.input)?;
    let params =
        IsotropicParams { target, iterations: args.iterations, feature_angle, measure: true };
    let out = isotropic_remesh(&mesh, &params).map_err(CliError::algorithm(&args.input))?;
    io::write(&args.out, &out.mesh)?;
    let r = out.quality.as_ref().ok_or_else(|| CliError::Usage("no quality measured".into()))?;
    if args.json {
        let json = serde_json::json!({
            "input": args.input,
            "output": args.out,
            "edge_length": out.edge_length,
            "iterations": args.iterations,
            "feature_angle_deg": feature_angle,
            "feature_edges": out.feature_edges,
            "faces_before": r.faces_before,
            "faces_after": r.faces_after,
            "min_angle_before_deg": r.min_angle_before,
            "min_angle_after_deg": r.min_angle,
            "share_below_10deg_before": r.share_below_10_before,
            "share_below_10deg_after": r.share_below_10,
            "hausdorff": r.hausdorff,
            "mean_distance": r.mean_distance,
        });
        println!("{}", serde_json::to_string_pretty(&json).map_err(CliError::json)?);
        return Ok(());
    }
    println!(
        "{}: remeshed to edge length {:.6} ({} iterations, {} feature/boundary edges kept)",
        args.input.display(),
        out.edge_length,
        args.iterations,
        out.feature_edges
    );
    crate::cmd::simplify::Quality::from(r).print();
    println!("wrote {}", args.out.display());
    Ok(())
}
