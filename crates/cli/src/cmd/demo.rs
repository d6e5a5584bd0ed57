//! `meridian demo`: runs on built-in procedural shapes and writes the results to a folder.
//!
//! Each step prints what it did; later crates add steps (fairing, geodesics, ...). Everything is
//! deterministic: the shapes are procedural and every random step has a fixed seed.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

use meridian_mesh_core::{TriMesh, io, shapes};

use crate::error::{CliError, CliResult};
use crate::report::MeshReport;

/// Set by `--json`: the steps' tables then go to stderr, so that stdout holds the one JSON
/// summary.
static TO_STDERR: AtomicBool = AtomicBool::new(false);

/// Whether the steps print to stderr (`--json`).
pub(crate) fn steps_to_stderr() -> bool {
    TO_STDERR.load(Ordering::Relaxed)
}

/// `println!` for the demo's steps: stdout, or stderr under `--json`.
macro_rules! say {
    ($($t:tt)*) => {
        if $crate::cmd::demo::steps_to_stderr() { eprintln!($($t)*) } else { println!($($t)*) }
    };
}
pub(crate) use say;

/// Arguments of `meridian demo`.
#[derive(clap::Args)]
pub struct Args {
    /// Output folder (created if missing).
    #[arg(long, default_value = "out/demo")]
    pub out: PathBuf,
    /// Print the summary (the report's files and pictures) as one JSON object; the steps'
    /// tables go to stderr.
    #[arg(long)]
    pub json: bool,
}

/// The built-in shapes of the demo, with their names.
pub fn demo_shapes() -> CliResult<Vec<(&'static str, TriMesh)>> {
    Ok(vec![
        ("icosphere", shapes::icosphere(3)?),
        ("torus", shapes::torus(1.0, 0.3, 48, 24)?),
        ("double-torus", shapes::double_torus(16, 3, 0.4)?),
        ("pants", shapes::pants(16, 3, 0.2)?),
        ("disk", shapes::disk(1.0, 8, 32)?),
        ("cube", shapes::cube()?),
    ])
}

/// Runs the demo.
pub fn run(args: &Args) -> CliResult {
    std::fs::create_dir_all(&args.out).map_err(CliError::io(&args.out))?;
    TO_STDERR.store(args.json, Ordering::Relaxed);
    say!("meridian demo -> {}", args.out.display());
    topology_step(&args.out)?;
    fairing_step()?;
    geodesic_step(&args.out)?;
    parameterization_step()?;
    registration_step()?;
    inside_outside_step()?;
    let interpolation = super::sdf::demo_step()?;
    let reconstruction = reconstruction_step()?;
    deformation_step(&args.out)?;
    let remeshing = remeshing_step(&args.out)?;
    let (md, html) =
        super::demo_report::write_report(&args.out, &reconstruction, &interpolation, &remeshing)?;
    if args.json {
        let pictures = args.out.join("pictures");
        let mut names: Vec<String> = std::fs::read_dir(&pictures)
            .map_err(CliError::io(&pictures))?
            .filter_map(|e| e.ok().map(|e| e.file_name().to_string_lossy().into_owned()))
            .collect();
        names.sort();
        let json = serde_json::json!({
            "out": args.out,
            "report_md": md,
            "report_html": html,
            "pictures": names,
        });
        println!("{}", serde_json::to_string_pretty(&json).map_err(CliError::json)?);
        return Ok(());
    }
    say!(
        "\n== report ==\nwrote {} and {} (pictures in {})",
        md.display(),
        html.display(),
        args.out.join("pictures").display()
    );
    Ok(())
}

/// Step 1: topology of each shape, and the shape written in every mesh format (then read back
/// to check the round trip).
fn topology_step(out: &Path) -> CliResult {
    say!("\n== topology and file formats ==");
    say!(
        "{:<14} {:>7} {:>7} {:>6} {:>5} {:>6} {:>8} {:>11}",
        "shape",
        "V",
        "F",
        "chi",
        "genus",
        "loops",
        "closed",
        "round trip"
    );
    for (name, mesh) in demo_shapes()? {
        let r = MeshReport::new(&mesh);
        let mut ok = 0;
        let formats = ["obj", "ply", "off", "stl", "glb"];
        for ext in formats {
            let path = out.join(format!("{name}.{ext}"));
            io::write(&path, &mesh)?;
            let back = io::read(&path)?;
            if back.n_faces() == mesh.n_faces()
                && back.topology().euler_characteristic() == r.euler_characteristic
            {
                ok += 1;
            }
        }
        let genus = r.genus.map_or_else(|| "-".to_string(), |g| g.to_string());
        say!(
            "{:<14} {:>7} {:>7} {:>6} {:>5} {:>6} {:>8} {:>8}/{}",
            name,
            r.vertices,
            r.faces,
            r.euler_characteristic,
            genus,
            r.boundary_loops,
            if r.closed { "yes" } else { "no" },
            ok,
            formats.len()
        );
    }
    Ok(())
}

