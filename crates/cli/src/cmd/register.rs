//! `meridian register SOURCE TARGET [--method point|plane] [--samples N] [--seed S] [--out MOVED]
//! [--json]`: rigid ICP registration of SOURCE onto TARGET.
//!
//! Either input is a mesh (a file with faces: SOURCE is sampled uniformly by area, TARGET is
//! queried by closest point on its triangles) or a point set (`.txt`, `.csv`, `.xyz`, `.npy`, or a
//! mesh file without faces; TARGET normals are read when present, else estimated). The result
//! `transform` maps SOURCE onto TARGET for column vectors, `x′ = T·x`, printed row-major.
//! `--out` writes the moved SOURCE: a mesh in any mesh format, or points as `x y z` rows
//! (`.txt`, `.csv`, `.npy`).

use std::path::{Path, PathBuf};

use meridian_mesh_core::geometry::transform_isometry;
use meridian_mesh_core::io::points::read_points;
use meridian_mesh_core::io::values::{Column, write_values};
use meridian_mesh_core::{MeshError, TriMesh, io};
use meridian_registration::{IcpOptions, Method, Registration, Sampling, Source, Target, register};
use serde::Serialize;

use crate::error::{CliError, CliResult};

/// The error measure.
#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub enum MethodArg {
    /// Point-to-point (Besl and McKay).
    Point,
    /// Point-to-plane (Chen and Medioni).
    Plane,
}

/// Arguments of `meridian register`.
#[derive(clap::Args)]
pub struct Args {
    /// The shape to move (mesh or points).
    pub source: PathBuf,
    /// The shape to move it onto (mesh or points).
    pub target: PathBuf,
    /// Point-to-point or point-to-plane.
    #[arg(long, value_enum, default_value = "plane")]
    pub method: MethodArg,
    /// Samples drawn on a mesh SOURCE.
    #[arg(long, default_value_t = 20_000)]
    pub samples: usize,
    /// Seed of the samples.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Write the moved SOURCE here.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print one JSON object instead of the summary.
    #[arg(long)]
    pub json: bool,
}

/// A mesh file with faces, or a point set.
enum Input {
    Mesh(TriMesh),
    Points(meridian_mesh_core::io::points::PointSet),
}

fn read_input(path: &Path) -> CliResult<Input> {
    let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    if matches!(ext.as_deref(), Some("txt" | "csv" | "xyz" | "npy")) {
        return Ok(Input::Points(read_points(path)?));
    }
    match io::read(path) {
        Ok(m) if m.n_faces() > 0 => Ok(Input::Mesh(m)),
        Ok(_) => Ok(Input::Points(read_points(path)?)),
        Err(e) => match read_points(path) {
            Ok(p) => Ok(Input::Points(p)),
            Err(_) => Err(e.into()),
        },
    }
}

fn named(path: &Path) -> impl Fn(meridian_registration::RegistrationError) -> CliError + '_ {
    move |e| CliError::Mesh(MeshError::InvalidArgument(format!("{}: {e}", path.display())))
}

#[derive(Serialize)]
struct Output<'a> {
    transform: [[f64; 4]; 4],
    #[serde(flatten)]
    registration: &'a Registration,
    degenerate: bool,
    method: Method,
    source_points: usize,
}

/// Runs the command.
pub fn run(args: &Args) -> CliResult {
    let method = match args.method {
        MethodArg::Point => Method::PointToPoint,
        MethodArg::Plane => Method::PointToPlane,
    };
    let source_in = read_input(&args.source)?;
    let source = match &source_in {
        Input::Mesh(m) => Source::mesh(m, args.samples, Sampling::Fixed, args.seed),
        Input::Points(p) => Source::cloud(p.points.clone()),
    }
    .map_err(named(&args.source))?;
    let target = match read_input(&args.target)? {
        Input::Mesh(m) => Target::mesh(&m),
        Input::Points(p) => Target::cloud(p.points, p.normals),
    }
    .map_err(named(&args.target))?;
    let opts = IcpOptions { method, seed: args.seed, ..IcpOptions::default() };
    let r = register(&source, &target, &opts).map_err(named(&args.source))?;
    let m = r.transform.to_homogeneous();
    let transform: [[f64; 4]; 4] = std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)]));
    if let Some(out) = &args.out {
        match &source_in {
            Input::Mesh(mesh) => io::write(out, &transform_isometry(mesh, &r.transform)?)?,
            Input::Points(p) => {
                let moved: Vec<_> = p.points.iter().map(|x| r.transform * x).collect();
                let c = |k: usize| moved.iter().map(|p| p[k]).collect::<Vec<f64>>();
                let (x, y, z) = (c(0), c(1), c(2));
                let cols = [
                    Column { name: "x", values: &x },
                    Column { name: "y", values: &y },
                    Column { name: "z", values: &z },
                ];
                write_values(out, &cols, None)?;
            }
        }
    }
    if args.json {
        let o = Output {
            transform,
            registration: &r,
            degenerate: r.degenerate(),
            method,
            source_points: source.len(),
        };
        println!("{}", serde_json::to_string_pretty(&o).map_err(CliError::json)?);
    } else {
        println!(
            "{} onto {}: {} after {} iterations, rmse {:.6e}, fitness {:.4}{}",
            args.source.display(),
            args.target.display(),
            if r.converged { "converged" } else { "NOT converged" },
            r.iterations,
            r.rmse,
            r.fitness,
            if r.degenerate() { ", DEGENERATE (the surface lets the source slide)" } else { "" }
        );
        for row in &transform {
            println!("  {:>14.9} {:>14.9} {:>14.9} {:>14.9}", row[0], row[1], row[2], row[3]);
        }
    }
    Ok(())
}
