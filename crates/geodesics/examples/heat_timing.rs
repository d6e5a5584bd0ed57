//! Heat method precompute and one-source solve timings on a mesh file:
//! `cargo run --release -p meridian-geodesics --example heat_timing -- MESH [RUNS]`.

use std::time::Instant;

use meridian_geodesics::{HeatParams, HeatSolver, SurfacePoint};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let path = args.next().ok_or("usage: heat_timing MESH [RUNS]")?;
    let runs: usize = args.next().map_or(Ok(5), |r| r.parse())?;
    let mesh = meridian_mesh_core::io::read(std::path::Path::new(&path))?;
    let median = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        format!("min {:.1} / median {:.1} ms", v[0] * 1e3, v[v.len() / 2] * 1e3)
    };
    let mut pre = Vec::new();
    let mut solver = None;
    for _ in 0..runs {
        let t = Instant::now();
        solver = Some(HeatSolver::new(&mesh, &HeatParams::default())?);
        pre.push(t.elapsed().as_secs_f64());
    }
    let solver = solver.ok_or("RUNS must be positive")?;
    let mut one = Vec::new();
    let mut d = Vec::new();
    for _ in 0..runs {
        let t = Instant::now();
        d = solver.distance(&[SurfacePoint::Vertex(0)])?;
        one.push(t.elapsed().as_secs_f64());
    }
    eprintln!(
        "precompute {}, one source {} (max distance {:.9})",
        median(pre),
        median(one),
        d.iter().cloned().fold(0.0, f64::max)
    );
    Ok(())
}
