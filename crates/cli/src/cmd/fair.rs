//! `meridian fair IN --out OUT` (or `fair IN OUT`): fairs a mesh by Taubin smoothing (the
//! default: it keeps the volume and the features of real scans, `docs/fairing.md`), energy
//! descent, implicit fairing or Laplacian smoothing, and prints the quality measures before and
//! after.

use std::io::{IsTerminal, Write};
use std::path::PathBuf;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use meridian_fairing::descent::{
    Boundary, EnergyFairingParams, EnergyRecord, StepRule, StopCriteria,
};
use meridian_fairing::energy::{Laplacian, Linearisation, TermWeights};
use meridian_fairing::implicit::{ImplicitParams, OperatorUpdate, TimeStep};
use meridian_fairing::method::{Method, fair_with_progress};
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
    /// Output mesh (the older positional form of `--out`).
    #[arg(conflicts_with = "out", value_name = "OUTPUT")]
    pub output: Option<PathBuf>,
    /// Output mesh (format from the extension).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print the summary as one JSON object.
    #[arg(long)]
    pub json: bool,
    /// Method. The default, Taubin λ = ν = 0.5 with 10 passes, keeps the volume (within 0.3% on
    /// the dev meshes) and the features; energy with membrane only shrinks a scan into a blob.
    #[arg(long, value_enum, default_value = "taubin")]
    pub method: MethodArg,
    /// Membrane (spring) weight (energy method; default 1).
    #[arg(long)]
    pub membrane: Option<f64>,
    /// Bending (Laplacian) weight (energy method; default 0).
    #[arg(long)]
    pub bending: Option<f64>,
    /// Angle (equilateral) weight (energy method; default 0).
    #[arg(long)]
    pub angle: Option<f64>,
    /// Edge weights of the membrane/bending terms and of the implicit Laplacian (energy,
    /// implicit; default cotangent).
    #[arg(long, value_enum)]
    pub weights: Option<WeightsArg>,
    /// Freeze weights and areas per step (energy) or keep the input operator (implicit; default)
    /// instead of differentiating them (energy; default) or reassembling them (implicit).
    #[arg(long)]
    pub frozen: bool,
    /// Reassemble the implicit operator at every step (implicit).
    #[arg(long, conflicts_with = "frozen")]
    pub reassemble: bool,
    /// Iterations (default: taubin 10 passes, energy 100, implicit 1, laplacian 10).
    #[arg(long)]
    pub iterations: Option<usize>,
    /// Fixed descent step (energy); without it, a backtracking line search.
    #[arg(long)]
    pub step: Option<f64>,
    /// Time step: implicit λ in units of the squared mean edge length (default 1); Laplacian and
    /// Taubin λ (default 0.5).
    #[arg(long)]
    pub lambda: Option<f64>,
    /// Taubin's inflation step ν (taubin; default 0.5).
    #[arg(long)]
    pub nu: Option<f64>,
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
    /// Energy of each term per iteration (energy method): as a table on stdout, or with FILE as
    /// CSV written there (`iteration,membrane,bending,angle,total,gradient_norm,step`).
    #[arg(long, value_name = "FILE", num_args = 0..=1)]
    pub history: Option<Option<PathBuf>>,
    /// Run Taubin or Laplacian smoothing even with a step outside the stable range (λ in (0, 1],
    /// ν close to λ); the result may explode.
    #[arg(long)]
    pub force: bool,
}

/// Which methods use each method-specific flag: `(flag, given, methods)`.
fn method_flags(args: &Args) -> [(&'static str, bool, &'static [MethodArg]); 10] {
    use MethodArg::{Energy, Implicit, Laplacian, Taubin};
    [
        ("--membrane", args.membrane.is_some(), &[Energy]),
        ("--bending", args.bending.is_some(), &[Energy]),
        ("--angle", args.angle.is_some(), &[Energy]),
        ("--step", args.step.is_some(), &[Energy]),
        ("--history", args.history.is_some(), &[Energy]),
        ("--weights", args.weights.is_some(), &[Energy, Implicit]),
        ("--frozen", args.frozen, &[Energy, Implicit]),
        ("--reassemble", args.reassemble, &[Implicit]),
        ("--nu", args.nu.is_some(), &[Taubin]),
        ("--keep-volume", args.keep_volume, &[Implicit, Laplacian]),
    ]
}

/// A method-specific flag given with another method is an error naming the method(s) it
/// belongs to, rather than a setting silently ignored.
fn check_method_flags(args: &Args) -> CliResult {
    let name = |m: &MethodArg| format!("{m:?}").to_lowercase();
    for (flag, given, methods) in method_flags(args) {
        if given && !methods.contains(&args.method) {
            let owners: Vec<String> = methods.iter().map(name).collect();
            return Err(CliError::Usage(format!(
                "{flag} belongs to --method {}; it does nothing with --method {} (drop it or choose {})",
                owners.join(" or "),
                name(&args.method),
                owners.join(" or ")
            )));
        }
    }
    Ok(())
}

