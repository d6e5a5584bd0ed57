//! `meridian convert IN --out OUT` (or `convert IN OUT`): reads a mesh in one format and writes
//! it in another, keeping UVs with their seams, normals and colours wherever the output format
//! can store them (and saying on stderr what it cannot).

use std::path::PathBuf;

use serde::Serialize;

use crate::error::{CliError, CliResult};
use crate::output::{self, attribute_names};

/// Arguments of `meridian convert`.
#[derive(clap::Args)]
pub struct Args {
    /// Input mesh file.
    pub input: PathBuf,
    /// Output mesh file (the older positional form of `--out`).
    #[arg(conflicts_with = "out", value_name = "OUTPUT")]
    pub output: Option<PathBuf>,
    /// Output mesh file; the format follows its extension.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print the summary as one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// What `convert` did, the JSON of `--json`.
#[derive(Serialize)]
struct Summary<'a> {
    input: &'a std::path::Path,
    output: &'a std::path::Path,
    vertices: usize,
    faces: usize,
    /// Entries of the UV table (0 without UVs).
    uvs: usize,
    /// Welded edges where the UVs are discontinuous.
    uv_seam_edges: usize,
    attributes: Vec<&'static str>,
}

/// Converts the file.
pub fn run(args: &Args) -> CliResult {
    let out = args.out.as_ref().or(args.output.as_ref()).ok_or_else(|| {
        CliError::Usage("convert: give the output file (`--out OUT`, or `convert IN OUT`)".into())
    })?;
    let mesh = output::read_seamed(&args.input)?;
    output::write_seamed(out, &mesh)?;
    let summary = Summary {
        input: &args.input,
        output: out,
        vertices: mesh.mesh().n_vertices(),
        faces: mesh.mesh().n_faces(),
        uvs: mesh.uvs().map_or(0, |u| u.values().len()),
        uv_seam_edges: mesh.uv_seam_edges().len(),
        attributes: attribute_names(&mesh),
    };
    if args.json {
        println!("{}", serde_json::to_string_pretty(&summary).map_err(CliError::json)?);
    } else {
        println!(
            "{} -> {}: {} vertices, {} faces, {} UVs ({} seam edges), attributes: {}",
            args.input.display(),
            out.display(),
            summary.vertices,
            summary.faces,
            summary.uvs,
            summary.uv_seam_edges,
            if summary.attributes.is_empty() {
                "none".into()
            } else {
                summary.attributes.join(", ")
            }
        );
    }
    Ok(())
}
