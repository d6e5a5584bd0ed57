//! Spatial-layer benches: BVH build, closest points, rays, marching cubes.
//!
//! Reads `armadillo.obj` (86k faces) from `$MERIDIAN_DATA` or `<workspace>/../shared/meshes`;
//! without it the mesh benches fall back to a subdivided icosphere of similar size.
//! Query sets are seeded: 1M uniform points in the bounding box grown by 10%, 1M rays from a
//! sphere around the mesh towards uniform points in its box.

#![allow(missing_docs, clippy::unwrap_used, reason = "bench harness")]

use std::hint::black_box;
use std::path::PathBuf;

use criterion::{Criterion, criterion_group, criterion_main};
use meridian_mesh_core::marching::{Grid, marching_cubes, marching_tetrahedra};
use meridian_mesh_core::nalgebra::{Point3, Vector3};
use meridian_mesh_core::spatial::{Bvh, MeshBvh, Ray, SignedDistance};
use meridian_mesh_core::{TriMesh, shapes};
use rand::{Rng, SeedableRng};

const N_QUERIES: usize = 1_000_000;

fn data_dir() -> PathBuf {
    std::env::var_os("MERIDIAN_DATA")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/meshes"))
}

fn armadillo() -> TriMesh {
    meridian_mesh_core::io::read(data_dir().join("armadillo.obj"))
        .unwrap_or_else(|_| shapes::icosphere(6).unwrap())
}

fn bbox(mesh: &TriMesh) -> (Point3<f64>, Point3<f64>) {
    let b = Bvh::build(mesh).bounds();
    let (lo, hi) = (Point3::from(b.min), Point3::from(b.max));
    let pad = (hi - lo) * 0.1;
    (lo - pad, hi + pad)
}

pub fn queries(mesh: &TriMesh, n: usize, seed: u64) -> Vec<Point3<f64>> {
    let (lo, hi) = bbox(mesh);
    let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
    (0..n)
        .map(|_| {
            Point3::new(
                rng.random_range(lo.x..hi.x),
                rng.random_range(lo.y..hi.y),
                rng.random_range(lo.z..hi.z),
            )
        })
        .collect()
}

pub fn rays(mesh: &TriMesh, n: usize, seed: u64) -> Vec<Ray> {
    let (lo, hi) = bbox(mesh);
    let c = nalgebra_center(&lo, &hi);
    let r = (hi - lo).norm();
    let targets = queries(mesh, n, seed + 1);
    let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
    targets
        .into_iter()
        .map(|t| {
            let d = Vector3::new(
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
            );
            let o = c + d.normalize() * r;
            Ray::new(o, t - o)
        })
        .collect()
}

fn nalgebra_center(a: &Point3<f64>, b: &Point3<f64>) -> Point3<f64> {
    Point3::from((a.coords + b.coords) * 0.5)
}

fn bench_bvh(c: &mut Criterion) {
    let mut g = c.benchmark_group("bvh_build");
    g.sample_size(10);
    let arm = armadillo();
    g.bench_function("armadillo_86k", |b| b.iter(|| black_box(Bvh::build(&arm))));
    let big = shapes::icosphere(8).unwrap(); // 1.31M faces
    g.bench_function("icosphere8_1.3M", |b| b.iter(|| black_box(Bvh::build(&big))));
    g.finish();
}

fn bench_queries(c: &mut Criterion) {
    let arm = armadillo();
    let tree = MeshBvh::new(&arm);
    let qs = queries(&arm, N_QUERIES, 1);
    let rs = rays(&arm, N_QUERIES, 2);
    let mut g = c.benchmark_group("queries_1M_armadillo");
    g.sample_size(10);
    g.bench_function("closest_point", |b| {
        b.iter(|| black_box(tree.closest_points(&qs, None).unwrap()))
    });
    if let Ok(sd) = SignedDistance::new(&arm) {
        g.bench_function("signed_distance", |b| {
            b.iter(|| black_box(sd.signed_distances(&qs).unwrap()))
        });
    }
    g.bench_function("ray_first_hit", |b| b.iter(|| black_box(tree.first_hits(&rs).unwrap())));
    g.bench_function("ray_all_hits", |b| b.iter(|| black_box(tree.all_hits_lists(&rs).unwrap())));
    g.finish();
}

fn bench_marching(c: &mut Criterion) {
    let n = 256;
    let h = 2.4 / (n - 1) as f64;
    let grid = Grid::new(Point3::new(-1.2, -1.2, -1.2), Vector3::repeat(h), [n, n, n]).unwrap();
    let values = grid.sample(|p| p.coords.norm() - 1.0);
    let mut g = c.benchmark_group("marching_256");
    g.sample_size(10);
    g.bench_function("cubes_sphere", |b| {
        b.iter(|| black_box(marching_cubes(&grid, &values, 0.0).unwrap()))
    });
    g.bench_function("tetrahedra_sphere", |b| {
        b.iter(|| black_box(marching_tetrahedra(&grid, &values, 0.0).unwrap()))
    });
    g.finish();
}

criterion_group!(benches, bench_bvh, bench_queries, bench_marching);
criterion_main!(benches);