/// Runs `meridian fair`.
pub fn run(args: &Args) -> CliResult {
    check_method_flags(args)?;
    let output = args.out.as_ref().or(args.output.as_ref()).ok_or_else(|| {
        CliError::Usage("fair: give the output file (`--out OUT`, or `fair IN OUT`)".into())
    })?;
    // Fairing moves vertices only: the input's UVs (with their seams) and colours are written
    // back on the faired positions.
    let seamed = crate::output::read_seamed(&args.input)?;
    let mesh = seamed.mesh().clone();
    let reference = match &args.reference {
        Some(p) => io::read(p)?,
        None => mesh.clone(),
    };
    let fail = |source| CliError::Fairing { path: args.input.clone(), source };
    let method = method(args, &mesh).map_err(fail)?;
    let total = match method {
        Method::Energy(p) => p.stop.max_iterations,
        Method::Taubin(p) => p.iterations,
        Method::Laplacian(p) => p.iterations,
        Method::Implicit(_) => 0,
    };
    let bar = progress_bar(total);
    let out = fair_with_progress(
        &mesh,
        &method,
        |r| {
            bar.set_position(r.iteration as u64);
            bar.set_message(format!("E = {:.6e}", r.total));
        },
        |pass| bar.set_position(pass as u64),
    )
    .map_err(fail)?;
    bar.finish_and_clear();
    if seamed.normals().is_some() {
        crate::output::warn(
            &args.input,
            "the input's normals describe the unfaired surface: not written (glTF gets fresh ones)",
        );
    }
    crate::output::write_seamed(output, &seamed.with_positions(out.mesh.positions().to_vec())?)?;
    let (qb, qa) = (quality::triangle_quality(&mesh), quality::triangle_quality(&out.mesh));
    let (vb, va) = (quality::volume(&mesh), quality::volume(&out.mesh));
    let db = quality::surface_distances(&mesh, &reference).map_err(fail)?;
    let da = quality::surface_distances(&out.mesh, &reference).map_err(fail)?;
    let volume_change = (vb != 0.0).then(|| 100.0 * (va / vb - 1.0));
    if args.json {
        let q = |q: &TriangleQuality| {
            serde_json::json!({
                "mean_angle_deviation_deg": q.mean_angle_deviation,
                "min_angle_deg": q.min_angle,
                "max_angle_deg": q.max_angle,
                "mean_aspect_ratio": q.mean_aspect_ratio,
                "max_aspect_ratio": q.max_aspect_ratio,
                "degenerate": q.degenerate,
            })
        };
        let json = serde_json::json!({
            "input": args.input,
            "output": output,
            "vertices": mesh.n_vertices(),
            "faces": mesh.n_faces(),
            "method": format!("{:?}", args.method).to_lowercase(),
            "before": q(&qb),
            "after": q(&qa),
            "volume_before": vb,
            "volume_after": va,
            "volume_change_percent": volume_change,
            "rms_distance_before": db.rms,
            "rms_distance_after": da.rms,
            "hausdorff_before": db.hausdorff,
            "hausdorff_after": da.hausdorff,
            "stopped": out.stop.as_ref().map(ToString::to_string),
        });
        println!("{}", serde_json::to_string_pretty(&json).map_err(CliError::json)?);
        if let (Some(Some(path)), Some(h)) = (&args.history, &out.history) {
            std::fs::write(path, history_csv(h)).map_err(CliError::io(path))?;
        }
        return Ok(());
    }

    println!(
        "{}: {} vertices, {} faces, method {:?}",
        args.input.display(),
        mesh.n_vertices(),
        mesh.n_faces(),
        args.method
    );
    println!("{:<28} {:>12} {:>12}", "", "before", "after");
    row("mean |angle - 60| (deg)", qb.mean_angle_deviation, qa.mean_angle_deviation);
    row("min angle (deg)", qb.min_angle, qa.min_angle);
    row("max angle (deg)", qb.max_angle, qa.max_angle);
    row("mean aspect ratio", qb.mean_aspect_ratio, qa.mean_aspect_ratio);
    row("max aspect ratio", qb.max_aspect_ratio, qa.max_aspect_ratio);
    degenerate(&qb, &qa);
    row("volume", vb, va);
    row("RMS distance to reference", db.rms, da.rms);
    row("Hausdorff to reference", db.hausdorff, da.hausdorff);
    if let Some(change) = volume_change {
        println!("volume change: {change:+.4}%");
    }
    if let Some(stop) = out.stop {
        println!("stopped: {stop}");
    }
    match (&args.history, &out.history) {
        (Some(None), Some(h)) => print_history(h),
        (Some(Some(path)), Some(h)) => {
            std::fs::write(path, history_csv(h)).map_err(CliError::io(path))?;
            println!("energy history ({} rows) written to {}", h.len(), path.display());
        }
        (Some(_), None) => println!("no energy history: only the energy method records one"),
        (None, _) => {}
    }
    println!("wrote {}", output.display());
    let _ = std::io::stdout().flush();
    Ok(())
}

