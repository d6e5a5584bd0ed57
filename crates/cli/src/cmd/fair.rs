//! `meridian fair IN OUT`: fairs a mesh by energy descent, implicit fairing, Taubin or Laplacian
//! smoothing, and prints the quality measures before and after.

use std::io::{IsTerminal, Write};
use std::path::PathBuf;

use meridian_fairing::descent::{Boundary, EnergyFairingParams, StepRule, StopCriteria};
use meridian_fairing::energy::{Laplacian, Linearisation, TermWeights};
use meridian_fairing::implicit::{ImplicitParams, OperatorUpdate, TimeStep};
use meridian_fairing::method::{Method, fair_with};
use meridian_fairing::quality::{self, TriangleQuality};
use meridian_fairing::smoothing::{LaplacianSmoothingParams, TaubinParams, VolumeRescale};
use meridian_mesh_core::{TriMesh, io};

use crate::error::{CliError, CliResult};

/// Fairing method.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum MethodArg {
    /// Gradient descent on membrane + bending + angle energies.
    Energy,
    /// Implicit (backward Euler) curvature flow, Desbrun et al. 1999.
    Implicit,
    /// Taubin λ|μ smoothing.
    Taubin,
    /// Explicit umbrella (Laplacian) smoothing.
    Laplacian,
}

/// Edge weights.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum WeightsArg {
    /// Cotangent weights.
    Cotangent,
    /// Uniform weights.
    Uniform,
}

/// Boundary handling.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum BoundaryArg {
    /// Boundary vertices stay put.
    Fixed,
    /// Boundary vertices move.
    Free,
}

/// Arguments of `meridian fair`.
#[derive(clap::Args)]
pub struct Args {
    /// Input mesh.
    pub input: PathBuf,
    /// Output mesh (format from the extension).
    pub output: PathBuf,
    /// Method.
    #[arg(long, value_enum, default_value = "energy")]
    pub method: MethodArg,
    /// Membrane (spring) weight (energy method).
    #[arg(long, default_value_t = 1.0)]
    pub membrane: f64,
    /// Bending (Laplacian) weight (energy method).
    #[arg(long, default_value_t = 0.0)]
    pub bending: f64,
    /// Angle (equilateral) weight (energy method).
    #[arg(long, default_value_t = 0.0)]
    pub angle: f64,
    /// Edge weights of the membrane/bending terms and of the implicit Laplacian.
    #[arg(long, value_enum, default_value = "cotangent")]
    pub weights: WeightsArg,
    /// Freeze weights and areas per step (energy) or keep the input operator (implicit; default)
    /// instead of differentiating them (energy; default) or reassembling them (implicit).
    #[arg(long)]
    pub frozen: bool,
    /// Reassemble the implicit operator at every step.
    #[arg(long, conflicts_with = "frozen")]
    pub reassemble: bool,
    /// Iterations (default: energy 100, implicit 1, taubin 10, laplacian 10).
    #[arg(long)]
    pub iterations: Option<usize>,
    /// Fixed descent step (energy); without it, a backtracking line search.
    #[arg(long)]
    pub step: Option<f64>,
    /// Time step: implicit λ in units of the squared mean edge length (default 1); Laplacian and
    /// Taubin λ (default 0.5).
    #[arg(long)]
    pub lambda: Option<f64>,
    /// Taubin's inflation step ν.
    #[arg(long, default_value_t = 0.5)]
    pub nu: f64,
    /// Restore the input volume after each step by a uniform offset along the vertex normals
    /// (implicit, laplacian).
    #[arg(long)]
    pub keep_volume: bool,
    /// Boundary vertices (default: fixed for energy/implicit, free for taubin/laplacian).
    #[arg(long, value_enum)]
    pub boundary: Option<BoundaryArg>,
    /// Reference mesh for the distances (default: the input).
    #[arg(long)]
    pub reference: Option<PathBuf>,
    /// Print the energy of each term per iteration (energy method).
    #[arg(long)]
    pub history: bool,
}

