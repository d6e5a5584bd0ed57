//! Fairing benches.
//!
//! - `implicit_step_1.3M_faces`: one implicit step `(M − λL) x′ = M x` on a noised icosphere of
//!   1,310,720 faces, from positions to new positions: assembly of L and M, sparse Cholesky
//!   (symbolic + numeric) and the three-column solve. `benches/peer_implicit.py` times the same
//!   step with libigl's cotmatrix/massmatrix and scipy.
//! - `energy_iteration`: one energy + gradient evaluation of all three terms (the cost of a
//!   descent iteration without backtracking) at three sizes, as vertices per second; the
//!   per-vertex throughput staying flat shows the linear cost.
#![allow(missing_docs)]

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use meridian_fairing::descent::Boundary;
use meridian_fairing::energy::{Laplacian, Linearisation, TermWeights, gradient};
use meridian_fairing::implicit::{ImplicitParams, TimeStep, implicit_fairing};
use meridian_fairing::noise::gaussian_noise;
use meridian_mesh_core::shapes;
use std::hint::black_box;

fn bench_implicit(c: &mut Criterion) {
    let mesh = gaussian_noise(&shapes::icosphere(8).expect("icosphere"), 0.001, 1).expect("noise");
    let params = ImplicitParams {
        time: TimeStep::EdgeScaled(1.0),
        boundary: Boundary::Free,
        ..Default::default()
    };
    let mut g = c.benchmark_group("implicit_step_1.3M_faces");
    g.sample_size(10);
    g.bench_function("assemble_factor_solve", |b| {
        b.iter(|| implicit_fairing(black_box(&mesh), &params).expect("implicit"))
    });
    g.finish();
}

fn bench_energy(c: &mut Criterion) {
    let w = TermWeights { membrane: 1.0, bending: 0.1, angle: 0.1 };
    let mut g = c.benchmark_group("energy_iteration");
    g.sample_size(10);
    for sub in [5u32, 6, 7] {
        let mesh =
            gaussian_noise(&shapes::icosphere(sub).expect("icosphere"), 0.001, 1).expect("noise");
        g.throughput(Throughput::Elements(mesh.n_vertices() as u64));
        g.bench_function(format!("all_terms_{}_vertices", mesh.n_vertices()), |b| {
            b.iter(|| {
                gradient(black_box(&mesh), &w, Laplacian::Cotangent, Linearisation::Differentiated)
                    .expect("gradient")
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench_implicit, bench_energy);
criterion_main!(benches);
