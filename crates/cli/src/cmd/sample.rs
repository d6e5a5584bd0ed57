//! `meridian sample MESH N [--blue-noise] [--seed S] --out FILE`: points on a surface.
//!
//! Uniform by area, or blue noise by sample elimination (exactly `N` points). `.ply` output is a
//! point cloud with the normal of each point's face; `.txt`, `.csv` and `.npy` get rows `x y z`.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use meridian_mesh_core::io::values::{Column, write_values};
use meridian_mesh_core::sampling::{
    BlueNoiseTarget, SurfaceSample, sample_blue_noise, sample_uniform,
};
use meridian_mesh_core::{MeshError, TriMesh, geometry, io, memory};

use crate::error::{CliError, CliResult};

/// Arguments of `meridian sample`.
#[derive(clap::Args)]
pub struct Args {
    /// Input mesh (.obj, .ply, .off, .stl, .glb).
    pub mesh: PathBuf,
    /// Number of points.
    pub n: usize,
    /// Blue-noise (Poisson-disk) points instead of uniform random ones.
    #[arg(long)]
    pub blue_noise: bool,
    /// Random seed (the output is a function of mesh, N and seed).
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Output file: .ply (points with normals), .txt, .csv or .npy (rows x y z).
    #[arg(long)]
    pub out: PathBuf,
    /// Print the summary as one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// Runs the command.
pub fn run(args: &Args) -> CliResult {
    if args.n == 0 {
        return Err(CliError::Usage("the number of points N must be at least 1, got 0".into()));
    }
    // The samples, their columns and the text written (the samplers check their own arrays).
    memory::MemoryNeed::new(format!("{} samples and their output", args.n), "lower N")
        .items(args.n as u128, 160)
        .check()?;
    let mesh = io::read(&args.mesh)?;
    let in_mesh = |e: MeshError| CliError::algorithm(&args.mesh)(e);
    let samples = if args.blue_noise {
        sample_blue_noise(&mesh, BlueNoiseTarget::Count(args.n), args.seed).map_err(in_mesh)?
    } else {
        sample_uniform(&mesh, args.n, args.seed).map_err(in_mesh)?
    };
    let is_ply = args
        .out
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("ply"));
    if is_ply {
        write_point_ply(&args.out, &mesh, &samples)?;
    } else {
        let col = |k: usize| samples.iter().map(|s| s.point[k]).collect::<Vec<f64>>();
        let (x, y, z) = (col(0), col(1), col(2));
        let columns = [
            Column { name: "x", values: &x },
            Column { name: "y", values: &y },
            Column { name: "z", values: &z },
        ];
        write_values(&args.out, &columns, None)?;
    }
    if args.json {
        let json = serde_json::json!({
            "mesh": args.mesh,
            "points": samples.len(),
            "blue_noise": args.blue_noise,
            "seed": args.seed,
            "out": args.out,
        });
        println!("{}", serde_json::to_string_pretty(&json).map_err(CliError::json)?);
    } else {
        println!("{} points written to {}", samples.len(), args.out.display());
    }
    Ok(())
}

/// An ASCII PLY point cloud with per-point normals (the sampled face's normal).
fn write_point_ply(path: &Path, mesh: &TriMesh, samples: &[SurfaceSample]) -> CliResult {
    let normals = geometry::face_normals(mesh);
    let mut s = String::with_capacity(64 * samples.len() + 256);
    s.push_str("ply\nformat ascii 1.0\ncomment meridian sample\n");
    let _ = writeln!(s, "element vertex {}", samples.len());
    s.push_str("property double x\nproperty double y\nproperty double z\n");
    s.push_str("property double nx\nproperty double ny\nproperty double nz\nend_header\n");
    for p in samples {
        let n = normals[p.face as usize];
        let _ = writeln!(s, "{} {} {} {} {} {}", p.point.x, p.point.y, p.point.z, n.x, n.y, n.z);
    }
    std::fs::write(path, s).map_err(|source| MeshError::Io { path: path.to_path_buf(), source })?;
    Ok(())
}
