//! `meridian normals POINTS --out FILE [--k K] [--orient mst|viewpoint X,Y,Z|none]`: unoriented
//! normals by PCA over the `k` nearest neighbours, then oriented consistently (a minimum
//! spanning tree with the winding-number sign per part, towards a viewpoint, or not at all).
//!
//! POINTS is any point cloud `read_points` reads (`.ply .obj .xyz .pts .txt .csv .npy`, the
//! vertices of other mesh files). `--out` writes the cloud with its normals in any point format
//! (`.ply` with `nx ny nz`, `x y z nx ny nz` rows for the text formats and `.npy`).

use std::path::{Path, PathBuf};

use meridian_mesh_core::io::points::{read_points, write_points};
use meridian_mesh_core::nalgebra::{Point3, Vector3};
use meridian_mesh_core::point_cloud::{
    Neighbourhood, NormalOrientation, NormalParams, estimate_normals,
};
use meridian_mesh_core::{MeshError, PointCloud};
use meridian_reconstruction::{OrientParams, Oriented, orient_mst, orient_towards};

use crate::error::{CliError, CliResult};

/// Arguments of `meridian normals`.
#[derive(clap::Args)]
pub struct Args {
    /// The point set.
    pub points: PathBuf,
    /// Output point cloud with normals (`.ply`, `.xyz`, `.txt`, `.csv`, `.npy`, ...).
    #[arg(long)]
    pub out: PathBuf,
    /// Neighbours per point for PCA and for the orientation graph.
    #[arg(long, default_value_t = 10)]
    pub k: usize,
    /// `mst`, `viewpoint X,Y,Z` or `none`.
    #[arg(long, num_args = 1..=2, value_names = ["MODE", "X,Y,Z"], default_values = ["mst"])]
    pub orient: Vec<String>,
    /// Print the summary (estimation, flips, per-part sign confidence) as one JSON object.
    #[arg(long)]
    pub json: bool,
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
    move |e| CliError::algorithm(path)(e)
}

/// PCA normals of the cloud's points over `k` neighbours (mesh-core), oriented as asked.
///
/// # Errors
/// Typed errors for too few points, `k < 3` and degenerate neighbourhoods (zero normals), naming
/// `path`.
pub fn estimate(
    path: &Path,
    cloud: &PointCloud,
    k: usize,
    orient: Orient,
) -> CliResult<(Vec<Vector3<f64>>, NormalsReport)> {
    if cloud.len() <= k {
        return Err(named(path)(meridian_reconstruction::ReconstructionError::TooFewPoints {
            got: cloud.len(),
            need: k + 1,
            what: "normal estimation over k nearest neighbours",
        }));
    }
    let params = NormalParams {
        neighbourhood: Neighbourhood::Nearest(k),
        orientation: NormalOrientation::AwayFromCentroid,
    };
    let pca = estimate_normals(cloud, &params).map_err(CliError::algorithm(path))?;
    orient_normals(path, cloud.positions(), pca, k, orient, true)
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

/// [`NormalsReport`] as JSON, for the `--json` summaries of `normals` and `reconstruct`.
pub fn report_json(r: &NormalsReport) -> serde_json::Value {
    serde_json::json!({
        "estimated": r.estimated,
        "flipped": r.oriented.as_ref().map(|o| o.flipped),
        "parts": r.oriented.as_ref().map(|o| o.components.iter().map(|c| serde_json::json!({
            "points": c.points,
            "sign_confidence": c.confidence,
            "reversed": c.reversed,
        })).collect::<Vec<_>>()),
    })
}

/// Runs the command.
pub fn run(args: &Args) -> CliResult {
    let orient = parse_orient(&args.orient)?;
    let cloud = read_points(&args.points)?;
    let (normals, report) = estimate(&args.points, &cloud, args.k, orient)?;
    write_points(&args.out, &cloud.with_normals(normals)?)?;
    if args.json {
        let json = serde_json::json!({
            "points": args.points,
            "count": cloud.len(),
            "k": args.k,
            "normals": report_json(&report),
            "out": args.out,
        });
        println!("{}", serde_json::to_string_pretty(&json).map_err(CliError::json)?);
        return Ok(());
    }
    println!(
        "{}: {} points, {} -> {}",
        args.points.display(),
        cloud.len(),
        describe(&report),
        args.out.display()
    );
    Ok(())
}
