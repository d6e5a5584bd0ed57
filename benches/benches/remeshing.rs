//! Remeshing benches: quadric decimation of a 328k-face sphere to 10% of its faces, and
//! isotropic remeshing of a torus of thin triangles (the cross-library comparisons, on the 1M
//! bench mesh and the armadillo, are `cargo xtask bench --case decimate --case remesh`).
#![allow(missing_docs, clippy::unwrap_used)]

use criterion::{Criterion, criterion_group, criterion_main};
use meridian_remeshing::{DecimateParams, IsotropicParams, Target, decimate, isotropic_remesh};

fn remeshing(c: &mut Criterion) {
    let sphere = meridian_benches::sphere(7).unwrap();
    let decimation =
        DecimateParams { measure: false, ..DecimateParams::to_faces(sphere.n_faces() / 10) };
    let torus = meridian_mesh_core::shapes::torus(1.0, 0.4, 600, 48).unwrap();
    let remesh = IsotropicParams {
        measure: false,
        ..IsotropicParams::new(Target::Faces(torus.n_faces() / 2))
    };
    let mut g = c.benchmark_group("remeshing");
    g.sample_size(10);
    g.bench_function("decimate_sphere_328k_to_10pc", |b| {
        b.iter(|| decimate(&sphere, &decimation).unwrap())
    });
    g.bench_function("isotropic_torus_58k", |b| {
        b.iter(|| isotropic_remesh(&torus, &remesh).unwrap())
    });
    g.finish();
}

criterion_group!(benches, remeshing);
criterion_main!(benches);
