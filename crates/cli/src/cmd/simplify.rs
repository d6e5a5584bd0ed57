//! `meridian simplify MESH --faces N | --ratio R [--max-error E] --out OUT [--progressive PM]`:
//! quadric-error decimation (Garland & Heckbert) that keeps boundaries, UV seams and the
//! texture (attribute quadrics over the file's per-corner UVs and normals), optionally writing
//! the collapse sequence as a progressive mesh for `meridian refine`; prints the faces before
//! and after, the distances to the input and the triangle angles.

use std::path::{Path, PathBuf};

use meridian_remeshing::{
    DecimateParams, ProgressiveMesh, QualityReport, RemeshError, progressive,
};
use serde::Serialize;

use crate::error::{CliError, CliResult};
use crate::output;

/// Arguments of `meridian simplify`.
#[derive(clap::Args)]
#[command(group(clap::ArgGroup::new("target").required(true).args(["faces", "ratio"])))]
pub struct Args {
    /// Input mesh.
    pub input: PathBuf,
    /// Target face count (fewer than the input's).
    #[arg(long)]
    pub faces: Option<usize>,
    /// Target as a share of the input's faces, in (0, 1).
    #[arg(long)]
    pub ratio: Option<f64>,
    /// Stop before a collapse whose RMS distance to its quadric's planes exceeds this (mesh
    /// units); the face target may then not be reached.
    #[arg(long)]
    pub max_error: Option<f64>,
    /// Output mesh (format from the extension).
    #[arg(long)]
    pub out: PathBuf,
    /// Also write the progressive mesh (base mesh + vertex splits back to the input) here.
    #[arg(long, value_name = "PM")]
    pub progressive: Option<PathBuf>,
    /// Print the summary as one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// The measures `simplify` and `refine` print, the JSON keys of `--json`.
#[derive(Serialize)]
pub(crate) struct Quality {
    faces_before: usize,
    faces_after: usize,
    hausdorff: f64,
    mean_distance: f64,
    rms_distance: f64,
    min_angle_deg: f64,
    min_angle_before_deg: f64,
    share_below_10_deg: f64,
    share_below_10_deg_before: f64,
    degenerate: usize,
}

impl From<&QualityReport> for Quality {
    fn from(q: &QualityReport) -> Self {
        Self {
            faces_before: q.faces_before,
            faces_after: q.faces_after,
            hausdorff: q.hausdorff,
            mean_distance: q.mean_distance,
            rms_distance: q.rms_distance,
            min_angle_deg: q.min_angle,
            min_angle_before_deg: q.min_angle_before,
            share_below_10_deg: q.share_below_10,
            share_below_10_deg_before: q.share_below_10_before,
            degenerate: q.degenerate,
        }
    }
}

impl Quality {
    /// The table both verbs print.
    pub(crate) fn print(&self) {
        println!("{:<28} {:>12} {:>12}", "", "before", "after");
        println!("{:<28} {:>12} {:>12}", "faces", self.faces_before, self.faces_after);
        println!(
            "{:<28} {:>12.4} {:>12.4}",
            "min angle (deg)", self.min_angle_before_deg, self.min_angle_deg
        );
        println!(
            "{:<28} {:>11.3}% {:>11.3}%",
            "triangles with angle < 10°",
            100.0 * self.share_below_10_deg_before,
            100.0 * self.share_below_10_deg
        );
        println!("Hausdorff distance to the input: {:.6e}", self.hausdorff);
        println!("mean distance to the input:      {:.6e}", self.mean_distance);
        println!("RMS distance to the input:       {:.6e}", self.rms_distance);
        if self.degenerate > 0 {
            println!("zero-area triangles: {}", self.degenerate);
        }
    }
}

#[derive(Serialize)]
struct Summary<'a> {
    input: &'a Path,
    output: &'a Path,
    progressive: Option<&'a Path>,
    vertices_after: usize,
    collapses: usize,
    max_quadric_error: f64,
    uv_seam_edges_before: usize,
    uv_seam_edges_after: usize,
    #[serde(flatten)]
    quality: Quality,
}

/// Turns the remeshing crate's error into the CLI's: mesh and file errors keep their own
/// message (which names the file), the others are prefixed with `path`.
pub(crate) fn remesh_error(path: &Path) -> impl FnOnce(RemeshError) -> CliError + '_ {
    move |e| match e {
        RemeshError::Mesh(m) => CliError::Mesh(m),
        e => CliError::algorithm(path)(e),
    }
}

/// Runs `meridian simplify`.
pub fn run(args: &Args) -> CliResult {
    let seamed = output::read_seamed(&args.input)?;
    let n = seamed.mesh().n_faces();
    let target = match (args.faces, args.ratio) {
        (Some(f), _) => f,
        (None, Some(r)) if r > 0.0 && r < 1.0 => ((r * n as f64).round() as usize).max(1),
        (None, r) => {
            return Err(CliError::Usage(format!(
                "simplify: --ratio is {}; give a share of the faces strictly between 0 and 1",
                r.unwrap_or(f64::NAN)
            )));
        }
    };
    let params = DecimateParams {
        max_error: args.max_error.unwrap_or(f64::INFINITY),
        ..DecimateParams::to_faces(target)
    };
    let fail = remesh_error(&args.input);
    let out = match &args.progressive {
        Some(pm_path) => {
            let (pm, out) = ProgressiveMesh::build_seamed(&seamed, &params).map_err(fail)?;
            progressive::write(pm_path, &pm).map_err(remesh_error(pm_path))?;
            out
        }
        None => meridian_remeshing::decimate_seamed(&seamed, &params).map_err(fail)?,
    };
    output::write_seamed(&args.out, &out.mesh)?;
    let q = out.quality.as_ref().ok_or_else(|| CliError::Usage("no quality measured".into()))?;
    let summary = Summary {
        input: &args.input,
        output: &args.out,
        progressive: args.progressive.as_deref(),
        vertices_after: out.mesh.mesh().n_vertices(),
        collapses: out.report.collapses,
        max_quadric_error: out.report.max_quadric_error,
        uv_seam_edges_before: seamed.uv_seam_edges().len(),
        uv_seam_edges_after: out.mesh.uv_seam_edges().len(),
        quality: Quality::from(q),
    };
    if args.json {
        println!("{}", serde_json::to_string_pretty(&summary).map_err(CliError::json)?);
        return Ok(());
    }
    println!(
        "{}: {} faces -> {} ({} collapses, largest quadric error {:.3e})",
        args.input.display(),
        n,
        summary.quality.faces_after,
        summary.collapses,
        summary.max_quadric_error
    );
    if summary.quality.faces_after > target {
        println!("stopped above the target: no collapse within --max-error (or valid) was left");
    }
    summary.quality.print();
    if summary.uv_seam_edges_before > 0 {
        println!(
            "UV seam edges: {} -> {}",
            summary.uv_seam_edges_before, summary.uv_seam_edges_after
        );
    }
    println!("wrote {}", args.out.display());
    if let Some(p) = &args.progressive {
        println!("wrote progressive mesh {}", p.display());
    }
    Ok(())
}
