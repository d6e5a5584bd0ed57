//! `meridian inside MESH --points FILE | --grid N [--method gwn|fast|parity|rays] --out FILE`:
//! inside/outside classification; one row per query, `value inside`.
//!
//! MESH may also be an oriented point cloud (a point file with normals, or a PLY/OBJ without
//! faces whose vertices have normals): its winding number is the fast winding number of the
//! points, weighted by their tangent-plane Voronoi areas (Barill et al. 2018), for `gwn` and
//! `fast` alike; ray methods and `--grid` need a mesh.
//!
//! `value` is the winding number (gwn, fast), the fraction of odd rays (rays) or the parity
//! (parity, 0/1); `inside` is 1 when `value ≥ ½`. With `--grid N`
//! the rows run over the N³ grid of the mesh's bounding box enlarged by 5% of its largest extent
//! on every side, x fastest; the grid's origin, spacing and dimensions are printed and written
//! next to the values as `<out>.json` (`{"origin", "spacing", "dims", "order": "x fastest",
//! "columns"}`), so the rows can be put back on the grid (row `i + N·j + N²·k` is the point
//! `origin + (i, j, k) · spacing`). `--json` prints the summary as one JSON object.

use std::path::{Path, PathBuf};

use meridian_inside_outside::rays::{RayParams, RayTest};
use meridian_inside_outside::segment::{Grid, Segmentation, segment_points};
use meridian_inside_outside::{
    FastParams, FastWindingNumber, InsideOutside, InsideOutsideError, OrientedPoints, WindingNumber,
};
use meridian_mesh_core::io::{self, values::Column};
use meridian_mesh_core::{MeshError, PointCloud, memory};

use crate::error::{CliError, CliResult};
use crate::input::{Shape, read_shape};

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
    /// The mesh (any format `meridian` reads), or an oriented point cloud.
    pub mesh: PathBuf,
    /// Query points: any point file (`.ply`, `.obj`, `.xyz`, `.pts`, `.txt`, `.csv`, `.npy`) or a
    /// mesh file's vertices.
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
    /// Print the summary as one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// Where the grid's metadata goes: `<out>.json` (e.g. `inside.npy.json`).
pub fn grid_sidecar(out: &Path) -> PathBuf {
    let mut name = out.as_os_str().to_owned();
    name.push(".json");
    PathBuf::from(name)
}