fn method(args: &Args, mesh: &TriMesh) -> meridian_fairing::Result<Method> {
    let laplacian = match args.weights.unwrap_or(WeightsArg::Cotangent) {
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
                membrane: args.membrane.unwrap_or(1.0),
                bending: args.bending.unwrap_or(0.0),
                angle: args.angle.unwrap_or(0.0),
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
        MethodArg::Taubin => {
            let t = TaubinParams::default();
            Method::Taubin(TaubinParams {
                lambda: args.lambda.unwrap_or(t.lambda),
                nu: args.nu.unwrap_or(t.nu),
                iterations: args.iterations.unwrap_or(t.iterations),
                boundary: boundary(t.boundary),
                allow_unstable: args.force,
            })
        }
        MethodArg::Laplacian => Method::Laplacian(LaplacianSmoothingParams {
            lambda: args.lambda.unwrap_or(0.5),
            iterations: args.iterations.unwrap_or(10),
            volume: if args.keep_volume { VolumeRescale::AlongNormals } else { VolumeRescale::Off },
            boundary: boundary(Boundary::Free),
            allow_unstable: args.force,
        }),
    })
}

/// A progress bar on stderr for runs of at least 20 iterations, hidden when stderr is not a
/// terminal (pipes, CI logs, tests) so that nothing but the report reaches them.
pub(crate) fn progress_bar(total: usize) -> ProgressBar {
    if total < 20 || !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::with_draw_target(Some(total as u64), ProgressDrawTarget::stderr());
    if let Ok(style) = ProgressStyle::with_template("[{bar:30}] {pos}/{len} {elapsed} {msg}") {
        bar.set_style(style.progress_chars("#>-"));
    }
    bar
}

/// The recorded values of one iteration, in the column order of both history formats.
fn columns(r: &EnergyRecord) -> [f64; 6] {
    let e = &r.energies;
    [e.membrane, e.bending, e.angle, r.total, r.gradient_norm, r.step]
}

fn print_history(h: &[EnergyRecord]) {
    println!(
        "{:>6} {:>14} {:>14} {:>14} {:>14} {:>12} {:>12}",
        "iter", "membrane", "bending", "angle", "total", "|grad|", "step"
    );
    for r in h {
        let c = columns(r);
        let mut line = format!("{:>6}", r.iteration);
        for (i, v) in c.iter().enumerate() {
            line.push_str(&if i < 4 { format!(" {v:>14.6e}") } else { format!(" {v:>12.4e}") });
        }
        println!("{line}");
    }
}

/// The history as CSV, full precision (`{:e}` round-trips), one row per iteration.
fn history_csv(h: &[EnergyRecord]) -> String {
    let mut s = String::from("iteration,membrane,bending,angle,total,gradient_norm,step\n");
    for r in h {
        s.push_str(&r.iteration.to_string());
        for v in columns(r) {
            s.push_str(&format!(",{v:e}"));
        }
        s.push('\n');
    }
    s
}

fn row(name: &str, a: f64, b: f64) {
    println!("{name:<28} {a:>12.6} {b:>12.6}");
}

fn degenerate(a: &TriangleQuality, b: &TriangleQuality) {
    if a.degenerate + b.degenerate > 0 {
        println!("{:<28} {:>12} {:>12}", "zero-area triangles", a.degenerate, b.degenerate);
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use clap::Parser;

    #[derive(clap::Parser)]
    struct Cli {
        #[command(flatten)]
        args: Args,
    }

    #[test]
    fn history_goes_to_a_csv_file_with_one_row_per_iteration() {
        let dir = std::env::temp_dir().join(format!("meridian-fair-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let (input, output, csv) = (dir.join("in.obj"), dir.join("out.obj"), dir.join("h.csv"));
        let noisy = meridian_fairing::noise::gaussian_noise(
            &meridian_mesh_core::shapes::icosphere(2).unwrap(),
            0.01,
            3,
        )
        .unwrap();
        io::write(&input, &noisy).unwrap();
        let cli = Cli::try_parse_from([
            "fair".as_ref(),
            input.as_os_str(),
            output.as_os_str(),
            "--method".as_ref(),
            "energy".as_ref(),
            "--iterations".as_ref(),
            "25".as_ref(),
            "--angle".as_ref(),
            "0.1".as_ref(),
            "--history".as_ref(),
            csv.as_os_str(),
        ])
        .unwrap();
        run(&cli.args).unwrap();
        let text = std::fs::read_to_string(&csv).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], "iteration,membrane,bending,angle,total,gradient_norm,step");
        let totals: Vec<f64> =
            lines[1..].iter().map(|l| l.split(',').nth(4).unwrap().parse().unwrap()).collect();
        assert!(totals.len() >= 2 && totals.len() <= 26);
        assert!(totals.windows(2).all(|w| w[1] <= w[0]), "the line search lets no energy grow");
        assert_eq!(io::read(&output).unwrap().n_vertices(), noisy.n_vertices());
        // `--history` without a file is the table on stdout.
        let cli = Cli::try_parse_from(["fair", "a.obj", "b.obj", "--history"]).unwrap();
        assert_eq!(cli.args.history, Some(None));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
