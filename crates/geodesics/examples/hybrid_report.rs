//! Accuracy and time of the crease-aware hybrid against plain heat and exact geodesics.
//!
//! `cargo run --release -p meridian-geodesics --example hybrid_report -- [MESH...] [--crease DEG]
//! [--rings K] [--iters N] [--radius R] [--chain C] [--sources S]`
//!
//! MESH is a path, a dev mesh name under `$MERIDIAN_DATA` (default `fandisk.off`), `cube:N`
//! (the unit cube with 2^N squares per side), `ico:N`, `bevel:N:K` (the bevelled cube with N
//! squares per side and bevels K squares wide), `bracket:R` (the L-shaped bracket with two
//! drilled holes, R rings around each) or `plate:N` (a plate with two holes of N sides, the
//! double torus of thickness ¼). For each mesh and each of S sources (vertices spread by a
//! fixed stride), prints the relative errors against the exact method (per vertex
//! `|d − exact| / exact`, sources excluded; and `|d − exact| / max exact`) of heat, of the hybrid
//! with the first crease rule (the angle alone, 60°, networks of 12) and of the hybrid with the
//! given rule (default: [`CreaseRule::default`]; `--crease` and `--chain` set its angle and
//! network size), overall and on the vertices within 2 rings of a crease (the given rule's cut
//! vertices), and the timings.
#![allow(clippy::print_stdout, clippy::unwrap_used, missing_docs)]

use std::path::PathBuf;
use std::time::Instant;

use meridian_geodesics::hybrid::{CreaseRule, HybridParams, HybridSolver};
use meridian_geodesics::{ExactGeodesics, ExactParams, HeatParams, HeatSolver, SurfacePoint};
use meridian_mesh_core::TriMesh;

fn load(name: &str) -> Option<TriMesh> {
    if let Some(n) = name.strip_prefix("cube:") {
        let c = meridian_mesh_core::shapes::cube().unwrap();
        return Some(meridian_mesh_core::subdivide::midpoint_n(&c, n.parse().unwrap()).unwrap());
    }
    if let Some(nk) = name.strip_prefix("bevel:") {
        let (n, k) = nk.split_once(':').unwrap();
        return Some(
            meridian_mesh_core::shapes::bevelled_cube(n.parse().unwrap(), k.parse().unwrap())
                .unwrap(),
        );
    }
    if let Some(r) = name.strip_prefix("bracket:") {
        return Some(meridian_mesh_core::shapes::bracket(r.parse().unwrap()).unwrap());
    }
    if let Some(n) = name.strip_prefix("plate:") {
        return Some(
            meridian_mesh_core::shapes::double_torus(n.parse().unwrap(), 3, 0.25).unwrap(),
        );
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
            "--crease" => params.crease.angle = args[i + 1].parse().unwrap(),
            "--rings" => params.band_rings = args[i + 1].parse().unwrap(),
            "--iters" => params.iterations = args[i + 1].parse().unwrap(),
            "--radius" => params.source_radius = args[i + 1].parse().unwrap(),
            "--chain" => params.crease.min_network = args[i + 1].parse().unwrap(),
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
        "crease rule {:?}, band rings {}, iterations {}, source radius {}, {} sources per mesh",
        params.crease, params.band_rings, params.iterations, params.source_radius, n_sources
    );
    let old = HybridParams { crease: CreaseRule::angle_only(60.0, 12), ..params.clone() };
    for name in &meshes {
        let Some(mesh) = load(name) else { continue };
        let t = Instant::now();
        let heat = HeatSolver::new(&mesh, &HeatParams::default());
        let t_heat_pre = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let hybrid = HybridSolver::new(&mesh, &params);
        let t_hyb_pre = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let first = HybridSolver::new(&mesh, &old);
        let t_old_pre = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let exact = ExactGeodesics::new(&mesh);
        let t_ex_pre = t.elapsed().as_secs_f64();
        let (heat, hybrid, first, exact) = match (heat, hybrid, first, exact) {
            (Ok(h), Ok(y), Ok(o), Ok(e)) => (h, y, o, e),
            (h, y, o, e) => {
                println!(
                    "\n{name}: skipped: heat {:?}, hybrid {:?}, old hybrid {:?}, exact {:?}",
                    h.err(),
                    y.err(),
                    o.err(),
                    e.err()
                );
                continue;
            }
        };
        let near = near_barrier(&mesh, &hybrid, 2);
        let n_near = near.iter().filter(|&&b| b).count();
        println!(
            "\n{name}: {} vertices, {} faces; {n_near} vertices within 2 rings of a crease",
            mesh.n_vertices(),
            mesh.n_faces(),
        );
        for (label, s) in [("rule", &hybrid), ("old rule (60°, 12)", &first)] {
            println!(
                "  {label}: {} barrier edges, {} patches, band {:.1}% of faces",
                s.barriers().len(),
                s.patches().patches.len(),
                100.0 * s.band_fraction(),
            );
        }
        let nv = mesh.n_vertices() as u32;
        let stride = (nv / n_sources as u32).max(1);
        // Accumulators of heat, the old hybrid and the hybrid: [all, near].
        let mut acc = [[Acc::default(); 2]; 3];
        let mut time = [0.0f64; 4];
        for k in 0..n_sources as u32 {
            let src = [SurfacePoint::Vertex((k * stride + stride / 3) % nv)];
            let t = Instant::now();
            let e = exact.propagate(&src, &ExactParams::default()).unwrap().into_distances();
            time[3] += t.elapsed().as_secs_f64();
            let mut run = |i: usize, f: &dyn Fn() -> Vec<f64>| {
                let t = Instant::now();
                let d = f();
                time[i] += t.elapsed().as_secs_f64();
                d
            };
            let fields = [
                run(0, &|| heat.distance(&src).unwrap()),
                run(1, &|| first.distance(&src).unwrap()),
                run(2, &|| hybrid.distance(&src).unwrap()),
            ];
            let scale = e.iter().cloned().filter(|x| x.is_finite()).fold(0.0, f64::max);
            for (a, d) in acc.iter_mut().zip(&fields) {
                for v in 0..mesh.n_vertices() {
                    a[0].add(d[v], e[v], scale);
                    if near[v] {
                        a[1].add(d[v], e[v], scale);
                    }
                }
            }
        }
        let ns = n_sources as f64;
        println!(
            "{:<26} {:>10} {:>10} {:>10} {:>10}",
            "method / vertices", "mean rel", "max rel", "mean/diam", "max/diam"
        );
        for (where_, w) in [("all", 0), ("near creases", 1)] {
            for (label, a) in ["heat", "hybrid, old rule", "hybrid"].iter().zip(&acc) {
                println!("{:<26} {}", format!("{label} {where_}"), a[w].row());
            }
        }
        println!(
            "time (s): heat precompute {t_heat_pre:.4} per source {:.4} | old hybrid precompute \
             {t_old_pre:.4} per source {:.4} | hybrid precompute {t_hyb_pre:.4} per source {:.4} \
             | exact precompute {t_ex_pre:.4} per source {:.4}",
            time[0] / ns,
            time[1] / ns,
            time[2] / ns,
            time[3] / ns
        );
    }
}
