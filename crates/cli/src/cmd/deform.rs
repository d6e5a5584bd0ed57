//! `meridian deform MESH --handles FILE --method M --out OUT`: moves handle vertices to their
//! targets and lets the rest follow (k-harmonic or as-rigid-as-possible).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use meridian_deformation::handles::{parse_handles, split_handles};
use meridian_deformation::{
    Acceleration, ArapEnergy, ArapParams, ArapSolver, DeformError, KHarmonic, KHarmonicParams,
    Unhandled,
};

use crate::error::{CliError, CliResult};

/// Deformation method.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum MethodArg {
    /// Minimise the Dirichlet energy of the displacement (k = 1).
    Harmonic,
    /// Minimise the biharmonic energy of the displacement (k = 2).
    Biharmonic,
    /// Minimise the triharmonic energy of the displacement (k = 3).
    Triharmonic,
    /// As-rigid-as-possible (local-global iterations).
    Arap,
}

/// ARAP energy.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum EnergyArg {
    /// One rotation per vertex over its edges.
    Spokes,
    /// One rotation per vertex over its faces' edges (libigl's default).
    SpokesAndRims,
    /// One rotation per face.
    Elements,
}

/// Components without a handle.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum UnhandledArg {
    /// They stay at their rest positions.
    Stay,
    /// Refuse the input.
    Error,
}

/// Arguments of `meridian deform`.
#[derive(clap::Args)]
pub struct Args {
    /// Input mesh.
    pub input: PathBuf,
    /// Handle file: `vertex x y z` rows (target positions), `#` lines are comments.
    #[arg(long)]
    pub handles: PathBuf,
    /// Method.
    #[arg(long, value_enum, default_value = "arap")]
    pub method: MethodArg,
    /// ARAP energy.
    #[arg(long, value_enum, default_value = "spokes-and-rims")]
    pub energy: EnergyArg,
    /// Most ARAP iterations.
    #[arg(long, default_value_t = 100)]
    pub iterations: usize,
    /// ARAP stops when the energy changes by at most this fraction (0: run all iterations).
    #[arg(long, default_value_t = 1e-6)]
    pub tolerance: f64,
    /// Plain local-global iterations instead of Anderson acceleration.
    #[arg(long)]
    pub no_acceleration: bool,
    /// What happens to components without a handle.
    #[arg(long, value_enum, default_value = "stay")]
    pub unhandled: UnhandledArg,
    /// ARAP energy per iteration: as a table on stdout, or with FILE as CSV written there
    /// (`iteration,energy`).
    #[arg(long, value_name = "FILE", num_args = 0..=1)]
    pub history: Option<Option<PathBuf>>,
    /// Output mesh (format from the extension).
    #[arg(long)]
    pub out: PathBuf,
}

fn named(path: &Path) -> impl Fn(DeformError) -> CliError + '_ {
    move |e| CliError::algorithm(path)(e)
}

/// Runs `meridian deform`.
pub fn run(args: &Args) -> CliResult {
    // Deformation moves vertices only: UVs (with their seams) and colours are written back.
    let seamed = crate::output::read_seamed(&args.input)?;
    let mesh = seamed.mesh().clone();
    let text = std::fs::read_to_string(&args.handles).map_err(CliError::io(&args.handles))?;
    let (handles, targets) =
        parse_handles(&text).and_then(|h| split_handles(&h)).map_err(named(&args.handles))?;
    let unhandled = match args.unhandled {
        UnhandledArg::Stay => Unhandled::Stay,
        UnhandledArg::Error => Unhandled::Error,
    };
    let fail = named(&args.input);
    let k = match args.method {
        MethodArg::Harmonic => Some(1),
        MethodArg::Biharmonic => Some(2),
        MethodArg::Triharmonic => Some(3),
        MethodArg::Arap => None,
    };
    let positions = if let Some(k) = k {
        let params = KHarmonicParams { k, unhandled, ..KHarmonicParams::default() };
        let solver = KHarmonic::new(&mesh, &handles, &params).map_err(&fail)?;
        if args.history.is_some() {
            println!("no energy history: only ARAP iterates");
        }
        solver.deform(&targets).map_err(&fail)?
    } else {
        let params = ArapParams {
            energy: match args.energy {
                EnergyArg::Spokes => ArapEnergy::Spokes,
                EnergyArg::SpokesAndRims => ArapEnergy::SpokesAndRims,
                EnergyArg::Elements => ArapEnergy::Elements,
            },
            max_iterations: args.iterations,
            tolerance: args.tolerance,
            acceleration: if args.no_acceleration {
                Acceleration::None
            } else {
                Acceleration::default()
            },
            unhandled,
            snap_handles: true,
        };
        let r = ArapSolver::new(&mesh, &handles, &params)
            .and_then(|s| s.deform(&targets))
            .map_err(&fail)?;
        println!(
            "arap: {} iterations, energy {:.6e}, {} ({} accelerated, {} safeguarded)",
            r.iterations(),
            r.energy(),
            if r.converged { "converged" } else { "iteration cap reached" },
            r.accelerated,
            r.rejected
        );
        match &args.history {
            Some(None) => {
                println!("{:>9} {:>16}", "iteration", "energy");
                for (i, e) in r.energies.iter().enumerate() {
                    println!("{:>9} {e:>16.9e}", i + 1);
                }
            }
            Some(Some(path)) => {
                let mut csv = String::from("iteration,energy\n");
                for (i, e) in r.energies.iter().enumerate() {
                    let _ = writeln!(csv, "{},{e:.17e}", i + 1);
                }
                std::fs::write(path, csv).map_err(CliError::io(path))?;
                println!(
                    "energy history ({} rows) written to {}",
                    r.energies.len(),
                    path.display()
                );
            }
            None => {}
        }
        r.positions
    };
    let moved =
        positions.iter().zip(mesh.positions()).map(|(p, q)| (p - q).norm()).fold(0.0, f64::max);
    println!(
        "{} vertices, {} handles; largest displacement {moved:.6}",
        mesh.n_vertices(),
        handles.len()
    );
    crate::output::write_seamed(&args.out, &seamed.with_positions(positions)?)?;
    println!("wrote {}", args.out.display());
    Ok(())
}
