//! Benchmarks of the geodesic methods on procedural spheres.
#![allow(missing_docs)]

use criterion::{Criterion, criterion_group, criterion_main};
use meridian_geodesics::{
    ExactGeodesics, ExactParams, SurfacePoint, dijkstra_distance, fmm_distance,
};
use meridian_mesh_core::shapes::icosphere;

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("geodesics");
    g.sample_size(10);
    for level in [4u32, 6] {
        let Ok(mesh) = icosphere(level) else { return };
        let Ok(exact) = ExactGeodesics::new(&mesh) else { return };
        let src = [SurfacePoint::Vertex(0)];
        g.bench_function(format!("exact/icosphere{level}"), |b| {
            b.iter(|| exact.propagate(&src, &ExactParams::default()).map(|f| f.distances()[1]))
        });
        g.bench_function(format!("fmm/icosphere{level}"), |b| b.iter(|| fmm_distance(&mesh, &[0])));
        g.bench_function(format!("dijkstra/icosphere{level}"), |b| {
            b.iter(|| dijkstra_distance(&mesh, &[0]))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
