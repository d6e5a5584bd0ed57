//! One-shot timings of the benchmarked operations (the criterion benches repeat them):
//! `cargo run --release -p meridian-operators --example timing`.

use std::time::Instant;

use faer::Mat;
use meridian_mesh_core::{TriMesh, shapes};
use meridian_operators::{
    laplacian, mass,
    solver::{SpdSolver, add_scaled},
};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let torus = shapes::torus(1.0, 0.3, 1000, 500)?;
    let fresh = TriMesh::new(torus.positions().to_vec(), torus.faces().to_vec())?;
    let t = Instant::now();
    let l = laplacian::cotan_laplacian(&fresh)?;
    let t_l = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let m = mass::mass_matrix(&fresh, mass::MassKind::Voronoi)?;
    let t_m = t.elapsed().as_secs_f64();
    eprintln!(
        "1M faces: cotan {t_l:.3} s (edges included), voronoi mass {t_m:.3} s, nnz {}",
        l.compute_nnz() + m.compute_nnz()
    );
    let t = Instant::now();
    let idt = laplacian::intrinsic_delaunay_laplacian(&torus)?;
    eprintln!(
        "1M faces: intrinsic Delaunay {:.3} s, {} flips",
        t.elapsed().as_secs_f64(),
        idt.n_flips
    );
    let big = shapes::torus(1.0, 0.3, 2000, 500)?;
    let l = laplacian::cotan_laplacian(&big)?;
    let m = mass::mass_matrix(&big, mass::MassKind::Voronoi)?;
    let a = add_scaled(&m, &l, -1e-4)?;
    let a2 = add_scaled(&m, &l, -2e-4)?;
    let b = Mat::<f64>::from_fn(big.n_vertices(), 1, |i, _| (i % 7) as f64);
    let t = Instant::now();
    let mut s = SpdSolver::new(&a)?;
    let t_f = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let _x = s.solve(b.as_ref())?;
    let t_s = t.elapsed().as_secs_f64();
    let t = Instant::now();
    s.refactor(&a2)?;
    let t_r = t.elapsed().as_secs_f64();
    eprintln!(
        "{} vertices: symbolic+numeric {t_f:.3} s, solve {t_s:.3} s, refactor {t_r:.3} s",
        big.n_vertices()
    );
    Ok(())
}
