//! Robustness figures: punch holes in closed dev meshes (remove 1%, 5%, 10% of the faces, seeded)
//! and report, per method, the fraction of grid points whose label matches the closed original's
//! (labelled by the exact winding number of the intact mesh).
//!
//! `cargo run --release -p meridian-inside-outside --example robustness [N]` (grid N³, default 40).
#![allow(clippy::print_stdout)]

use std::path::PathBuf;

use meridian_inside_outside::FastParams;
use meridian_inside_outside::rays::RayParams;
use meridian_inside_outside::segment::{Grid, Method, segment_points};
use meridian_mesh_core::TriMesh;
use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_pcg::Pcg64;

fn punch(mesh: &TriMesh, fraction: f64, seed: u64) -> TriMesh {
    let mut idx: Vec<usize> = (0..mesh.n_faces()).collect();
    idx.shuffle(&mut Pcg64::seed_from_u64(seed));
    let remove = (fraction * mesh.n_faces() as f64).round() as usize;
    let mut keep = vec![true; mesh.n_faces()];
    for &f in &idx[..remove] {
        keep[f] = false;
    }
    let faces = mesh.faces().iter().zip(&keep).filter(|(_, k)| **k).map(|(f, _)| *f).collect();
    TriMesh::new(mesh.positions().to_vec(), faces).expect("punched")
}

fn main() {
    let n: usize = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(40);
    let dir = std::env::var_os("MERIDIAN_DATA").map(PathBuf::from).unwrap_or_else(|| {
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/meshes")
    });
    let methods = [
        ("gwn", Method::Gwn),
        ("fast", Method::Fast(FastParams::default())),
        ("parity", Method::Parity),
        ("rays (9)", Method::Rays(RayParams::default())),
    ];
    println!(
        "| mesh | removed | {} |",
        methods.iter().map(|m| m.0).collect::<Vec<_>>().join(" | ")
    );
    println!("|---|---|{}", "---|".repeat(methods.len()));
    for name in ["spot.obj", "fandisk.off", "3holes.off", "fertility.off", "armadillo.obj"] {
        let mesh = meridian_mesh_core::io::read(dir.join(name)).expect("mesh");
        let grid = Grid::around(&mesh, n).expect("grid");
        let q = grid.points();
        let truth = segment_points(&mesh, &q, &Method::Gwn).expect("truth");
        for fraction in [0.01, 0.05, 0.10] {
            let holed = punch(&mesh, fraction, 7);
            let row: Vec<String> = methods
                .iter()
                .map(|(_, m)| {
                    let s = segment_points(&holed, &q, m).expect("segment");
                    format!("{:.4}", s.agreement(&truth))
                })
                .collect();
            println!("| {name} | {:.0}% | {} |", fraction * 100.0, row.join(" | "));
        }
    }
}
