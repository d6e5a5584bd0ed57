//! Times exact distances (distances only) from one vertex and writes them as raw f64 bits.
//!
//! `cargo run --release -p meridian-geodesics --example exact_time -- MESH SOURCE RUNS [OUT]`
//! where MESH is an `.off`/`.obj` file or `ico:N`.
#![allow(clippy::print_stdout, clippy::unwrap_used, missing_docs)]

use std::io::Write;
use std::time::Instant;

use meridian_geodesics::{ExactGeodesics, ExactParams, SurfacePoint};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let mesh = match args[1].strip_prefix("ico:") {
        Some(n) => meridian_mesh_core::shapes::icosphere(n.parse().unwrap()).unwrap(),
        None => meridian_mesh_core::io::read(&args[1]).unwrap(),
    };
    let src: u32 = args[2].parse().unwrap();
    let runs: usize = args[3].parse().unwrap();
    let ex = ExactGeodesics::new(&mesh).unwrap();
    println!("after setup: {}", memory());
    let params = ExactParams { distances_only: true, ..Default::default() };
    let mut times = Vec::new();
    let mut last = None;
    for _ in 0..runs {
        let t = Instant::now();
        let f = ex.propagate(&[SurfacePoint::Vertex(src)], &params).unwrap();
        times.push(t.elapsed().as_secs_f64());
        last = Some(f);
    }
    let f = last.unwrap();
    println!("times {times:?} peak_windows {}", f.peak_windows());
    println!("after propagation: {}", memory());
    if let Some(out) = args.get(4) {
        let mut w = std::io::BufWriter::new(std::fs::File::create(out).unwrap());
        for d in f.distances() {
            w.write_all(&d.to_le_bytes()).unwrap();
        }
    }
}

/// The process's current and peak resident memory (Linux), to see what the propagation adds.
fn memory() -> String {
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    status
        .lines()
        .filter(|l| l.starts_with("VmRSS") || l.starts_with("VmHWM"))
        .map(|l| l.split_whitespace().collect::<Vec<_>>().join(" "))
        .collect::<Vec<_>>()
        .join(", ")
}
