//! Getting started with `meridian-operators`: the cotangent Laplacian and mass matrix of a mesh,
//! one implicit smoothing step solved with the solver layer, and the curvatures.
//!
//! `cargo run -p meridian-operators --example getting_started -- [MESH]` (default: a built-in
//! icosphere).
#![allow(clippy::print_stdout)]

use meridian_mesh_core::{io, shapes};
use meridian_operators::curvature::{gaussian_curvature, mean_curvature};
use meridian_operators::faer::Mat;
use meridian_operators::laplacian::cotan_laplacian;
use meridian_operators::mass::{MassKind, mass_matrix, vertex_areas};
use meridian_operators::solver::{SpdSolver, add_scaled};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mesh = match std::env::args().nth(1) {
        Some(path) => io::read(&path)?,
        None => shapes::icosphere(3)?,
    };
    // libigl's sign: L is negative semi-definite, so a heat step solves (M − tL) u = M u0.
    let l = cotan_laplacian(&mesh)?;
    let m = mass_matrix(&mesh, MassKind::Voronoi)?;
    println!("L: {} × {}, {} non-zeros", l.nrows(), l.ncols(), l.compute_nnz());
    let t = 1e-3;
    let solver = SpdSolver::new(&add_scaled(&m, &l, -t)?)?;
    let x: Vec<f64> = mesh.positions().iter().map(|p| p.x).collect();
    // The Voronoi mass matrix is diagonal: M x is the vertex areas times x.
    let areas = vertex_areas(&mesh, MassKind::Voronoi);
    let rhs = Mat::from_fn(x.len(), 1, |i, _| areas[i] * x[i]);
    let smoothed = solver.solve(rhs.as_ref())?;
    let change = (0..x.len()).map(|i| (smoothed[(i, 0)] - x[i]).abs()).fold(0.0, f64::max);
    println!("one implicit step with t = {t}: largest change of x {change:.3e}");
    let k = gaussian_curvature(&mesh);
    let h = mean_curvature(&mesh)?;
    println!(
        "total Gaussian curvature {:.6} (2πχ on a closed mesh), mean curvature in [{:.4}, {:.4}]",
        k.iter().sum::<f64>(),
        h.iter().copied().fold(f64::INFINITY, f64::min),
        h.iter().copied().fold(f64::NEG_INFINITY, f64::max),
    );
    Ok(())
}
