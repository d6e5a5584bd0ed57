//! `meridian deform MESH --handles FILE --method M --out OUT`: moves handle vertices to their
//! targets and lets the rest follow (k-harmonic, biharmonic coordinates or as-rigid-as-possible);
//! `meridian deform MESH --cage CAGE --cage-to CAGE2 --out OUT`: moves the mesh with a cage
//! (mean value coordinates).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use clap::ValueEnum as _;
use meridian_deformation::cage::{Cage, HarmonicCage, Outside, cage_deform};
use meridian_deformation::handles::{parse_handles, split_handles};
use meridian_deformation::{
    Acceleration, ArapEnergy, ArapParams, ArapSolver, BiharmonicCoordinates, DeformError,
    KHarmonic, KHarmonicParams, Unhandled,
};
use meridian_mesh_core::io;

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
    /// Biharmonic coordinates (libigl's `biharmonic_coordinates`, Wang et al. 2015): every
    /// handle vertex a point handle, positions `rest + W · (targets − rest)`; linear
    /// precision on flat meshes (an affine motion of the handles moves them affinely).
    BiharmonicCoordinates,
    /// As-rigid-as-possible (local-global iterations).
    Arap,
}

/// Cage coordinates.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum CoordinatesArg {
    /// Mean value coordinates (Ju et al. 2005): closed form, extend outside the cage.
    MeanValue,
    /// Harmonic coordinates (Joshi et al. 2007) on a grid inside the cage (--resolution):
    /// nearly non-negative in non-convex cages, no reach across gaps.
    Harmonic,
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
    #[arg(long, required_unless_present = "cage", conflicts_with = "cage")]
    pub handles: Option<PathBuf>,
    /// Cage mesh (closed, outward faces) around the input, at rest: deform by the cage instead
    /// of handles (mean value coordinates).
    #[arg(long, requires = "cage_to")]
    pub cage: Option<PathBuf>,
    /// The cage moved: the same mesh as --cage (vertex for vertex), other positions.
    #[arg(long, visible_alias = "cage-deformed", requires = "cage")]
    pub cage_to: Option<PathBuf>,
    /// With --cage: allow mesh vertices outside the cage (their coordinates extend there).
    #[arg(long)]
    pub allow_outside: bool,
    /// With --cage: the cage coordinates.
    #[arg(long, value_enum, default_value = "mean-value", requires = "cage")]
    pub coordinates: CoordinatesArg,
    /// With --coordinates harmonic: grid cells along the cage's longest side (4 to 256; time
    /// and memory grow fast: 0.3 s and 0.12 GB at 32, 6 s and 1.4 GB at 64 for a box cage).
    #[arg(long, default_value_t = 32, requires = "cage")]
    pub resolution: usize,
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
    /// Print the summary as one JSON object.
    #[arg(long)]
    pub json: bool,
}

fn named(path: &Path) -> impl Fn(DeformError) -> CliError + '_ {
    move |e| CliError::algorithm(path)(e)
}

