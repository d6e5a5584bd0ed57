//! `meridian geodesic`: geodesic distance from source vertices, one value per vertex.

use std::path::PathBuf;

use meridian_geodesics::{
    ExactGeodesics, ExactParams, GeodesicsError, HeatParams, HeatSolver, SurfacePoint,
    dijkstra_distance, fmm_distance,
};
use meridian_mesh_core::io::{self, values::Column};

use crate::error::{CliError, CliResult};

/// Which distance to compute.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Method {
    /// The heat method (Crane et al. 2013): fast, smooth, approximate.
    Heat,
    /// Exact polyhedral distances (window propagation).
    Exact,
    /// Heat method on nearly flat patches, exact propagation along sharp creases.
    Hybrid,
    /// Shortest paths along edges.
    Dijkstra,
    /// Fast marching (Kimmel & Sethian 1998).
    Fmm,
}

/// Arguments of `meridian geodesic`.
#[derive(clap::Args)]
pub struct Args {
    /// The mesh file.
    pub mesh: PathBuf,
    /// Source vertices, comma-separated (0-based).
    #[arg(long, value_delimiter = ',', required = true)]
    pub source: Vec<u32>,
    /// The method.
    #[arg(long, value_enum, default_value = "exact")]
    pub method: Method,
    /// Output file: `.txt`, `.csv`, `.npy`, `.ply` or `.glb` (coloured by distance).
    /// Unreachable vertices get `inf`.
    #[arg(long)]
    pub out: PathBuf,
}

/// Runs the subcommand.
pub fn run(args: &Args) -> CliResult {
    let mesh = io::read(&args.mesh)?;
    let in_file = |source: GeodesicsError| CliError::Geodesics { path: args.mesh.clone(), source };
    let d = match args.method {
        Method::Exact => {
            let sources: Vec<SurfacePoint> =
                args.source.iter().map(|&v| SurfacePoint::Vertex(v)).collect();
            ExactGeodesics::new(&mesh)
                .and_then(|ex| ex.propagate(&sources, &ExactParams::default()))
                .map_err(in_file)?
                .into_distances()
        }
        Method::Dijkstra => dijkstra_distance(&mesh, &args.source).map_err(in_file)?,
        Method::Fmm => fmm_distance(&mesh, &args.source).map_err(in_file)?,
        Method::Heat => {
            let sources: Vec<SurfacePoint> =
                args.source.iter().map(|&v| SurfacePoint::Vertex(v)).collect();
            HeatSolver::new(&mesh, &HeatParams::default())
                .and_then(|s| s.distance(&sources))
                .map_err(in_file)?
        }
        Method::Hybrid => {
            return Err(in_file(GeodesicsError::InvalidParameter {
                name: "method",
                reason: "the crease-aware hybrid is not built yet; use heat or exact".into(),
            }));
        }
    };
    io::values::write_values(&args.out, &[Column { name: "distance", values: &d }], Some(&mesh))?;
    Ok(())
}
