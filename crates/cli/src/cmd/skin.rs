//! `meridian skin MESH --skeleton S.tgf --pose POSE --out OUT`: poses a mesh by a skeleton:
//! bone weights (bounded biharmonic or harmonic), then linear blend or dual quaternion skinning;
//! or biharmonic coordinates, each bone driving the region of vertices nearest to it.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use meridian_deformation::biharmonic_coordinates::{BiharmonicCoordinates, HandleMotion};
use meridian_deformation::skinning::{
    BbwParams, BoneTransform, LIBIGL_BONE_TOLERANCE, REGION_SLACK, Skeleton, bone_conditions,
    bone_regions, bounded_biharmonic_weights, dual_quaternion_skinning, linear_blend_skinning,
    normalize_rows, parse_pose,
};
use meridian_deformation::{DeformError, KHarmonic, KHarmonicParams, Unhandled};
use meridian_mesh_core::{TriMesh, io};
use meridian_operators::faer::Mat;

use crate::error::{CliError, CliResult};

/// How the bone weights are computed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum WeightsArg {
    /// Bounded biharmonic weights (biharmonic energy, 0 ≤ w ≤ 1; libigl's bbw).
    Bbw,
    /// Harmonic weights (Dirichlet energy, no bounds needed).
    Harmonic,
    /// Biharmonic coordinates (libigl's `biharmonic_coordinates`): each bone moves the region
    /// of the vertices nearest to it by its affine map, the rest follows (a linear blend by
    /// construction; the bones need not pass through vertices).
    BiharmonicCoordinates,
}

/// How the bone transforms are blended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum BlendArg {
    /// Linear blend skinning (any affine transforms).
    Lbs,
    /// Dual quaternion skinning (rigid transforms; keeps volume at twisting joints).
    Dqs,
}

/// Arguments of `meridian skin`.
#[derive(clap::Args)]
pub struct Args {
    /// Input mesh (rest pose).
    pub input: PathBuf,
    /// Skeleton, libigl's `.tgf` (joints, then bones after a `#` line). Bones must pass through
    /// mesh vertices (within --bone-tolerance).
    #[arg(long)]
    pub skeleton: PathBuf,
    /// Pose: one transform per bone, rest to posed. Text: rows of 16 numbers (4x4, row-major)
    /// or 7 (quaternion w x y z, translation x y z). `.json`: an array of such rows.
    #[arg(long)]
    pub pose: PathBuf,
    /// Bone weights.
    #[arg(long, value_enum, default_value = "bbw")]
    pub weights: WeightsArg,
    /// Skinning method.
    #[arg(long, value_enum, default_value = "lbs")]
    pub method: BlendArg,
    /// A vertex within this distance of a bone is held by it (default: libigl's, 3.2e-4).
    #[arg(long, default_value_t = LIBIGL_BONE_TOLERANCE)]
    pub bone_tolerance: f64,
    /// Also write the (normalised) weights as CSV, one row per vertex, one column per bone
    /// (biharmonic coordinates: four per bone, the x, y, z and constant columns).
    #[arg(long, value_name = "FILE")]
    pub weights_out: Option<PathBuf>,
    /// Output mesh (format from the extension).
    #[arg(long)]
    pub out: PathBuf,
    /// Print the summary (weights, active set, displacement) as one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// Reads the pose: `.json` (an array of rows) or text rows.
fn read_pose(path: &Path) -> CliResult<Vec<BoneTransform>> {
    let text = std::fs::read_to_string(path).map_err(CliError::io(path))?;
    let is_json = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("json"));
    if !is_json {
        return parse_pose(&text).map_err(CliError::algorithm(path));
    }
    let rows: Vec<Vec<f64>> = serde_json::from_str(&text).map_err(|e| {
        CliError::Usage(format!(
            "{}: not a pose (an array of rows of 16 or 7 numbers): {e}",
            path.display()
        ))
    })?;
    rows.iter()
        .enumerate()
        .map(|(i, r)| {
            BoneTransform::from_row(r)
                .map_err(|reason| CliError::Usage(format!("{}: row {i}: {reason}", path.display())))
        })
        .collect()
}