/// Runs `meridian fair`.
pub fn run(args: &Args) -> CliResult {
    let mesh = io::read(&args.input)?;
    let reference = match &args.reference {
        Some(p) => io::read(p)?,
        None => mesh.clone(),
    };
    let fail = |source| CliError::Fairing { path: args.input.clone(), source };
    let method = method(args, &mesh).map_err(fail)?;
    let total = match method {
        Method::Energy(p) => p.stop.max_iterations,
        _ => 0,
    };
    let progress = std::io::stderr().is_terminal() && total >= 20;
    let out = fair_with(&mesh, &method, |r| {
        if progress {
            eprint!(
                "\r[{:<30}] {}/{total}  E = {:.6e}",
                bar(r.iteration, total),
                r.iteration,
                r.total
            );
        }
    })
    .map_err(fail)?;
    if progress {
        eprintln!();
    }
    io::write(&args.output, &out.mesh)?;

    println!(
        "{}: {} vertices, {} faces, method {:?}",
        args.input.display(),
        mesh.n_vertices(),
        mesh.n_faces(),
        args.method
    );
    let (qb, qa) = (quality::triangle_quality(&mesh), quality::triangle_quality(&out.mesh));
    println!("{:<28} {:>12} {:>12}", "", "before", "after");
    row("mean |angle - 60| (deg)", qb.mean_angle_deviation, qa.mean_angle_deviation);
    row("min angle (deg)", qb.min_angle, qa.min_angle);
    row("max angle (deg)", qb.max_angle, qa.max_angle);
    row("mean aspect ratio", qb.mean_aspect_ratio, qa.mean_aspect_ratio);
    row("max aspect ratio", qb.max_aspect_ratio, qa.max_aspect_ratio);
    degenerate(&qb, &qa);
    let (vb, va) = (quality::volume(&mesh), quality::volume(&out.mesh));
    row("volume", vb, va);
    let db = quality::surface_distances(&mesh, &reference).map_err(fail)?;
    let da = quality::surface_distances(&out.mesh, &reference).map_err(fail)?;
    row("RMS distance to reference", db.rms, da.rms);
    row("Hausdorff to reference", db.hausdorff, da.hausdorff);
    if vb != 0.0 {
        println!("volume change: {:+.4}%", 100.0 * (va / vb - 1.0));
    }
    if let Some(stop) = out.stop {
        println!("stopped: {stop}");
    }
    if args.history {
        if let Some(h) = &out.history {
            println!(
                "{:>6} {:>14} {:>14} {:>14} {:>14} {:>12} {:>12}",
                "iter", "membrane", "bending", "angle", "total", "|grad|", "step"
            );
            for r in h {
                println!(
                    "{:>6} {:>14.6e} {:>14.6e} {:>14.6e} {:>14.6e} {:>12.4e} {:>12.4e}",
                    r.iteration,
                    r.energies.membrane,
                    r.energies.bending,
                    r.energies.angle,
                    r.total,
                    r.gradient_norm,
                    r.step
                );
            }
        }
    }
    println!("wrote {}", args.output.display());
    let _ = std::io::stdout().flush();
    Ok(())
}

fn method(args: &Args, mesh: &TriMesh) -> meridian_fairing::Result<Method> {
    let laplacian = match args.weights {
        WeightsArg::Cotangent => Laplacian::Cotangent,
        WeightsArg::Uniform => Laplacian::Uniform,
    };
    let boundary = |default| match args.boundary {
        Some(BoundaryArg::Fixed) => Boundary::Fixed,
        Some(BoundaryArg::Free) => Boundary::Free,
        None => default,
    };
    let volume = if args.keep_volume { VolumeRescale::AlongNormals } else { VolumeRescale::Off };
    let _ = mesh;
    Ok(match args.method {
        MethodArg::Energy => Method::Energy(EnergyFairingParams {
            weights: TermWeights {
                membrane: args.membrane,
                bending: args.bending,
                angle: args.angle,
            },
            laplacian,
            linearisation: if args.frozen {
                Linearisation::Frozen
            } else {
                Linearisation::Differentiated
            },
            step: args.step.map_or(StepRule::default(), StepRule::Fixed),
            stop: StopCriteria {
                max_iterations: args.iterations.unwrap_or(100),
                ..Default::default()
            },
            boundary: boundary(Boundary::Fixed),
        }),
        MethodArg::Implicit => Method::Implicit(ImplicitParams {
            time: TimeStep::EdgeScaled(args.lambda.unwrap_or(1.0)),
            iterations: args.iterations.unwrap_or(1),
            laplacian,
            update: if args.reassemble {
                OperatorUpdate::Reassembled
            } else {
                OperatorUpdate::Frozen
            },
            volume,
            boundary: boundary(Boundary::Fixed),
            ..Default::default()
        }),
        MethodArg::Taubin => Method::Taubin(TaubinParams {
            lambda: args.lambda.unwrap_or(0.5),
            nu: args.nu,
            iterations: args.iterations.unwrap_or(10),
            boundary: boundary(Boundary::Free),
        }),
        MethodArg::Laplacian => Method::Laplacian(LaplacianSmoothingParams {
            lambda: args.lambda.unwrap_or(0.5),
            iterations: args.iterations.unwrap_or(10),
            volume: if args.keep_volume { VolumeRescale::AlongNormals } else { VolumeRescale::Off },
            boundary: boundary(Boundary::Free),
        }),
    })
}

fn bar(i: usize, n: usize) -> String {
    "#".repeat((30 * i) / n.max(1))
}

fn row(name: &str, a: f64, b: f64) {
    println!("{name:<28} {a:>12.6} {b:>12.6}");
}

fn degenerate(a: &TriangleQuality, b: &TriangleQuality) {
    if a.degenerate + b.degenerate > 0 {
        println!("{:<28} {:>12} {:>12}", "zero-area triangles", a.degenerate, b.degenerate);
    }
}
