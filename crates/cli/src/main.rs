//! The `meridian` command-line tool.
//!
//! Conventions every subcommand follows: a failure exits non-zero with one line on stderr naming
//! the file and what is wrong; point inputs are point clouds (PLY, OBJ, `.xyz`/`.pts`/`.txt`/`.csv`,
//! `.npy`, or the vertices of any mesh file), whose normals are used when the file has them;
//! per-element results go to `--out FILE` (`.txt`, `.csv`, `.npy`, `.ply`, `.glb`).
#![allow(clippy::print_stdout)]

mod args;
mod cmd;
mod colors;
mod error;
mod input;
mod matrix;
mod orient;
mod output;
mod report;
mod texture;

use clap::{Parser, Subcommand};

/// Meridian geometry processing.
#[derive(Parser)]
#[command(name = "meridian", version, about)]
struct Cli {
    /// Memory the command may use (e.g. `512M`, `8G`; default: the memory available). Commands
    /// whose memory grows with a number you give (`--grid`, sample counts, `--depth`, ...)
    /// estimate it first and refuse, naming the option to lower, when it would not fit.
    #[arg(long, global = true, value_name = "SIZE", value_parser = parse_memory)]
    max_memory: Option<u64>,
    #[command(subcommand)]
    command: Command,
}

fn parse_memory(text: &str) -> Result<u64, String> {
    meridian_mesh_core::memory::parse_size("--max-memory", text).map_err(|e| e.to_string())
}

/// One variant per subcommand; each lives in `cmd/<name>.rs` with its `Args` and `run`.
#[derive(Subcommand)]
enum Command {
    /// Print counts, topology and measures of a mesh file.
    Info(cmd::info::Args),
    /// Convert a mesh between formats (by extension).
    Convert(cmd::convert::Args),
    /// Fair (denoise) a mesh (Taubin smoothing by default; energy descent, implicit fairing or Laplacian smoothing).
    Fair(cmd::fair::Args),
    /// Run the built-in demo on procedural shapes and write its results to a folder.
    Demo(cmd::demo::Args),
    /// Geodesic distance from source vertices (heat, exact, hybrid, dijkstra or fmm).
    Geodesic(cmd::geodesic::Args),
    /// Per-vertex curvatures: `gaussian mean k1 k2` (integrated angle defect, mean, principal).
    Curvature(cmd::curvature::Args),
    /// Inside/outside classification of points or a grid (winding numbers, rays).
    Inside(cmd::inside::Args),
    /// Sample points on a surface: uniform by area or blue noise.
    Sample(cmd::sample::Args),
    /// Closest points and (signed) distances from query points to a mesh.
    Distance(cmd::distance::Args),
    /// Flatten a disk-like mesh: UVs (Tutte, harmonic, mean-value, LSCM, spectral) and distortion.
    Param(cmd::param::Args),
    /// Rigidly register a source mesh or point set onto a target (ICP).
    Register(cmd::register::Args),
    /// DeepSDF: `train` a network on meshes, `mesh` a shape, `interpolate` codes, keep-genus `path`.
    Sdf(cmd::sdf::Args),
    /// Estimate and orient point normals (PCA, then MST + winding number or a viewpoint).
    Normals(cmd::normals::Args),
    /// Screened Poisson surface reconstruction of a point set (normals estimated when absent).
    Reconstruct(cmd::reconstruct::Args),
    /// Deform a mesh by moving handle vertices (harmonic, biharmonic, triharmonic, ARAP).
    Deform(cmd::deform::Args),
    /// Pose a mesh by a skeleton: bone weights (bounded biharmonic, harmonic), LBS or DQS.
    Skin(cmd::skin::Args),
    /// Apply a 4×4 matrix, or a scale, rotation and translation, to a mesh or a point cloud.
    Transform(cmd::transform::Args),
    /// Draw a mesh to a PNG: plain, by values or curvature with isolines, or a UV checkerboard.
    Render(cmd::render::Args),
    /// Isotropic remeshing to a target edge length or face count, keeping creases and boundaries.
    Remesh(cmd::remesh::Args),
    /// Close the holes of a mesh (boundary loops up to --max-edges): triangulate, refine, fair.
    FillHoles(cmd::fill_holes::Args),
    /// Decimate a mesh (quadric error, keeping boundaries and UV seams); optionally write a progressive mesh.
    Simplify(cmd::simplify::Args),
    /// Extract a level of a progressive mesh (from `simplify --progressive`) at a face count.
    Refine(cmd::refine::Args),
}

fn main() {
    // Negative numbers after a space, one-line usage errors (args.rs).
    let cli: Cli = args::parse();
    // Memory refusals name this CLI's option for raising the limit.
    meridian_mesh_core::memory::set_limit_knob("--max-memory");
    if let Some(bytes) = cli.max_memory {
        meridian_mesh_core::memory::set_limit(bytes);
    }
    let result = match cli.command {
        Command::Info(args) => cmd::info::run(&args),
        Command::Convert(args) => cmd::convert::run(&args),
        Command::Fair(args) => cmd::fair::run(&args),
        Command::Demo(args) => cmd::demo::run(&args),
        Command::Geodesic(args) => cmd::geodesic::run(&args),
        Command::Curvature(args) => cmd::curvature::run(&args),
        Command::Inside(args) => cmd::inside::run(&args),
        Command::Sample(args) => cmd::sample::run(&args),
        Command::Distance(args) => cmd::distance::run(&args),
        Command::Param(args) => cmd::param::run(&args),
        Command::Register(args) => cmd::register::run(&args),
        Command::Sdf(args) => cmd::sdf::run(&args),
        Command::Normals(args) => cmd::normals::run(&args),
        Command::Reconstruct(args) => cmd::reconstruct::run(&args),
        Command::Deform(args) => cmd::deform::run(&args),
        Command::Skin(args) => cmd::skin::run(&args),
        Command::Transform(args) => cmd::transform::run(&args),
        Command::Render(args) => cmd::render::run(&args),
        Command::Remesh(args) => cmd::remesh::run(&args),
        Command::FillHoles(args) => cmd::fill_holes::run(&args),
        Command::Simplify(args) => cmd::simplify::run(&args),
        Command::Refine(args) => cmd::refine::run(&args),
    };
    if let Err(e) = result {
        eprintln!("meridian: {e}");
        std::process::exit(e.exit_code());
    }
}
