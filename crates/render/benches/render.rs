//! The renderer on a 1.3M-face sphere (icosphere level 8) at 1920×1080 with 2× supersampling,
//! smooth shading and a scalar with isolines: the "under a second on two cores".
//! `cargo bench -p meridian-render --bench render`.
//!
//! Measured 24 Dec 2026 on the 2-vCPU development machine, shared with two other builds (load
//! average about 5): median 269 ms plain, 505 ms with the scalar and 12 isolines (per-sample
//! line tests), topology and vertex-face lists cached on the mesh as after a first render.

use criterion::{Criterion, criterion_group, criterion_main};
use meridian_mesh_core::shapes;
use meridian_render::{Paint, RenderParams, render};

fn bench(c: &mut Criterion) {
    let Ok(mesh) = shapes::icosphere(8) else { return };
    let values: Vec<f64> = mesh.positions().iter().map(|p| p.x * p.y + p.z).collect();
    let params = RenderParams { width: 1920, height: 1080, supersample: 2, ..Default::default() };
    let mut g = c.benchmark_group("render");
    g.sample_size(10);
    g.bench_function("icosphere8_1920x1080_ss2_plain", |b| {
        b.iter(|| render(&mesh, Paint::Plain, &params).map(|r| r.summary.covered_samples))
    });
    g.bench_function("icosphere8_1920x1080_ss2_scalar_isolines", |b| {
        b.iter(|| {
            render(&mesh, Paint::Scalar { values: &values, isolines: 12 }, &params)
                .map(|r| r.summary.covered_samples)
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
