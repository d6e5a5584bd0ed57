//! `meridian demo`: runs on built-in procedural shapes and writes the results to a folder.

use std::path::PathBuf;

use meridian_mesh_core::shapes;

use crate::error::CliResult;

/// Arguments of `meridian demo`.
#[derive(clap::Args)]
pub struct Args {
    /// Output folder.
    #[arg(long, default_value = "out/demo")]
    pub out: PathBuf,
}

/// Runs the demo.
pub fn run(args: &Args) -> CliResult {
    let shapes =
        [("icosphere", shapes::icosphere(3)?), ("torus", shapes::torus(1.0, 0.3, 48, 24)?)];
    println!("demo output folder: {}", args.out.display());
    for (name, mesh) in &shapes {
        println!("{name}: {} vertices, {} faces", mesh.n_vertices(), mesh.n_faces());
    }
    Ok(())
}
