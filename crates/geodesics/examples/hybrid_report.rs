//! Accuracy and time of the crease-aware hybrid against plain heat and exact geodesics.
//!
//! `cargo run --release -p meridian-geodesics --example hybrid_report -- [MESH...] [--crease DEG]
//! [--rings K] [--iters N] [--radius R] [--chain C] [--sources S]`
//!
//! MESH is a path, a dev mesh name under `$MERIDIAN_DATA` (default `fandisk.off`), `cube:N`
//! (the unit cube with 2^N squares per side) or `ico:N`. For each mesh and each of S sources
//! (vertices spread by a fixed stride), prints the relative errors against the exact method
//! (per vertex `|d − exact| / exact`, sources excluded; and `|d − exact| / max exact`) overall and
//! on the vertices within 2 rings of a barrier vertex, and the timings.
#![allow(clippy::print_stdout, clippy::unwrap_used, missing_docs)]

use std::path::PathBuf;
use std::time::Instant;

use meridian_geodesics::hybrid::{HybridParams, HybridSolver};
use meridian_geodesics::{ExactGeodesics, ExactParams, HeatParams, HeatSolver, SurfacePoint};
use meridian_mesh_core::TriMesh;

fn load(name: &str) -> Option<TriMesh> {
    if let Some(n) = name.strip_prefix("cube:") {
        let c = meridian_mesh_core::shapes::cube().unwrap();
        return Some(meridian_mesh_core::subdivide::midpoint_n(&c, n.parse().unwrap()).unwrap());
    }
    if let Some(n) = name.strip_prefix("ico:") {
        return Some(meridian_mesh_core::shapes::icosphere(n.parse().unwrap()).unwrap());
    }
    let direct = PathBuf::from(name);
    let path = if direct.exists() {
        direct
    } else {
        let root = std::env::var("MERIDIAN_DATA").map(PathBuf::from).unwrap_or_else(|_| {
            PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/meshes")
        });
        root.join(name)
    };
    if !path.exists() {
        println!("{name}: not found ({}), skipped", path.display());
        return None;
    }
    Some(meridian_mesh_core::io::read(&path).unwrap())
}

/// Vertices within `k` edge rings of a cut vertex.
fn near_barrier(mesh: &TriMesh, solver: &HybridSolver, k: u32) -> Vec<bool> {
    let mut near = solver.patches().is_cut.clone();
    for _ in 0..k {
        let mut next = near.clone();
        for &[a, b] in mesh.edges().vertices() {
            if near[a as usize] || near[b as usize] {
                next[a as usize] = true;
                next[b as usize] = true;
            }
        }
        near = next;
    }
    near
}

#[derive(Default, Clone, Copy)]
struct Acc {
    sum_rel: f64,
    max_rel: f64,
    sum_sc: f64,
    max_sc: f64,
    n: usize,
}

impl Acc {
    fn add(&mut self, d: f64, e: f64, scale: f64) {
        if !(e > 0.0 && e.is_finite()) {
            return;
        }
        let err = (d - e).abs();
        self.sum_rel += err / e;
        self.max_rel = self.max_rel.max(err / e);
        self.sum_sc += err / scale;
        self.max_sc = self.max_sc.max(err / scale);
        self.n += 1;
    }
    fn row(&self) -> String {
        let n = self.n.max(1) as f64;
        format!(
            "{:>9.4}% {:>9.3}% {:>9.4}% {:>9.3}%",
            100.0 * self.sum_rel / n,
            100.0 * self.max_rel,
            100.0 * self.sum_sc / n,
            100.0 * self.max_sc
        )
    }
}