/// Step 2: geodesic distances from one vertex of an icosphere by every method, against the exact
/// polyhedral distance; the heat distances are written as a coloured GLB.
fn geodesic_step(out: &Path) -> CliResult {
    use meridian_geodesics::{dijkstra_distance, exact_distance, fmm_distance, heat_distance};
    say!("\n== geodesics (icosphere(4), source vertex 0) ==");
    let sphere = shapes::icosphere(4)?;
    let err = CliError::demo("geodesics");
    let exact = exact_distance(&sphere, &[0]).map_err(err)?;
    type DistanceFn = fn(&TriMesh, &[u32]) -> meridian_geodesics::Result<Vec<f64>>;
    let methods: [(&str, DistanceFn); 3] =
        [("heat", heat_distance), ("fast marching", fmm_distance), ("dijkstra", dijkstra_distance)];
    let max = exact.iter().copied().fold(0.0, f64::max);
    say!("{:<14} {:>16} {:>16}", "method", "mean |d-exact|/max", "max |d-exact|/max");
    for (name, f) in methods {
        let d = f(&sphere, &[0]).map_err(CliError::demo("geodesics"))?;
        let errs: Vec<f64> = d.iter().zip(&exact).map(|(a, b)| (a - b).abs() / max).collect();
        let mean = errs.iter().sum::<f64>() / errs.len() as f64;
        let worst = errs.iter().copied().fold(0.0, f64::max);
        say!("{name:<14} {mean:>16.3e} {worst:>16.3e}");
        if name == "heat" {
            let path = out.join("geodesic-heat.glb");
            let bytes = io::write_glb(&sphere, Some(&d))?;
            std::fs::write(&path, bytes).map_err(CliError::io(&path))?;
        }
    }
    Ok(())
}

/// Step 3: a bent grid (a disk-like half cylinder) flattened by every parameterization method.
fn parameterization_step() -> CliResult {
    use meridian_parameterization::{Method, testing::demo};
    say!("\n== parameterization (16x16 grid bent into a half cylinder) ==");
    say!(
        "{:<10} {:>8} {:>12} {:>12} {:>10}",
        "method",
        "flipped",
        "angle mean",
        "area mean",
        "stretch L2"
    );
    for (name, m) in [
        ("tutte", Method::Tutte),
        ("harmonic", Method::Harmonic),
        ("mvc", Method::MeanValue),
        ("lscm", Method::Lscm),
        ("scp", Method::Spectral),
    ] {
        let s = demo(m).map_err(CliError::demo("parameterization"))?;
        say!(
            "{name:<10} {:>8} {:>12.3e} {:>12.3e} {:>10.4}",
            s.flipped,
            s.angle_mean,
            s.area_mean,
            s.stretch_l2
        );
    }
    Ok(())
}

/// Step 2: built-in shapes noised along normals (σ = 1% of the bounding-box diagonal, seed 7),
/// faired by every method, measured against the clean analytic surface.
fn fairing_step() -> CliResult {
    say!("\n== fairing (noise σ = 1% of the bbox diagonal, seed 7) ==");
    say!(
        "{:<9} {:<32} {:>10} {:>10} {:>12} {:>12}",
        "shape",
        "method",
        "rms before",
        "rms after",
        "|θ-60°| bef",
        "|θ-60°| aft"
    );
    for r in meridian_fairing::testing::fairing_demo(0.01, 7).map_err(CliError::demo("fairing"))? {
        say!(
            "{:<9} {:<32} {:>10.5} {:>10.5} {:>12.2} {:>12.2}",
            r.shape,
            r.method,
            r.before.rms,
            r.after.rms,
            r.quality_before.mean_angle_deviation,
            r.quality_after.mean_angle_deviation
        );
    }
    Ok(())
}

/// Step 5: a built-in asymmetric shape moved by a known motion (25°, 10% shift) and registered
/// back by ICP; the error of the recovered motion.
fn registration_step() -> CliResult {
    use meridian_registration::{Method, testing::demo::known_motion};
    say!("\n== registration (known motion: 25 degrees, 10% of the diagonal) ==");
    say!("{:<16} {:>10} {:>14} {:>16}", "method", "iterations", "rotation err°", "translation err");
    for (name, m) in
        [("point-to-point", Method::PointToPoint), ("point-to-plane", Method::PointToPlane)]
    {
        let r = known_motion(m, 7).map_err(CliError::demo("registration"))?;
        say!(
            "{name:<16} {:>10} {:>14.2e} {:>16.2e}",
            r.registration.iterations,
            r.rotation_error_degrees,
            r.translation_error
        );
    }
    Ok(())
}

