//! Parameterisation benches on `camelhead.off` (from `$MERIDIAN_DATA` or
//! `<workspace>/../shared/meshes`; a procedural 100-ring disk without it): harmonic (libigl's
//! `boundary_loop` + `map_vertices_to_circle` + `harmonic`), Tutte, mean-value, LSCM with two
//! pins, spectral conformal.

#![allow(missing_docs, clippy::unwrap_used, reason = "bench harness")]

use std::hint::black_box;
use std::path::PathBuf;

use criterion::{Criterion, criterion_group, criterion_main};
use meridian_mesh_core::{TriMesh, shapes};
use meridian_parameterization::{Method, parameterize};

fn data_dir() -> PathBuf {
    std::env::var_os("MERIDIAN_DATA")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/meshes"))
}

fn camelhead() -> TriMesh {
    meridian_mesh_core::io::read(data_dir().join("camelhead.off"))
        .unwrap_or_else(|_| shapes::disk(1.0, 100, 300).unwrap())
}

fn bench(c: &mut Criterion) {
    let mesh = camelhead();
    let mut g = c.benchmark_group("parameterization/camelhead");
    g.sample_size(10);
    for (name, m) in [
        ("harmonic", Method::Harmonic),
        ("tutte", Method::Tutte),
        ("mvc", Method::MeanValue),
        ("lscm", Method::Lscm),
        ("scp", Method::Spectral),
    ] {
        g.bench_function(name, |b| b.iter(|| parameterize(black_box(&mesh), m, None).unwrap()));
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
