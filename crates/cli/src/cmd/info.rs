//! `meridian info FILE`: counts, topology, measures and attributes (UVs with their seams,
//! normals, colours) of a mesh file, or the count,
//! attributes and bounding box of a point cloud (a point file, or a mesh file without faces).

use std::path::PathBuf;

use crate::error::CliResult;
use crate::input::{SeamedShape, read_seamed_shape};
use crate::report::{CloudReport, MeshReport};

/// Arguments of `meridian info`.
#[derive(clap::Args)]
pub struct Args {
    /// The mesh file (OBJ, PLY, OFF, STL, glTF/GLB) or point cloud (PLY, OBJ, XYZ, PTS, TXT,
    /// CSV, NPY).
    pub file: PathBuf,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
}

/// Reads the file and prints its report.
pub fn run(args: &Args) -> CliResult {
    let (json, table) = match read_seamed_shape(&args.file)? {
        SeamedShape::Mesh(mesh) => {
            let r = MeshReport::seamed(&mesh);
            (serde_json::to_string_pretty(&r), r.table())
        }
        SeamedShape::Cloud(cloud) => {
            let r = CloudReport::new(&cloud);
            (serde_json::to_string_pretty(&r), r.table())
        }
    };
    if args.json {
        println!("{}", json.map_err(crate::error::CliError::json)?);
    } else {
        println!("{}", args.file.display());
        print!("{table}");
    }
    Ok(())
}
