//! Point-cloud benches: PCA normals (k nearest, radius, hybrid) and point areas on the 163,842
//! vertices of a jittered icosphere(7), each including the cloud's kd-tree build (a fresh cloud
//! per iteration), as Open3D's `estimate_normals` includes its tree.

#![allow(missing_docs, clippy::unwrap_used, reason = "bench harness")]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use meridian_mesh_core::nalgebra::Point3;
use meridian_mesh_core::point_cloud::{
    Neighbourhood, NormalParams, PointCloud, estimate_normals, point_areas,
};
use meridian_mesh_core::shapes;

fn cloud() -> PointCloud {
    let s = shapes::icosphere(7).unwrap();
    // A deterministic radial jitter of 0.1%, so that neighbourhoods are not all alike.
    let p: Vec<Point3<f64>> = s
        .positions()
        .iter()
        .enumerate()
        .map(|(i, p)| Point3::from(p.coords * (1.0 + 1e-3 * ((i * 7919) % 1000) as f64 / 1000.0)))
        .collect();
    let n = p.iter().map(|p| p.coords.normalize()).collect();
    PointCloud::new(p).unwrap().with_normals(n).unwrap()
}

fn bench_point_cloud(c: &mut Criterion) {
    let cloud = cloud();
    // Spacing on the unit sphere ≈ 0.006; a radius of 0.015 holds about 20 points.
    let hoods = [
        ("nearest_12", Neighbourhood::Nearest(12)),
        ("radius", Neighbourhood::Radius(0.015)),
        ("hybrid_30", Neighbourhood::NearestWithin { k: 30, radius: 0.015 }),
    ];
    let mut g = c.benchmark_group("point_cloud_164k");
    g.sample_size(10);
    for (name, neighbourhood) in hoods {
        let params = NormalParams { neighbourhood, ..Default::default() };
        g.bench_function(format!("normals_{name}"), |b| {
            b.iter(|| {
                let fresh = cloud.with_positions(cloud.positions().to_vec()).unwrap();
                black_box(estimate_normals(&fresh, &params).unwrap())
            })
        });
    }
    g.bench_function("point_areas_12", |b| {
        b.iter(|| {
            let fresh = cloud.with_positions(cloud.positions().to_vec()).unwrap();
            black_box(point_areas(&fresh, 12).unwrap())
        })
    });
    g.finish();
}

criterion_group!(benches, bench_point_cloud);
criterion_main!(benches);
