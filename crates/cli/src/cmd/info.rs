//! `meridian info FILE`: counts, topology and measures of a mesh file.

use std::path::PathBuf;

use meridian_mesh_core::io;

use crate::error::CliResult;
use crate::report::MeshReport;

/// Arguments of `meridian info`.
#[derive(clap::Args)]
pub struct Args {
    /// The mesh file (OBJ, PLY, OFF, STL, glTF/GLB).
    pub file: PathBuf,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
}

/// Reads the file and prints its report.
pub fn run(args: &Args) -> CliResult {
    let mesh = io::read(&args.file)?;
    let report = MeshReport::new(&mesh);
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&report).map_err(crate::error::CliError::json)?
        );
    } else {
        println!("{}", args.file.display());
        print!("{}", report.table());
    }
    Ok(())
}
