//! `meridian refine PM --faces N --out OUT`: the mesh of a progressive mesh (written by
//! `meridian simplify --progressive`) at a face count between its base and its full mesh,
//! measured against the full mesh.

use std::path::{Path, PathBuf};

use meridian_remeshing::{QualityReport, progressive};
use serde::Serialize;

use super::simplify::{Quality, remesh_error};
use crate::error::{CliError, CliResult};
use crate::output;

/// Arguments of `meridian refine`.
#[derive(clap::Args)]
pub struct Args {
    /// Progressive mesh file.
    pub input: PathBuf,
    /// Face count: the finest level with at most this many faces (from the base's count to
    /// the full mesh's).
    #[arg(long)]
    pub faces: usize,
    /// Output mesh (format from the extension).
    #[arg(long)]
    pub out: PathBuf,
    /// Print the summary as one JSON object.
    #[arg(long)]
    pub json: bool,
}

#[derive(Serialize)]
struct Summary<'a> {
    input: &'a Path,
    output: &'a Path,
    base_faces: usize,
    full_faces: usize,
    vertices_after: usize,
    /// `faces_before` is the full mesh's count: distances are to the full mesh.
    #[serde(flatten)]
    quality: Quality,
}

/// Runs `meridian refine`.
pub fn run(args: &Args) -> CliResult {
    let fail = remesh_error(&args.input);
    let pm = progressive::read(&args.input).map_err(fail)?;
    let mesh = pm.mesh_at(args.faces).map_err(remesh_error(&args.input))?;
    output::write_mesh(&args.out, &mesh)?;
    let full = pm.mesh_at(pm.n_full_faces()).map_err(remesh_error(&args.input))?;
    let q = QualityReport::measure(&full, &mesh).map_err(remesh_error(&args.input))?;
    let summary = Summary {
        input: &args.input,
        output: &args.out,
        base_faces: pm.n_base_faces(),
        full_faces: pm.n_full_faces(),
        vertices_after: mesh.n_vertices(),
        quality: Quality::from(&q),
    };
    if args.json {
        println!("{}", serde_json::to_string_pretty(&summary).map_err(CliError::json)?);
        return Ok(());
    }
    println!(
        "{}: progressive mesh of {} to {} faces; level with {} faces (against the full mesh):",
        args.input.display(),
        summary.base_faces,
        summary.full_faces,
        mesh.n_faces()
    );
    summary.quality.print();
    println!("wrote {}", args.out.display());
    Ok(())
}
