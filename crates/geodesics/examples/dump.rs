//! Computes distances from one vertex with a chosen method and writes one value per line.
//!
//! `cargo run --release -p meridian-geodesics --example dump -- MESH METHOD SOURCE OUT [OFF]`
//! where MESH is an `.off`/`.obj` file or `ico:N` (an icosphere), METHOD is `exact`, `fmm` or
//! `dijkstra`, and OFF (optional) receives the mesh as read, for comparison with other tools.
#![allow(clippy::print_stdout, clippy::unwrap_used, missing_docs)]

use std::io::Write;
use std::time::Instant;

use meridian_geodesics::{
    ExactGeodesics, ExactParams, SurfacePoint, dijkstra_distance, fmm_distance,
};
use meridian_mesh_core::TriMesh;

fn read(path: &str) -> TriMesh {
    match path.strip_prefix("ico:") {
        Some(n) => meridian_mesh_core::shapes::icosphere(n.parse().unwrap()).unwrap(),
        None => meridian_mesh_core::io::read(path).unwrap(),
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let mesh = read(&args[1]);
    let src: u32 = args[3].parse().unwrap();
    if let Some(off) = args.get(5) {
        let mut w = std::io::BufWriter::new(std::fs::File::create(off).unwrap());
        writeln!(w, "OFF\n{} {} 0", mesh.n_vertices(), mesh.n_faces()).unwrap();
        for p in mesh.positions() {
            writeln!(w, "{:e} {:e} {:e}", p.x, p.y, p.z).unwrap();
        }
        for t in mesh.faces() {
            writeln!(w, "3 {} {} {}", t[0], t[1], t[2]).unwrap();
        }
    }
    let t0 = Instant::now();
    let d = match args[2].as_str() {
        "exact" => {
            let ex = ExactGeodesics::new(&mesh).unwrap();
            let t1 = Instant::now();
            let f = ex.propagate(&[SurfacePoint::Vertex(src)], &ExactParams::default()).unwrap();
            eprintln!("propagate {:.3}s, {} windows", t1.elapsed().as_secs_f64(), f.n_windows());
            f.into_distances()
        }
        "fmm" => fmm_distance(&mesh, &[src]).unwrap(),
        "heat" | "heat-igl" => {
            use meridian_geodesics::heat::{HeatParams, HeatSolver, MassKind};
            let params = if args[2] == "heat" {
                HeatParams { boundary: meridian_geodesics::Boundary::Neumann, ..Default::default() }
            } else {
                HeatParams { mass: MassKind::Voronoi, ..Default::default() }
            };
            let solver = HeatSolver::new(&mesh, &params).unwrap();
            let t1 = Instant::now();
            eprintln!("heat precompute {:.3}s", t1.duration_since(t0).as_secs_f64());
            let d = solver.distance(&[SurfacePoint::Vertex(src)]).unwrap();
            eprintln!("heat solve {:.3}s", t1.elapsed().as_secs_f64());
            d
        }
        "dijkstra" => dijkstra_distance(&mesh, &[src]).unwrap(),
        m => panic!("unknown method {m}"),
    };
    eprintln!("{} total {:.3}s", args[2], t0.elapsed().as_secs_f64());
    let mut w = std::io::BufWriter::new(std::fs::File::create(&args[4]).unwrap());
    for x in d {
        writeln!(w, "{x:.17e}").unwrap();
    }
}
