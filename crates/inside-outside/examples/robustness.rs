//! Robustness figures: punch holes in closed dev meshes (remove 1%, 5%, 10% of the faces, seed 7)
//! and report, per method, the fraction of grid points whose label matches the closed original's
//! (labelled by the exact winding number of the intact mesh); see
//! `meridian_inside_outside::testing`.
//!
//! Needs the `testing` feature, which holds the fixtures.
//!
//! `cargo run --release -p meridian-inside-outside --features testing --example robustness [N]`
//! (grid N³, default 40).
#![allow(clippy::print_stdout)]

use std::path::PathBuf;

use meridian_inside_outside::testing::{METHODS, holes_experiment};

fn main() {
    let n: usize = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(40);
    let dir = std::env::var_os("MERIDIAN_DATA").map(PathBuf::from).unwrap_or_else(|| {
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/meshes")
    });
    let names = METHODS;
    println!("grid {n}³, seed 7; agreement with the closed mesh's labels");
    println!("| mesh | faces | removed | {} |", names.join(" | "));
    println!("|---|---|---|{}", "---|".repeat(names.len()));
    for name in ["spot.obj", "fandisk.off", "3holes.off", "fertility.off", "armadillo.obj"] {
        let mesh = meridian_mesh_core::io::read(dir.join(name)).expect("mesh");
        for fraction in [0.01, 0.05, 0.10] {
            let r = holes_experiment(&mesh, fraction, 7, n).expect("experiment");
            let row: Vec<String> = r.agreement.iter().map(|m| format!("{:.4}", m.1)).collect();
            println!(
                "| {name} | {} | {:.0}% ({}) | {} |",
                r.faces,
                fraction * 100.0,
                r.removed,
                row.join(" | ")
            );
        }
    }
}
