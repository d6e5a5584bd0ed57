//! `meridian normals POINTS --out FILE [--k K] [--orient mst|viewpoint X,Y,Z|none]`: unoriented
//! normals by PCA over the `k` nearest neighbours, then oriented consistently (a minimum
//! spanning tree with the winding-number sign per part, towards a viewpoint, or not at all).
//!
//! POINTS is any point set `read_points` reads (`.ply .obj .off .txt .csv .xyz .npy`). `--out`
//! writes `x y z nx ny nz` rows (`.txt`, `.csv`, `.npy`), which every point reader reads back.

use std::path::{Path, PathBuf};

use meridian_mesh_core::MeshError;
use meridian_mesh_core::io::points::read_points;
use meridian_mesh_core::io::values::{Column, write_values};
use meridian_mesh_core::nalgebra::{Point3, Vector3};
use meridian_mesh_core::spatial::KdTree;
use meridian_reconstruction::{OrientParams, Oriented, orient_mst, orient_towards};

use crate::error::{CliError, CliResult};

/// Arguments of `meridian normals`.
#[derive(clap::Args)]
pub struct Args {
    /// The point set.
    pub points: PathBuf,
    /// Output file (`.txt`, `.csv`, `.npy`): `x y z nx ny nz` per point.
    #[arg(long)]
    pub out: PathBuf,
    /// Neighbours per point for PCA and for the orientation graph.
    #[arg(long, default_value_t = 10)]
    pub k: usize,
    /// `mst`, `viewpoint X,Y,Z` or `none`.
    #[arg(long, num_args = 1..=2, value_names = ["MODE", "X,Y,Z"], default_values = ["mst"])]
    pub orient: Vec<String>,
}

/// How normals are signed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Orient {
    /// Minimum spanning tree and winding number.
    Mst,
    /// Towards a point.
    Viewpoint(Point3<f64>),
    /// PCA's arbitrary sign.
    None,
}

/// Parses `--orient`.
///
/// # Errors
/// [`CliError::Mesh`] with an invalid-argument message naming the accepted forms.
pub fn parse_orient(v: &[String]) -> CliResult<Orient> {
    let bad = || {
        CliError::Mesh(MeshError::InvalidArgument(format!(
            "--orient {}: expected `mst`, `none` or `viewpoint X,Y,Z`",
            v.join(" ")
        )))
    };
    match v.first().map(String::as_str) {
        Some("mst") if v.len() == 1 => Ok(Orient::Mst),
        Some("none") if v.len() == 1 => Ok(Orient::None),
        Some("viewpoint") if v.len() == 2 => {
            let c: Vec<f64> = v[1]
                .split(',')
                .map(|s| s.trim().parse::<f64>())
                .collect::<Result<_, _>>()
                .map_err(|_| bad())?;
            if c.len() != 3 || c.iter().any(|x| !x.is_finite()) {
                return Err(bad());
            }
            Ok(Orient::Viewpoint(Point3::new(c[0], c[1], c[2])))
        }
        _ => Err(bad()),
    }
}

/// What the normals step did.
pub struct NormalsReport {
    /// Normals were estimated (the input had none, or the command asked for them).
    pub estimated: bool,
    /// The orientation's result (flips and per-part confidence), when one ran.
    pub oriented: Option<Oriented>,
}

/// Reconstruction errors with the input's name.
pub fn named(
    path: &Path,
) -> impl Fn(meridian_reconstruction::ReconstructionError) -> CliError + '_ {
    move |e| CliError::Mesh(MeshError::InvalidArgument(format!("{}: {e}", path.display())))
}

/// PCA normals of `points` (mesh-core's k-d tree; the PCA of the registration crate until the
/// point-cloud module provides it), oriented as asked.
///
/// # Errors
/// Typed errors for too few points, degenerate neighbourhoods (zero PCA normals) and
/// non-finite input, naming `path`.
pub fn estimate(
    path: &Path,
    points: &[Point3<f64>],
    k: usize,
    orient: Orient,
) -> CliResult<(Vec<Vector3<f64>>, NormalsReport)> {
    if points.len() <= k.max(3) {
        return Err(named(path)(meridian_reconstruction::ReconstructionError::TooFewPoints {
            got: points.len(),
            need: k.max(3) + 1,
            what: "normal estimation over k nearest neighbours",
        }));
    }
    let tree = KdTree::new(points)?;
    let pca = meridian_registration::normals::estimate_normals(
        points,
        &tree,
        k,
        meridian_registration::Orientation::AwayFromCentroid,
    )
    .map_err(|e| CliError::Mesh(MeshError::InvalidArgument(format!("{}: {e}", path.display()))))?;
    orient_normals(path, points, pca, k, orient, true)
}

/// Orients given normals.
///
/// # Errors
/// Those of the orientation, naming `path`.
pub fn orient_normals(
    path: &Path,
    points: &[Point3<f64>],
    normals: Vec<Vector3<f64>>,
    k: usize,
    orient: Orient,
    estimated: bool,
) -> CliResult<(Vec<Vector3<f64>>, NormalsReport)> {
    let o = match orient {
        Orient::Mst => orient_mst(points, &normals, &OrientParams { k, ..Default::default() })
            .map_err(named(path))?,
        Orient::Viewpoint(v) => orient_towards(points, &normals, v).map_err(named(path))?,
        Orient::None => return Ok((normals, NormalsReport { estimated, oriented: None })),
    };
    Ok((o.normals.clone(), NormalsReport { estimated, oriented: Some(o) }))
}

/// One line per orientation result.
pub fn describe(r: &NormalsReport) -> String {
    let mut s =
        String::from(if r.estimated { "normals estimated (PCA)" } else { "normals from the file" });
    if let Some(o) = &r.oriented {
        let weakest = o.components.iter().map(|c| c.confidence).fold(f64::INFINITY, f64::min);
        s.push_str(&format!(", {} flipped", o.flipped));
        if !o.components.is_empty() {
            s.push_str(&format!(
                ", {} part(s), weakest sign confidence {weakest:.3}",
                o.components.len()
            ));
        }
    }
    s
}

/// Runs the command.
pub fn run(args: &Args) -> CliResult {
    let orient = parse_orient(&args.orient)?;
    let set = read_points(&args.points)?;
    let (normals, report) = estimate(&args.points, &set.points, args.k, orient)?;
    let c = |k: usize| set.points.iter().map(|p| p[k]).collect::<Vec<f64>>();
    let n = |k: usize| normals.iter().map(|v| v[k]).collect::<Vec<f64>>();
    let (x, y, z, nx, ny, nz) = (c(0), c(1), c(2), n(0), n(1), n(2));
    let cols = [
        Column { name: "x", values: &x },
        Column { name: "y", values: &y },
        Column { name: "z", values: &z },
        Column { name: "nx", values: &nx },
        Column { name: "ny", values: &ny },
        Column { name: "nz", values: &nz },
    ];
    write_values(&args.out, &cols, None)?;
    println!(
        "{}: {} points, {} -> {}",
        args.points.display(),
        set.points.len(),
        describe(&report),
        args.out.display()
    );
    Ok(())
}
