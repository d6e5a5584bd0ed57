//! Computes distances from one vertex with a chosen method and writes one value per line.
//!
//! `cargo run --release -p meridian-geodesics --example dump -- MESH METHOD SOURCE OUT [OFF]`
//! where MESH is an `.off`/`.obj` file or `ico:N` (an icosphere), METHOD is `exact`, `fmm` or
//! `dijkstra`, and OFF (optional) receives the mesh as read, for comparison with other tools.
//! (A stop-gap reader until `meridian_mesh_core::io` lands; OBJ/OFF polygons are fanned.)
#![allow(clippy::print_stdout, clippy::unwrap_used, missing_docs)]

use std::io::Write;
use std::time::Instant;

use meridian_geodesics::{
    ExactGeodesics, ExactParams, SurfacePoint, dijkstra_distance, fmm_distance,
};
use meridian_mesh_core::TriMesh;
use meridian_mesh_core::nalgebra::Point3;

fn read(path: &str) -> TriMesh {
    if let Some(n) = path.strip_prefix("ico:") {
        return meridian_mesh_core::shapes::icosphere(n.parse().unwrap()).unwrap();
    }
    let text = std::fs::read_to_string(path).unwrap();
    let (mut p, mut f) = (Vec::new(), Vec::new());
    let fan = |f: &mut Vec<[u32; 3]>, idx: &[u32]| {
        for i in 1..idx.len() - 1 {
            f.push([idx[0], idx[i], idx[i + 1]]);
        }
    };
    if path.ends_with(".off") {
        let mut tok =
            text.lines().filter(|l| !l.starts_with('#')).flat_map(|l| l.split_whitespace());
        tok.next();
        let nv: usize = tok.next().unwrap().parse().unwrap();
        let nf: usize = tok.next().unwrap().parse().unwrap();
        tok.next();
        for _ in 0..nv {
            let c: Vec<f64> = (0..3).map(|_| tok.next().unwrap().parse().unwrap()).collect();
            p.push(Point3::new(c[0], c[1], c[2]));
        }
        for _ in 0..nf {
            let k: usize = tok.next().unwrap().parse().unwrap();
            let idx: Vec<u32> = (0..k).map(|_| tok.next().unwrap().parse().unwrap()).collect();
            fan(&mut f, &idx);
        }
    } else {
        for l in text.lines() {
            let mut it = l.split_whitespace();
            match it.next() {
                Some("v") => {
                    let c: Vec<f64> = it.take(3).map(|x| x.parse().unwrap()).collect();
                    p.push(Point3::new(c[0], c[1], c[2]));
                }
                Some("f") => {
                    let idx: Vec<u32> = it
                        .map(|x| {
                            let i: i64 = x.split('/').next().unwrap().parse().unwrap();
                            if i < 0 { (p.len() as i64 + i) as u32 } else { (i - 1) as u32 }
                        })
                        .collect();
                    fan(&mut f, &idx);
                }
                _ => {}
            }
        }
    }
    TriMesh::new(p, f).unwrap()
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
        "dijkstra" => dijkstra_distance(&mesh, &[src]).unwrap(),
        m => panic!("unknown method {m}"),
    };
    eprintln!("{} total {:.3}s", args[2], t0.elapsed().as_secs_f64());
    let mut w = std::io::BufWriter::new(std::fs::File::create(&args[4]).unwrap());
    for x in d {
        writeln!(w, "{x:.17e}").unwrap();
    }
}
