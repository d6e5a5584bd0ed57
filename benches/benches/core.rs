//! Core benches: per-face geometry and the edge structure on a 1.3M-face sphere.
#![allow(missing_docs, clippy::unwrap_used)]

use criterion::{Criterion, criterion_group, criterion_main};
use meridian_mesh_core::{Edges, geometry};

fn core(c: &mut Criterion) {
    let mesh = meridian_benches::sphere(8).unwrap();
    let mut g = c.benchmark_group("core_1M");
    g.sample_size(10);
    g.bench_function("face_areas", |b| b.iter(|| geometry::face_areas(&mesh)));
    g.bench_function("face_normals", |b| b.iter(|| geometry::face_normals(&mesh)));
    g.bench_function("edges_build", |b| b.iter(|| Edges::build(mesh.faces(), mesh.n_vertices())));
    g.finish();
}

criterion_group!(benches, core);
criterion_main!(benches);
