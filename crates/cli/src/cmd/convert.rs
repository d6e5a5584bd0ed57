//! `meridian convert IN OUT`: reads a mesh in one format and writes it in another.

use std::path::PathBuf;

use meridian_mesh_core::io;

use crate::error::CliResult;

/// Arguments of `meridian convert`.
#[derive(clap::Args)]
pub struct Args {
    /// Input mesh file.
    pub input: PathBuf,
    /// Output mesh file; the format follows its extension.
    pub output: PathBuf,
}

/// Converts the file.
pub fn run(args: &Args) -> CliResult {
    let mesh = io::read(&args.input)?;
    io::write(&args.output, &mesh)?;
    println!(
        "{} -> {}: {} vertices, {} faces",
        args.input.display(),
        args.output.display(),
        mesh.n_vertices(),
        mesh.n_faces()
    );
    Ok(())
}