fn main() {
    let mut meshes = Vec::new();
    let mut params = HybridParams::default();
    let mut n_sources = 5usize;
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut i = 0;
    while i < args.len() {
        match args[i].as_str() {
            "--crease" => params.crease_angle = args[i + 1].parse().unwrap(),
            "--rings" => params.band_rings = args[i + 1].parse().unwrap(),
            "--iters" => params.iterations = args[i + 1].parse().unwrap(),
            "--radius" => params.source_radius = args[i + 1].parse().unwrap(),
            "--chain" => params.min_chain = args[i + 1].parse().unwrap(),
            "--sources" => n_sources = args[i + 1].parse().unwrap(),
            m => {
                meshes.push(m.to_string());
                i += 1;
                continue;
            }
        }
        i += 2;
    }
    if meshes.is_empty() {
        meshes.push("fandisk.off".into());
    }
    println!(
        "crease angle {}°, band rings {}, iterations {}, source radius {}, {} sources per mesh",
        params.crease_angle, params.band_rings, params.iterations, params.source_radius, n_sources
    );
    for name in &meshes {
        let Some(mesh) = load(name) else { continue };
        let t = Instant::now();
        let heat = HeatSolver::new(&mesh, &HeatParams::default());
        let t_heat_pre = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let hybrid = HybridSolver::new(&mesh, &params);
        let t_hyb_pre = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let exact = ExactGeodesics::new(&mesh);
        let t_ex_pre = t.elapsed().as_secs_f64();
        let (heat, hybrid, exact) = match (heat, hybrid, exact) {
            (Ok(h), Ok(y), Ok(e)) => (h, y, e),
            (h, y, e) => {
                println!(
                    "\n{name}: skipped: heat {:?}, hybrid {:?}, exact {:?}",
                    h.err(),
                    y.err(),
                    e.err()
                );
                continue;
            }
        };
        let near = near_barrier(&mesh, &hybrid, 2);
        let n_near = near.iter().filter(|&&b| b).count();
        println!(
            "\n{name}: {} vertices, {} faces, {} barrier edges, {} patches, band {:.1}% of faces, \
             {} vertices within 2 rings of a barrier",
            mesh.n_vertices(),
            mesh.n_faces(),
            hybrid.barriers().len(),
            hybrid.patches().patches.len(),
            100.0 * hybrid.band_fraction(),
            n_near
        );
        let nv = mesh.n_vertices() as u32;
        let stride = (nv / n_sources as u32).max(1);
        let (mut h_all, mut h_near, mut y_all, mut y_near) =
            (Acc::default(), Acc::default(), Acc::default(), Acc::default());
        let (mut th, mut ty, mut te) = (0.0, 0.0, 0.0);
        for k in 0..n_sources as u32 {
            let src = [SurfacePoint::Vertex((k * stride + stride / 3) % nv)];
            let t = Instant::now();
            let e = exact.propagate(&src, &ExactParams::default()).unwrap().into_distances();
            te += t.elapsed().as_secs_f64();
            let t = Instant::now();
            let h = heat.distance(&src).unwrap();
            th += t.elapsed().as_secs_f64();
            let t = Instant::now();
            let y = hybrid.distance(&src).unwrap();
            ty += t.elapsed().as_secs_f64();
            let scale = e.iter().cloned().filter(|x| x.is_finite()).fold(0.0, f64::max);
            for v in 0..mesh.n_vertices() {
                h_all.add(h[v], e[v], scale);
                y_all.add(y[v], e[v], scale);
                if near[v] {
                    h_near.add(h[v], e[v], scale);
                    y_near.add(y[v], e[v], scale);
                }
            }
        }
        let ns = n_sources as f64;
        println!(
            "{:<22} {:>10} {:>10} {:>10} {:>10}",
            "method / vertices", "mean rel", "max rel", "mean/diam", "max/diam"
        );
        println!("{:<22} {}", "heat   all", h_all.row());
        println!("{:<22} {}", "hybrid all", y_all.row());
        println!("{:<22} {}", "heat   near barrier", h_near.row());
        println!("{:<22} {}", "hybrid near barrier", y_near.row());
        println!(
            "time (s): heat precompute {t_heat_pre:.4} per source {:.4} | hybrid precompute \
             {t_hyb_pre:.4} per source {:.4} | exact precompute {t_ex_pre:.4} per source {:.4}",
            th / ns,
            ty / ns,
            te / ns
        );
    }
}