/// Runs `meridian skin`.
pub fn run(args: &Args) -> CliResult {
    let mesh = io::read(&args.input)?;
    let text = std::fs::read_to_string(&args.skeleton).map_err(CliError::io(&args.skeleton))?;
    let skeleton = Skeleton::from_tgf(&text).map_err(CliError::algorithm(&args.skeleton))?;
    let pose = read_pose(&args.pose)?;
    if pose.len() != skeleton.n_bones() {
        return Err(CliError::Usage(format!(
            "{}: {} transforms for {} bones: give one per bone, in the skeleton's bone order",
            args.pose.display(),
            pose.len(),
            skeleton.n_bones()
        )));
    }
    if args.weights == WeightsArg::BiharmonicCoordinates {
        return run_biharmonic_coordinates(args, &mesh, &skeleton, &pose);
    }
    let fail = |e: DeformError| CliError::algorithm(&args.input)(e);
    // The text lines and the JSON summary, printed at the end as `--json` chooses.
    let mut lines: Vec<String> = Vec::new();
    let mut summary = serde_json::Map::new();
    let c = bone_conditions(&mesh, &skeleton, args.bone_tolerance).map_err(fail)?;
    let mut weights: Mat<f64> = match args.weights {
        WeightsArg::Bbw => {
            let r = bounded_biharmonic_weights(
                &mesh,
                &c.vertices,
                c.values.as_ref(),
                &BbwParams::default(),
            )
            .map_err(fail)?;
            let worst = r.status.iter().map(|s| s.iterations).max().unwrap_or(0);
            let unconverged = r.status.iter().filter(|s| !s.converged).count();
            lines.push(format!(
                "bbw: {} bones, active set: at most {worst} iterations, {unconverged} not \
                 converged, final clamp to [0, 1] {:.1e}",
                skeleton.n_bones(),
                r.clamped
            ));
            summary.insert(
                "bbw".into(),
                serde_json::json!({
                    "active_set_iterations_max": worst,
                    "not_converged": unconverged,
                    "clamped": r.clamped,
                }),
            );
            r.weights
        }
        WeightsArg::Harmonic => {
            let params = KHarmonicParams { k: 1, unhandled: Unhandled::Stay, ..Default::default() };
            KHarmonic::new(&mesh, &c.vertices, &params)
                .and_then(|k| k.interpolate(c.values.as_ref()))
                .map_err(fail)?
        }
        WeightsArg::BiharmonicCoordinates => unreachable!("handled above"),
    };
    normalize_rows(weights.as_mut());
    let (lo, hi) = weights
        .col_iter()
        .flat_map(|c| c.iter().copied().collect::<Vec<_>>())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), x| (l.min(x), h.max(x)));
    lines.push(format!(
        "{} vertices, {} held by the bones; weights in [{lo:.3e}, {hi:.6}]",
        mesh.n_vertices(),
        c.vertices.len()
    ));
    if let Some(path) = &args.weights_out {
        write_weights(path, weights.as_ref())?;
        lines.push(format!("weights written to {}", path.display()));
    }
    let positions = match args.method {
        BlendArg::Lbs => linear_blend_skinning(mesh.positions(), weights.as_ref(), &pose),
        BlendArg::Dqs => dual_quaternion_skinning(mesh.positions(), weights.as_ref(), &pose),
    }
    .map_err(|e| CliError::algorithm(&args.pose)(e))?;
    summary.insert("held_vertices".into(), c.vertices.len().into());
    summary.insert("weight_range".into(), serde_json::json!([lo, hi]));
    finish(args, &mesh, &skeleton, positions, lines, summary)
}