/// Runs `meridian deform`.
pub fn run(args: &Args) -> CliResult {
    // Deformation moves vertices only: UVs (with their seams) and colours are written back.
    let seamed = crate::output::read_seamed(&args.input)?;
    let mesh = seamed.mesh().clone();
    if let (Some(cage), Some(cage_to)) = (&args.cage, &args.cage_to) {
        return run_cage(args, &seamed, cage, cage_to);
    }
    let Some(handles_path) = &args.handles else {
        return Err(CliError::Usage("give --handles FILE, or --cage and --cage-to".into()));
    };
    let text = std::fs::read_to_string(handles_path).map_err(CliError::io(handles_path))?;
    let (handles, targets) =
        parse_handles(&text).and_then(|h| split_handles(&h)).map_err(named(handles_path))?;
    let unhandled = match args.unhandled {
        UnhandledArg::Stay => Unhandled::Stay,
        UnhandledArg::Error => Unhandled::Error,
    };
    let fail = named(&args.input);
    let k = match args.method {
        MethodArg::Harmonic => Some(1),
        MethodArg::Biharmonic => Some(2),
        MethodArg::Triharmonic => Some(3),
        MethodArg::BiharmonicCoordinates | MethodArg::Arap => None,
    };
    let say = |line: String| {
        if !args.json {
            println!("{line}");
        }
    };
    let mut arap = serde_json::Value::Null;
    let positions = if args.method == MethodArg::BiharmonicCoordinates {
        let points: Vec<Vec<u32>> = handles.iter().map(|&h| vec![h]).collect();
        let bc = BiharmonicCoordinates::new(&mesh, &points, 2, unhandled).map_err(&fail)?;
        if args.history.is_some() {
            say("no energy history: only ARAP iterates".into());
        }
        bc.deform_points(&targets).map_err(&fail)?
    } else if let Some(k) = k {
        let params = KHarmonicParams { k, unhandled, ..KHarmonicParams::default() };
        let solver = KHarmonic::new(&mesh, &handles, &params).map_err(&fail)?;
        if args.history.is_some() {
            say("no energy history: only ARAP iterates".into());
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
        say(format!(
            "arap: {} iterations, energy {:.6e}, {} ({} accelerated, {} safeguarded)",
            r.iterations(),
            r.energy(),
            if r.converged { "converged" } else { "iteration cap reached" },
            r.accelerated,
            r.rejected
        ));
        arap = serde_json::json!({
            "iterations": r.iterations(),
            "energy": r.energy(),
            "converged": r.converged,
            "accelerated": r.accelerated,
            "safeguarded": r.rejected,
        });
        match &args.history {
            Some(None) if args.json => {}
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
                say(format!(
                    "energy history ({} rows) written to {}",
                    r.energies.len(),
                    path.display()
                ));
            }
            None => {}
        }
        r.positions
    };
    let moved =
        positions.iter().zip(mesh.positions()).map(|(p, q)| (p - q).norm()).fold(0.0, f64::max);
    say(format!(
        "{} vertices, {} handles; largest displacement {moved:.6}",
        mesh.n_vertices(),
        handles.len()
    ));
    crate::output::write_seamed(&args.out, &seamed.with_positions(positions)?)?;
    if args.json {
        let method = args.method.to_possible_value().map(|v| v.get_name().to_owned());
        let json = serde_json::json!({
            "input": args.input,
            "output": args.out,
            "method": method,
            "vertices": mesh.n_vertices(),
            "handles": handles.len(),
            "largest_displacement": moved,
            "arap": arap,
        });
        println!("{}", serde_json::to_string_pretty(&json).map_err(CliError::json)?);
    } else {
        println!("wrote {}", args.out.display());
    }
    Ok(())
}

/// `meridian deform MESH --cage CAGE --cage-to CAGE2`.
fn run_cage(
    args: &Args,
    seamed: &meridian_mesh_core::seamed::SeamedMesh,
    cage: &Path,
    cage_to: &Path,
) -> CliResult {
    let mesh = seamed.mesh();
    let rest = io::read(cage)?;
    let moved = io::read(cage_to)?;
    if moved.faces() != rest.faces() {
        return Err(CliError::Usage(format!(
            "{} must be {} with its vertices moved: same vertex count and faces (got {} vertices \
             and {} faces, expected {} and {})",
            cage_to.display(),
            cage.display(),
            moved.n_vertices(),
            moved.n_faces(),
            rest.n_vertices(),
            rest.n_faces()
        )));
    }
    let cage_rest = Cage::new(rest).map_err(named(cage))?;
    let outside = if args.allow_outside { Outside::Allow } else { Outside::Refuse };
    let positions = match args.coordinates {
        CoordinatesArg::MeanValue => {
            cage_deform(&cage_rest, moved.positions(), mesh.positions(), outside)
        }
        CoordinatesArg::Harmonic => HarmonicCage::new(&cage_rest, args.resolution)
            .and_then(|h| h.deform(moved.positions(), mesh.positions(), outside)),
    }
    .map_err(named(&args.input))?;
    let coordinates = args.coordinates.to_possible_value().map(|v| v.get_name().to_owned());
    let shift =
        positions.iter().zip(mesh.positions()).map(|(p, q)| (p - q).norm()).fold(0.0, f64::max);
    crate::output::write_seamed(&args.out, &seamed.with_positions(positions)?)?;
    if args.json {
        let json = serde_json::json!({
            "input": args.input,
            "output": args.out,
            "method": "cage",
            "coordinates": coordinates,
            "vertices": mesh.n_vertices(),
            "cage_vertices": cage_rest.n_vertices(),
            "cage_faces": cage_rest.mesh().n_faces(),
            "largest_displacement": shift,
        });
        println!("{}", serde_json::to_string_pretty(&json).map_err(CliError::json)?);
        return Ok(());
    }
    println!(
        "cage: {} vertices, {} faces; {} mesh vertices moved by {} coordinates, largest \
         displacement {shift:.6}",
        cage_rest.n_vertices(),
        cage_rest.mesh().n_faces(),
        mesh.n_vertices(),
        coordinates.as_deref().unwrap_or("cage")
    );
    println!("wrote {}", args.out.display());
    Ok(())
}
