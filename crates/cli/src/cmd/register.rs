//! `meridian register SOURCE TARGET [--method point|plane] [--samples N] [--seed S]
//! [--multi-start] [--max-distance D] [--trim F] [--kernel huber|tukey [--kernel-scale S]]
//! [--init T.json] [--iterations N] [--out MOVED] [--json]`: rigid ICP registration of SOURCE
//! onto TARGET.
//!
//! `--multi-start` tries the 24 rotations of the cube about the centroids (after `--init`) for
//! starts far off (more than ~60°), `--max-distance` ignores pairs farther apart, `--trim`
//! rejects that fraction of the farthest pairs every iteration, `--kernel` reweights residuals
//! (scale `--kernel-scale`, default 1% of the target's bounding-box diagonal), `--init` starts
//! from a rigid 4 × 4 matrix file (the `--json` output of a previous run works as it is).
//!
//! Exit status: 0 when ICP converged, 3 (`EXIT_NOT_CONVERGED`) when it stopped at its iteration
//! cap (the results are still written and printed; `--json` has `"converged": false` and a
//! `"reason"`), 1 for errors.
//!
//! Either input is a mesh (a file with faces: SOURCE is sampled uniformly by area, TARGET is
//! queried by closest point on its triangles) or a point cloud (`.ply`/`.obj` without faces,
//! `.xyz`, `.pts`, `.txt`, `.csv`, `.npy`; TARGET normals are read from the file when it has
//! them, which point-to-plane uses, else estimated by PCA over 12 neighbours). The result
//! `transform` maps SOURCE onto TARGET for column vectors, `x′ = T·x`, printed row-major.
//! `--out` writes the moved SOURCE: a mesh in any mesh format, or a point cloud in any point
//! format (its normals turned with it).

use std::path::{Path, PathBuf};

use meridian_mesh_core::geometry::{bounding_box, transform_isometry};
use meridian_mesh_core::io::points::write_points;
use meridian_mesh_core::memory;
use meridian_mesh_core::nalgebra::Isometry3;
use meridian_registration::{
    IcpParams, Kernel, Method, Registration, Sampling, Source, Target, register,
    register_multistart,
};
use serde::Serialize;

use crate::error::{CliError, CliResult};
use crate::input::{Shape, read_shape};
use crate::matrix::{read_matrix, rigid};

/// Iterations of each of the 24 short runs of `--multi-start` before the best is finished.
const PROBE_ITERATIONS: usize = 20;

/// The error measure.
#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub enum MethodArg {
    /// Point-to-point (Besl and McKay).
    Point,
    /// Point-to-plane (Chen and Medioni).
    Plane,
}

/// `--kernel` values.
#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub enum KernelArg {
    /// Huber: weight 1 up to the scale, `scale/|r|` beyond.
    Huber,
    /// Tukey's biweight: zero weight beyond the scale.
    Tukey,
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
    /// Try the 24 cube rotations about the centroids and finish the best (large misalignment).
    #[arg(long)]
    pub multi_start: bool,
    /// Ignore pairs farther apart than this (units of the input).
    #[arg(long)]
    pub max_distance: Option<f64>,
    /// Reject this fraction of the farthest pairs every iteration (trimmed ICP), in [0, 1).
    #[arg(long)]
    pub trim: Option<f64>,
    /// Robust kernel on the residuals.
    #[arg(long, value_enum)]
    pub kernel: Option<KernelArg>,
    /// Scale of the kernel (default: 1% of the target's bounding-box diagonal).
    #[arg(long, requires = "kernel")]
    pub kernel_scale: Option<f64>,
    /// Start from this rigid 4 × 4 matrix (JSON rows, or the `--json` output of a registration).
    #[arg(long, value_name = "T.json")]
    pub init: Option<PathBuf>,
    /// Iteration cap.
    #[arg(long, default_value_t = 100)]
    pub iterations: usize,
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
    /// Why ICP did not converge (`null` when it did).
    reason: Option<String>,
    /// The winning start of `--multi-start` (index into the 24 cube rotations).
    multi_start: Option<usize>,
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
    let target_in = read_shape(&args.target)?;
    let (target, diagonal) = match &target_in {
        Shape::Mesh(m) => (Target::mesh(m), bounding_box(m).diagonal()),
        Shape::Cloud(c) => (
            Target::cloud(c.positions().to_vec(), c.normals().map(<[_]>::to_vec)),
            c.bounding_box().diagonal(),
        ),
    };
    let target = target.map_err(named(&args.target))?;
    let initial = match &args.init {
        Some(p) => rigid(&read_matrix(p)?, &format!("--init {}", p.display()))?,
        None => Isometry3::identity(),
    };
    let scale = args.kernel_scale.unwrap_or(0.01 * diagonal);
    let opts = IcpParams {
        method,
        seed: args.seed,
        max_iterations: args.iterations,
        max_correspondence_distance: args.max_distance.unwrap_or(f64::INFINITY),
        trim_fraction: args.trim.unwrap_or(0.0),
        kernel: match args.kernel {
            None => Kernel::L2,
            Some(KernelArg::Huber) => Kernel::Huber(scale),
            Some(KernelArg::Tukey) => Kernel::Tukey(scale),
        },
        initial,
        ..IcpParams::default()
    };
    let (r, start) = if args.multi_start {
        let m = register_multistart(&source, &target, &opts, PROBE_ITERATIONS)
            .map_err(named(&args.source))?;
        (m.best, Some(m.start))
    } else {
        (register(&source, &target, &opts).map_err(named(&args.source))?, None)
    };
    let reason = (!r.converged).then(|| {
        format!(
            "stopped at the iteration cap ({} iterations) before a step fell below the tolerances; \
             raise --iterations, or try --multi-start (a far start) or --max-distance/--trim \
             (partial overlap)",
            r.iterations
        )
    });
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
            reason: reason.clone(),
            multi_start: start,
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
    match reason {
        Some(why) => Err(CliError::NotConverged(format!(
            "{} onto {}: ICP did not converge: {why}",
            args.source.display(),
            args.target.display()
        ))),
        None => Ok(()),
    }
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
            multi_start: false,
            max_distance: None,
            trim: None,
            kernel: None,
            kernel_scale: None,
            init: None,
            iterations: 100,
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
