//! `meridian register SOURCE TARGET [--method point|plane] [--samples N] [--seed S] [--out MOVED]
//! [--json]`: rigid ICP registration of SOURCE onto TARGET.
//!
//! Either input is a mesh (a file with faces: SOURCE is sampled uniformly by area, TARGET is
//! queried by closest point on its triangles) or a point cloud (`.ply`/`.obj` without faces,
//! `.xyz`, `.pts`, `.txt`, `.csv`, `.npy`; TARGET normals are read from the file when it has
//! them, which point-to-plane uses, else estimated by PCA over 12 neighbours). The result
//! `transform` maps SOURCE onto TARGET for column vectors, `x′ = T·x`, printed row-major.
//! `--out` writes the moved SOURCE: a mesh in any mesh format, or a point cloud in any point
//! format (its normals turned with it).

use std::path::{Path, PathBuf};

use meridian_mesh_core::geometry::transform_isometry;
use meridian_mesh_core::io::points::write_points;
use meridian_mesh_core::memory;
use meridian_registration::{IcpParams, Method, Registration, Sampling, Source, Target, register};
use serde::Serialize;

use crate::error::{CliError, CliResult};
use crate::input::{Shape, read_shape};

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

fn named(path: &Path) -> impl FnOnce(meridian_registration::RegistrationError) -> CliError {
    CliError::algorithm(path)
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
    let source_in = read_shape(&args.source)?;
    if matches!(source_in, Shape::Mesh(_)) {
        // Each sample: the surface sample, its point, its correspondence and weights.
        memory::MemoryNeed::new(format!("{} source samples", args.samples), "lower --samples")
            .items(args.samples as u128, 160)
            .check()?;
    }
    let source = match &source_in {
        Shape::Mesh(m) => Source::mesh(m, args.samples, Sampling::Fixed, args.seed),
        Shape::Cloud(c) => Source::cloud(c.positions().to_vec()),
    }
    .map_err(named(&args.source))?;
    let target = match read_shape(&args.target)? {
        Shape::Mesh(m) => Target::mesh(&m),
        Shape::Cloud(c) => Target::cloud(c.positions().to_vec(), c.normals().map(<[_]>::to_vec)),
    }
    .map_err(named(&args.target))?;
    let opts = IcpParams { method, seed: args.seed, ..IcpParams::default() };
    let r = register(&source, &target, &opts).map_err(named(&args.source))?;
    let m = r.transform.to_homogeneous();
    let transform: [[f64; 4]; 4] = std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)]));
    if let Some(out) = &args.out {
        match &source_in {
            Shape::Mesh(mesh) => {
                crate::output::write_mesh(out, &transform_isometry(mesh, &r.transform)?)?
            }
            Shape::Cloud(cloud) => write_points(out, &cloud.transformed(&r.transform)?)?,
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

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use meridian_mesh_core::PointCloud;
    use meridian_mesh_core::io::points::read_points;
    use meridian_mesh_core::nalgebra::{Isometry3, Vector3};

    #[test]
    fn point_clouds_register_point_to_plane_with_their_normals() {
        let dir = crate::input::test_dir("register-pc");
        let shape = meridian_registration::testing::synthetic::lumpy(3).unwrap();
        let n = meridian_mesh_core::geometry::vertex_normals(
            &shape,
            meridian_mesh_core::geometry::NormalWeighting::Area,
        );
        let target = PointCloud::new(shape.positions().to_vec()).unwrap().with_normals(n).unwrap();
        let g = Isometry3::new(Vector3::new(0.02, -0.01, 0.03), Vector3::new(0.0, 0.05, 0.02));
        let source = target.transformed(&g).unwrap();
        let (src, tgt, out) = (dir.join("s.npy"), dir.join("t.ply"), dir.join("moved.ply"));
        write_points(&src, &source.without_normals()).unwrap();
        write_points(&tgt, &target).unwrap();
        let args = Args {
            source: src,
            target: tgt,
            method: MethodArg::Plane,
            samples: 1000,
            seed: 0,
            out: Some(out.clone()),
            json: false,
        };
        run(&args).unwrap();
        // The moved source lands on the target.
        let moved = read_points(&out).unwrap();
        let worst = moved
            .positions()
            .iter()
            .zip(target.positions())
            .map(|(a, b)| (a - b).norm())
            .fold(0.0, f64::max);
        assert!(worst < 1e-6, "{worst}");
        std::fs::remove_dir_all(&dir).ok();
    }
}
