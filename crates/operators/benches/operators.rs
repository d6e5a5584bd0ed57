//! Assembly and factorisation at scale: the cotangent Laplacian + Voronoi mass on a 1M-face
//! torus, the intrinsic Delaunay Laplacian on it, and factor + solve of `(M − tL) x = b` (first
//! factorisation with symbolic analysis, and numeric refactorisation on the same pattern,
//! reported separately).
//!
//! `cargo bench -p meridian-operators` (peak memory: run under `/usr/bin/time -v`).

use criterion::{Criterion, criterion_group, criterion_main};
use faer::Mat;
use meridian_mesh_core::shapes;
use meridian_operators::{
    laplacian, mass,
    solver::{SpdSolver, add_scaled},
};

fn bench(c: &mut Criterion) {
    // 1000 × 500 grid: 1M faces, 500k vertices.
    let torus = shapes::torus(1.0, 0.3, 1000, 500).expect("valid torus");
    let mut g = c.benchmark_group("operators_1M_faces");
    g.sample_size(10);
    g.bench_function("cotan_laplacian_plus_voronoi_mass", |b| {
        b.iter(|| {
            // A fresh mesh each time so that the edge structure is built inside the timing.
            let fresh = meridian_mesh_core::TriMesh::new(
                torus.positions().to_vec(),
                torus.faces().to_vec(),
            )
            .expect("valid");
            let l = laplacian::cotan_laplacian(&fresh).expect("non-degenerate");
            let mm = mass::mass_matrix(&fresh, mass::MassKind::Voronoi).expect("mass");
            (l, mm)
        })
    });
    g.bench_function("intrinsic_delaunay_laplacian", |b| {
        b.iter(|| laplacian::intrinsic_delaunay_laplacian(&torus).expect("manifold"))
    });
    g.finish();

    // ~1M vertices: 2000 × 500 torus (2M faces).
    let big = shapes::torus(1.0, 0.3, 2000, 500).expect("valid torus");
    let l = laplacian::cotan_laplacian(&big).expect("ok");
    let m = mass::mass_matrix(&big, mass::MassKind::Voronoi).expect("ok");
    let a = add_scaled(&m, &l, -1e-4).expect("ok");
    let a2 = add_scaled(&m, &l, -2e-4).expect("ok");
    let b = Mat::<f64>::from_fn(big.n_vertices(), 1, |i, _| (i % 7) as f64);
    let mut g = c.benchmark_group("solve_1M_vertices");
    g.sample_size(10);
    g.bench_function("factor_and_solve_first", |bch| {
        bch.iter(|| SpdSolver::new(&a).expect("spd").solve(b.as_ref()).expect("solve"))
    });
    let mut solver = SpdSolver::new(&a).expect("spd");
    g.bench_function("refactor_and_solve_same_pattern", |bch| {
        bch.iter(|| {
            solver.refactor(&a2).expect("spd");
            solver.solve(b.as_ref()).expect("solve")
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