/// The weights as CSV, one row per vertex.
fn write_weights(path: &Path, weights: meridian_operators::faer::MatRef<'_, f64>) -> CliResult {
    let mut csv = String::new();
    for v in 0..weights.nrows() {
        let row: Vec<String> =
            (0..weights.ncols()).map(|b| format!("{:.17e}", weights[(v, b)])).collect();
        let _ = writeln!(csv, "{}", row.join(","));
    }
    std::fs::write(path, csv).map_err(CliError::io(path))
}

/// `--weights biharmonic-coordinates`: the bones' region handles ([`bone_regions`]) move by
/// their bones' affine maps and the coordinates carry the rest. The coordinates are linear in
/// those maps, a linear blend by construction, so `--method dqs` is refused.
fn run_biharmonic_coordinates(
    args: &Args,
    mesh: &TriMesh,
    skeleton: &Skeleton,
    pose: &[BoneTransform],
) -> CliResult {
    if args.method == BlendArg::Dqs {
        return Err(CliError::Usage(
            "--weights biharmonic-coordinates blends the bones' affine maps linearly (linear \
             blend skinning by construction): drop --method dqs, or use --weights bbw with it"
                .into(),
        ));
    }
    let fail = |e: DeformError| CliError::algorithm(&args.input)(e);
    let regions = bone_regions(mesh, skeleton, REGION_SLACK).map_err(fail)?;
    let bc = BiharmonicCoordinates::new(mesh, &regions, 2, Unhandled::Stay).map_err(fail)?;
    let motions: Vec<HandleMotion> =
        pose.iter().map(|t| HandleMotion::Affine(t.linear, t.translation)).collect();
    let positions = bc.deform(&motions).map_err(fail)?;
    let held: usize = regions.iter().map(Vec::len).sum();
    let (fewest, most) =
        regions.iter().map(Vec::len).fold((usize::MAX, 0), |(lo, hi), n| (lo.min(n), hi.max(n)));
    let mut lines = vec![format!(
        "biharmonic coordinates (k = 2): {} bones, regions of {fewest} to {most} vertices, \
         {held} of {} vertices held",
        skeleton.n_bones(),
        mesh.n_vertices()
    )];
    if let Some(path) = &args.weights_out {
        write_weights(path, bc.weights())?;
        lines.push(format!("coordinates written to {}", path.display()));
    }
    let mut summary = serde_json::Map::new();
    summary.insert("held_vertices".into(), held.into());
    summary.insert("region_sizes".into(), regions.iter().map(Vec::len).collect::<Vec<_>>().into());
    finish(args, mesh, skeleton, positions, lines, summary)
}

/// Writes the posed mesh and prints the summary (text lines, or JSON with `summary`'s keys).
fn finish(
    args: &Args,
    mesh: &TriMesh,
    skeleton: &Skeleton,
    positions: Vec<meridian_mesh_core::nalgebra::Point3<f64>>,
    mut lines: Vec<String>,
    mut summary: serde_json::Map<String, serde_json::Value>,
) -> CliResult {
    let moved =
        positions.iter().zip(mesh.positions()).map(|(p, q)| (p - q).norm()).fold(0.0, f64::max);
    lines.push(format!("largest displacement {moved:.6}"));
    io::write(&args.out, &mesh.with_positions(positions)?)?;
    lines.push(format!("wrote {}", args.out.display()));
    if args.json {
        let weights = clap::ValueEnum::to_possible_value(&args.weights)
            .map_or_else(String::new, |v| v.get_name().to_string());
        let extra = serde_json::json!({
            "mesh": args.input,
            "vertices": mesh.n_vertices(),
            "bones": skeleton.n_bones(),
            "weights": weights,
            "weights_out": args.weights_out,
            "method": format!("{:?}", args.method).to_lowercase(),
            "largest_displacement": moved,
            "out": args.out,
        });
        if let serde_json::Value::Object(m) = extra {
            summary.extend(m);
        }
        let json = serde_json::Value::Object(summary);
        println!("{}", serde_json::to_string_pretty(&json).map_err(CliError::json)?);
    } else {
        for line in &lines {
            println!("{line}");
        }
    }
    Ok(())
}