/// Step 6: the built-in torus with 1%, 5% and 10% of its faces removed (seed 7); the fraction of
/// a 24³ grid whose inside/outside label still matches the closed torus's, per method.
fn inside_outside_step() -> CliResult {
    use meridian_inside_outside::testing::{METHODS, holes_experiment};
    const N: usize = 24;
    say!(
        "\n== inside-outside (torus with holes, {N}³ grid, seed 7): labels as the closed torus =="
    );
    let mut header = format!("{:<8} {:>7}", "removed", "faces");
    for name in &METHODS {
        header.push_str(&format!(" {name:>8}"));
    }
    say!("{header}");
    let torus = shapes::torus(1.0, 0.3, 48, 24)?;
    for fraction in [0.01, 0.05, 0.10] {
        let r =
            holes_experiment(&torus, fraction, 7, N).map_err(CliError::demo("inside-outside"))?;
        let removed = format!("{:.0}%", fraction * 100.0);
        let mut row = format!("{removed:<8} {:>7}", r.removed);
        for (_, a) in &r.agreement {
            row.push_str(&format!(" {a:>8.4}"));
        }
        say!("{row}");
    }
    Ok(())
}

/// Step: a torus sampled, its connectivity and normals dropped, normals estimated and oriented,
/// the surface reconstructed by screened Poisson; distances to the original surface. Returns the
/// torus and its reconstruction (for the report's pictures).
fn reconstruction_step() -> CliResult<(TriMesh, TriMesh)> {
    use meridian_mesh_core::sampling::sample_uniform;
    use meridian_mesh_core::spatial::MeshBvh;
    use meridian_reconstruction::{PoissonParams, reconstruct};
    say!("\n== reconstruction (torus, 20,000 points without normals, depth 6) ==");
    let torus = shapes::torus(1.0, 0.3, 96, 48)?;
    let points: Vec<_> = sample_uniform(&torus, 20_000, 3)?.into_iter().map(|s| s.point).collect();
    let here = Path::new("torus samples");
    let cloud = meridian_mesh_core::PointCloud::new(points)?;
    let (normals, report) =
        super::normals::estimate(here, &cloud, 10, super::normals::Orient::Mst)?;
    let rec =
        reconstruct(cloud.positions(), &normals, &PoissonParams { depth: 6, ..Default::default() })
            .map_err(CliError::demo("reconstruction"))?;
    let bvh = MeshBvh::new(&torus);
    let d: Vec<f64> = bvh
        .closest_points(rec.mesh.positions(), None)?
        .iter()
        .map(|c| c.map_or(f64::INFINITY, |c| c.distance_squared.sqrt()))
        .collect();
    let mean = d.iter().sum::<f64>() / d.len() as f64;
    let max = d.iter().copied().fold(0.0, f64::max);
    let topo = rec.mesh.topology();
    say!("{}", super::normals::describe(&report));
    say!(
        "{} vertices, {} faces, closed {}, genus {}; distance to the torus: mean {mean:.2e}, max {max:.2e} (tube radius 0.3)",
        rec.mesh.n_vertices(),
        rec.mesh.n_faces(),
        topo.is_closed(),
        topo.genus().map_or("-".to_string(), |g| g.to_string()),
    );
    Ok((torus, rec.mesh))
}

/// Step 7: the built-in bar bent by two handles (one end fixed, the other turned 90°) with every
/// deformation method; the spokes-and-rims ARAP energy of each result (lower is more rigid).
fn deformation_step(out: &Path) -> CliResult {
    say!("\n== deformation (bar bent 90 degrees by two end handles) ==");
    let (bar, results) =
        meridian_deformation::testing::bend_demo().map_err(CliError::demo("deformation"))?;
    say!("{:<16} {:>14} {:>10} {:>12}", "method", "arap energy", "iterations", "handle err");
    for r in results {
        say!(
            "{:<16} {:>14.6e} {:>10} {:>12.1e}",
            r.method,
            r.arap_energy,
            r.iterations,
            r.handle_error
        );
        let name: String = r.method.chars().filter(|c| c.is_alphanumeric()).collect();
        let path = out.join(format!("bar-{name}.obj"));
        io::write(&path, &bar.with_positions(r.positions)?)?;
    }
    Ok(())
}

/// Step 8: decimation, isotropic remeshing and hole filling of built-in shapes (see
/// `demo_remeshing`); each output is written beside the report.
fn remeshing_step(out: &Path) -> CliResult<Vec<super::demo_remeshing::Pair>> {
    say!("\n== remeshing (torus to 10%, thin torus remeshed, sphere with two holes filled) ==");
    say!(
        "{:<20} {:>7} {:>7} {:>10} {:>10} {:>10}  {}",
        "operation",
        "faces",
        "after",
        "min angle",
        "after",
        "Hausdorff",
        "note"
    );
    let pairs = super::demo_remeshing::remeshing_demo()?;
    for p in &pairs {
        let q = &p.quality;
        say!(
            "{:<20} {:>7} {:>7} {:>9.1}° {:>9.1}° {:>10.2e}  {}",
            p.name,
            q.faces_before,
            q.faces_after,
            q.min_angle_before,
            q.min_angle,
            q.hausdorff,
            p.note
        );
        let name: String = p.name.chars().filter(|c| c.is_alphanumeric()).collect();
        io::write(out.join(format!("remeshing-{name}.obj")), &p.after)?;
    }
    Ok(pairs)
}
