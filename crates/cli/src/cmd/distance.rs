//! `meridian distance MESH POINTS --out FILE [--unsigned]`: closest points and distances.
//!
//! One row per query: `face cx cy cz distance` (closest face, closest point, distance). The
//! distance is signed (negative inside, libigl's convention, by angle-weighted pseudo-normals)
//! when the mesh is closed, unsigned when it is open or with `--unsigned`.

use std::path::PathBuf;

use meridian_mesh_core::io::points::read_points;
use meridian_mesh_core::io::values::{Column, write_values};
use meridian_mesh_core::spatial::{MeshBvh, SignedDistance};
use meridian_mesh_core::{MeshError, io};

use crate::error::CliResult;

/// Arguments of `meridian distance`.
#[derive(clap::Args)]
pub struct Args {
    /// Input mesh (.obj, .ply, .off, .stl, .glb).
    pub mesh: PathBuf,
    /// Query points (.txt, .csv, .xyz, .npy, or a mesh file's vertices).
    pub points: PathBuf,
    /// Output file (.txt, .csv or .npy), rows `face cx cy cz distance`.
    #[arg(long)]
    pub out: PathBuf,
    /// Unsigned distances even for a closed mesh.
    #[arg(long)]
    pub unsigned: bool,
}

/// Runs the command.
pub fn run(args: &Args) -> CliResult {
    let mesh = io::read(&args.mesh)?;
    let queries = read_points(&args.points)?.points;
    let in_points =
        |e: MeshError| MeshError::InvalidArgument(format!("{}: {e}", args.points.display()));
    let signed = if args.unsigned { None } else { SignedDistance::new(&mesh).ok() };
    let (closest, distance, kind) = match &signed {
        Some(sd) => {
            let r = sd.signed_distances(&queries).map_err(in_points)?;
            (
                r.iter().map(|s| s.closest).collect::<Vec<_>>(),
                r.iter().map(|s| s.distance).collect(),
                "signed",
            )
        }
        None => {
            let c = MeshBvh::new(&mesh).closest_points(&queries, None).map_err(in_points)?;
            // No limit: every query has a closest point.
            let c: Vec<_> = c.into_iter().flatten().collect();
            let d: Vec<f64> = c.iter().map(|c| c.distance_squared.sqrt()).collect();
            (c, d, if args.unsigned { "unsigned" } else { "unsigned (the mesh is not closed)" })
        }
    };
    let face: Vec<f64> = closest.iter().map(|c| f64::from(c.face)).collect();
    let coord = |k: usize| closest.iter().map(|c| c.point[k]).collect::<Vec<f64>>();
    let (cx, cy, cz) = (coord(0), coord(1), coord(2));
    let columns = [
        Column { name: "face", values: &face },
        Column { name: "cx", values: &cx },
        Column { name: "cy", values: &cy },
        Column { name: "cz", values: &cz },
        Column { name: "distance", values: &distance },
    ];
    write_values(&args.out, &columns, None)?;
    println!("{} {kind} distances written to {}", queries.len(), args.out.display());
    Ok(())
}
