//! `meridian inside MESH --points FILE | --grid N [--method gwn|fast|parity|rays] --out FILE`:
//! inside/outside classification; one row per query, `value inside`.
//!
//! `value` is the winding number (gwn, fast), the fraction of odd rays (rays) or the parity
//! (parity, 0/1); `inside` is 1 when `value ≥ ½`. With `--grid N`
//! the rows run over the N³ grid of the mesh's bounding box enlarged by 5% of its largest extent
//! on every side, x fastest, and the grid's origin and spacing are printed.

use std::path::{Path, PathBuf};

use meridian_inside_outside::rays::{RayParams, RayTest};
use meridian_inside_outside::segment::{Grid, Segmentation, segment_points};
use meridian_inside_outside::{
    FastParams, FastWindingNumber, InsideOutside, InsideOutsideError, WindingNumber,
};
use meridian_mesh_core::MeshError;
use meridian_mesh_core::io::{self, values::Column};

use crate::error::CliResult;

/// The classification method.
#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub enum MethodArg {
    /// Exact generalized winding number.
    Gwn,
    /// Fast winding number (β = 2, order 2).
    Fast,
    /// Ray parity (one ray, watertight crossings).
    Parity,
    /// Multi-ray voting (9 seeded rays).
    Rays,
}

/// Arguments of `meridian inside`.
#[derive(clap::Args)]
#[command(group(clap::ArgGroup::new("queries").required(true).args(["points", "grid"])))]
pub struct Args {
    /// The mesh (any format `meridian` reads).
    pub mesh: PathBuf,
    /// Query points: mesh vertices, N×3 `.txt`/`.csv`/`.xyz` or `.npy`.
    #[arg(long)]
    pub points: Option<PathBuf>,
    /// Classify an N×N×N grid over the slightly enlarged bounding box instead.
    #[arg(long)]
    pub grid: Option<usize>,
    /// Method.
    #[arg(long, value_enum, default_value = "gwn")]
    pub method: MethodArg,
    /// Output file (`.txt`, `.csv` or `.npy`): columns `value inside`.
    #[arg(long)]
    pub out: PathBuf,
}

/// One line naming the file for an error of the inside-outside layer.
fn err(path: &Path, e: InsideOutsideError) -> MeshError {
    match e {
        InsideOutsideError::Mesh(m) => m,
        e => MeshError::InvalidArgument(format!("{}: {e}", path.display())),
    }
}

/// The field of `method` over `mesh`.
fn build(
    mesh: &meridian_mesh_core::TriMesh,
    method: MethodArg,
) -> Result<Box<dyn InsideOutside>, InsideOutsideError> {
    Ok(match method {
        MethodArg::Gwn => Box::new(WindingNumber::new(mesh)?),
        MethodArg::Fast => Box::new(FastWindingNumber::new(mesh, &FastParams::default())?),
        MethodArg::Parity => {
            Box::new(RayTest::new(mesh, &RayParams { rays: 1, ..RayParams::default() })?)
        }
        MethodArg::Rays => Box::new(RayTest::new(mesh, &RayParams::default())?),
    })
}

/// Runs the classification.
pub fn run(args: &Args) -> CliResult {
    let mesh = io::read(&args.mesh)?;
    let field = build(&mesh, args.method).map_err(|e| err(&args.mesh, e))?;
    let (queries, source) = match (&args.points, args.grid) {
        (Some(p), _) => (io::points::read_points(p)?.points, p.as_path()),
        (None, Some(n)) => {
            let grid = Grid::around(&mesh, n).map_err(|e| err(&args.mesh, e))?;
            println!(
                "grid {n}^3, x fastest: origin {} {} {}, spacing {} {} {}",
                grid.origin.x,
                grid.origin.y,
                grid.origin.z,
                grid.spacing.x,
                grid.spacing.y,
                grid.spacing.z
            );
            (grid.points(), args.mesh.as_path())
        }
        (None, None) => {
            return Err(MeshError::InvalidArgument("give --points FILE or --grid N".into()).into());
        }
    };
    let Segmentation { values, inside } =
        segment_points(field.as_ref(), &queries).map_err(|e| err(source, e))?;
    let inside: Vec<f64> = inside.iter().map(|&b| f64::from(u8::from(b))).collect();
    io::values::write_values(
        &args.out,
        &[Column { name: "value", values: &values }, Column { name: "inside", values: &inside }],
        None,
    )?;
    let n_in = inside.iter().filter(|&&v| v > 0.0).count();
    println!("{} queries, {n_in} inside; wrote {}", values.len(), args.out.display());
    Ok(())
}
