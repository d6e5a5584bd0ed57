//! Getting started with `meridian-geodesics`: distances from a vertex by the heat method
//! (precomputed once, then one solve per source set) and exactly, and how far apart they are.
//!
//! `cargo run -p meridian-geodesics --example getting_started -- [MESH] [SOURCE]` (default: a
//! built-in icosphere, source vertex 0). Writes one distance per line to `distances.txt` in the
//! system's temporary folder.
#![allow(clippy::print_stdout)]

use std::io::Write;

use meridian_geodesics::{HeatParams, HeatSolver, SurfacePoint, exact_distance};
use meridian_mesh_core::{io, shapes};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let mesh = match args.next() {
        Some(path) => io::read(&path)?,
        None => shapes::icosphere(3)?,
    };
    let source: u32 = args.next().map_or(Ok(0), |s| s.parse())?;
    // The factorisations happen once here; each `distance` call is two back-substitutions.
    let heat = HeatSolver::new(&mesh, &HeatParams::default())?;
    let approx = heat.distance(&[SurfacePoint::Vertex(source)])?;
    let exact = exact_distance(&mesh, &[source])?;
    let (mut worst, mut sum, mut n) = (0.0f64, 0.0, 0usize);
    for (a, e) in approx.iter().zip(&exact) {
        if e.is_finite() {
            worst = worst.max((a - e).abs());
            sum += (a - e).abs();
            n += 1;
        }
    }
    let far = exact.iter().copied().filter(|d| d.is_finite()).fold(0.0, f64::max);
    println!("farthest vertex from {source}: {far:.6} (exact)");
    println!(
        "heat method against exact: mean error {:.3e}, largest {:.3e} ({:.2}% of the farthest)",
        sum / n.max(1) as f64,
        worst,
        100.0 * worst / far.max(f64::MIN_POSITIVE)
    );
    let out = std::env::temp_dir().join("distances.txt");
    let mut w = std::io::BufWriter::new(std::fs::File::create(&out)?);
    for d in &approx {
        writeln!(w, "{d}")?;
    }
    println!("wrote {}", out.display());
    Ok(())
}