/// One line naming the file for an error of the inside-outside layer.
fn err(path: &Path, e: InsideOutsideError) -> CliError {
    match e {
        InsideOutsideError::Mesh(m) => CliError::Mesh(m),
        e => CliError::algorithm(path)(e),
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

/// What `--grid n` allocates per grid point: the point (24 bytes), its value (8), its label as a
/// flag and as a column (9), and its text row (~32).
fn grid_memory(n: usize) -> memory::MemoryNeed {
    memory::MemoryNeed::new(format!("a {n}³ query grid"), "lower --grid")
        .items(memory::count(&[n, n, n]), 24 + 8 + 9 + 32)
}

/// Runs the classification.
pub fn run(args: &Args) -> CliResult {
    let mesh = match read_shape(&args.mesh)? {
        Shape::Mesh(m) => m,
        Shape::Cloud(c) => return run_on_cloud(args, c),
    };
    let mesh = match args.method {
        // Winding numbers change sign with the faces: misoriented ones are turned back.
        MethodArg::Gwn | MethodArg::Fast => {
            crate::orient::outward(mesh, &args.mesh, "winding numbers")?
        }
        MethodArg::Parity | MethodArg::Rays => {
            crate::orient::warn_if_open(&mesh, &args.mesh, "ray parity and voting");
            mesh
        }
    };
    let field = build(&mesh, args.method).map_err(|e| err(&args.mesh, e))?;
    let mut grid_meta = None;
    let (queries, source) = match (&args.points, args.grid) {
        (Some(p), _) => (io::points::read_points(p)?.positions().to_vec(), p.as_path()),
        (None, Some(n)) => {
            grid_memory(n).check()?;
            let grid = Grid::around(&mesh, n).map_err(|e| err(&args.mesh, e))?;
            let meta = serde_json::json!({
                "origin": [grid.origin.x, grid.origin.y, grid.origin.z],
                "spacing": [grid.spacing.x, grid.spacing.y, grid.spacing.z],
                "dims": [n, n, n],
                "order": "x fastest",
                "columns": ["value", "inside"],
                "values": args.out,
            });
            if !args.json {
                println!(
                    "grid {n}^3, x fastest: origin {} {} {}, spacing {} {} {}",
                    grid.origin.x,
                    grid.origin.y,
                    grid.origin.z,
                    grid.spacing.x,
                    grid.spacing.y,
                    grid.spacing.z
                );
            }
            grid_meta = Some(meta);
            (grid.points(), args.mesh.as_path())
        }
        (None, None) => {
            return Err(MeshError::InvalidArgument("give --points FILE or --grid N".into()).into());
        }
    };
    let Segmentation { values, inside } =
        segment_points(field.as_ref(), &queries).map_err(|e| err(source, e))?;
    let sidecar = match &grid_meta {
        Some(meta) => {
            let path = grid_sidecar(&args.out);
            let text = serde_json::to_string_pretty(meta).map_err(CliError::json)?;
            std::fs::write(&path, text + "\n").map_err(CliError::io(&path))?;
            Some(path)
        }
        None => None,
    };
    write_rows(args, &values, &inside, grid_meta, sidecar)
}

/// The winding number of an oriented point cloud at the `--points` queries.
fn run_on_cloud(args: &Args, cloud: PointCloud) -> CliResult {
    let needs_mesh = |what: &str| {
        MeshError::InvalidArgument(format!(
            "{}: is a point cloud; {what} needs a mesh (point clouds take --method gwn or fast \
             with --points)",
            args.mesh.display()
        ))
    };
    if matches!(args.method, MethodArg::Parity | MethodArg::Rays) {
        return Err(needs_mesh("ray casting").into());
    }
    let Some(points) = &args.points else {
        return Err(needs_mesh("--grid").into());
    };
    let queries = io::points::read_points(points)?;
    let oriented = OrientedPoints::from_cloud(cloud, None).map_err(|e| err(&args.mesh, e))?;
    let fwn = FastWindingNumber::from_points(&oriented, &FastParams::default())
        .map_err(|e| err(&args.mesh, e))?;
    let values = fwn.values(queries.positions()).map_err(|e| err(points, e))?;
    let Segmentation { values, inside } = Segmentation::from_values(values);
    write_rows(args, &values, &inside, None, None)
}

/// Writes the `value inside` rows and prints the summary (a line, or JSON with `--json`).
fn write_rows(
    args: &Args,
    values: &[f64],
    inside: &[bool],
    grid: Option<serde_json::Value>,
    sidecar: Option<PathBuf>,
) -> CliResult {
    let out = &args.out;
    let inside: Vec<f64> = inside.iter().map(|&b| f64::from(u8::from(b))).collect();
    io::values::write_values(
        out,
        &[Column { name: "value", values }, Column { name: "inside", values: &inside }],
        None,
    )?;
    let n_in = inside.iter().filter(|&&v| v > 0.0).count();
    if args.json {
        let json = serde_json::json!({
            "mesh": args.mesh,
            "method": format!("{:?}", args.method).to_lowercase(),
            "queries": values.len(),
            "inside": n_in,
            "out": out,
            "grid": grid,
            "grid_metadata": sidecar,
        });
        println!("{}", serde_json::to_string_pretty(&json).map_err(CliError::json)?);
    } else {
        println!("{} queries, {n_in} inside; wrote {}", values.len(), out.display());
        if let Some(p) = sidecar {
            println!("grid metadata (origin, spacing, dims): {}", p.display());
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use meridian_mesh_core::io::points::write_points;

    #[test]
    fn an_oriented_point_cloud_classifies_by_its_winding_number() {
        let dir = crate::input::test_dir("inside-pc");
        let s = meridian_mesh_core::shapes::icosphere(3).unwrap();
        let n: Vec<_> = s.positions().iter().map(|p| p.coords).collect();
        let cloud = PointCloud::new(s.positions().to_vec()).unwrap();
        let (oriented, bare) = (dir.join("sphere.ply"), dir.join("bare.xyz"));
        write_points(&oriented, &cloud.with_normals(n).unwrap()).unwrap();
        write_points(&bare, &cloud).unwrap();
        let queries = dir.join("q.csv");
        std::fs::write(&queries, "0 0 0\n0.3 0.2 -0.1\n2 0 0\n0 -3 1\n").unwrap();
        let out = dir.join("w.txt");
        let mut args = Args {
            mesh: oriented,
            points: Some(queries),
            grid: None,
            method: MethodArg::Gwn,
            out: out.clone(),
            json: false,
        };
        run(&args).unwrap();
        let rows: Vec<Vec<f64>> = std::fs::read_to_string(&out)
            .unwrap()
            .lines()
            .filter(|l| !l.starts_with('#'))
            .map(|l| l.split(' ').map(|x| x.parse().unwrap()).collect())
            .collect();
        assert_eq!(rows.len(), 4);
        for (r, inside) in rows.iter().zip([true, true, false, false]) {
            assert_eq!(r[1] == 1.0, inside, "{r:?}");
            assert!((r[0] - if inside { 1.0 } else { 0.0 }).abs() < 0.05, "{r:?}");
        }
        args.method = MethodArg::Rays;
        assert!(run(&args).is_err());
        args.method = MethodArg::Fast;
        args.mesh = bare;
        let e = run(&args).unwrap_err().to_string();
        assert!(e.contains("no normals"), "{e}");
        std::fs::remove_dir_all(&dir).ok();
    }
}
