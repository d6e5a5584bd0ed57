//! `meridian demo`: runs on built-in procedural shapes and writes the results to a folder.
//!
//! Each step prints what it did; later crates add steps (fairing, geodesics, ...). Everything is
//! deterministic: the shapes are procedural and every random step has a fixed seed.

use std::path::{Path, PathBuf};

use meridian_mesh_core::{TriMesh, io, shapes};

use crate::error::{CliError, CliResult};
use crate::report::MeshReport;

/// Arguments of `meridian demo`.
#[derive(clap::Args)]
pub struct Args {
    /// Output folder (created if missing).
    #[arg(long, default_value = "out/demo")]
    pub out: PathBuf,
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
    println!("meridian demo -> {}", args.out.display());
    topology_step(&args.out)?;
    Ok(())
}

/// Step 1: topology of each shape, and the shape written in every mesh format (then read back
/// to check the round trip).
fn topology_step(out: &Path) -> CliResult {
    println!("\n== topology and file formats ==");
    println!(
        "{:<14} {:>7} {:>7} {:>6} {:>5} {:>6} {:>8} {:>11}",
        "shape", "V", "F", "chi", "genus", "loops", "closed", "round trip"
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
        println!(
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
