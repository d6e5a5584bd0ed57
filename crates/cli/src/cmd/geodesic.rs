//! `meridian geodesic`: geodesic distance from source vertices, one value per vertex.

use std::path::PathBuf;

use meridian_geodesics::{
    ExactGeodesics, ExactParams, GeodesicsError, HeatParams, HeatSolver, HybridParams,
    HybridSolver, SurfacePoint, dijkstra_distance, fmm_distance,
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
    /// Hybrid only: dihedral angle in degrees above which an edge is a crease (a barrier).
    #[arg(long, default_value_t = 60.0)]
    pub crease_angle: f64,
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
            let sources: Vec<SurfacePoint> =
                args.source.iter().map(|&v| SurfacePoint::Vertex(v)).collect();
            let params = HybridParams { crease_angle: args.crease_angle, ..Default::default() };
            HybridSolver::new(&mesh, &params).and_then(|s| s.distance(&sources)).map_err(in_file)?
        }
    };
    io::values::write_values(&args.out, &[Column { name: "distance", values: &d }], Some(&mesh))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    #[test]
    fn hybrid_writes_one_distance_per_vertex() {
        let dir = std::env::temp_dir().join(format!("meridian-geodesic-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let cube = meridian_mesh_core::subdivide::midpoint_n(
            &meridian_mesh_core::shapes::cube().unwrap(),
            2,
        )
        .unwrap();
        let mesh_path = dir.join("cube.off");
        io::write(&mesh_path, &cube).unwrap();
        let out = dir.join("d.txt");
        let mut args = Args {
            mesh: mesh_path,
            source: vec![0],
            method: Method::Hybrid,
            crease_angle: 30.0,
            out: out.clone(),
        };
        run(&args).unwrap();
        let text = std::fs::read_to_string(&out).unwrap();
        let values: Vec<f64> = text
            .lines()
            .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
            .map(|l| l.trim().parse().unwrap())
            .collect();
        assert_eq!(values.len(), cube.n_vertices());
        assert_eq!(values[0], 0.0);
        assert!(values.iter().all(|v| v.is_finite() && *v >= 0.0));
        args.crease_angle = 200.0;
        assert!(matches!(run(&args), Err(CliError::Geodesics { .. })));
        std::fs::remove_dir_all(&dir).ok();
    }
}
