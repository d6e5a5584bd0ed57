//! Winding-number throughput on the armadillo (86k faces) with uniform queries in its box:
//! exact hierarchical GWN, fast WN (mesh, β = 2, order 2) and fast WN of its vertex cloud.
//! Falls back to a procedural torus when the dev meshes are absent.

use std::hint::black_box;
use std::path::PathBuf;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use meridian_inside_outside::{
    FastParams, FastWindingNumber, InsideOutside, OrientedPoints, WindingNumber,
};
use meridian_mesh_core::{TriMesh, geometry, shapes};
use nalgebra::Point3;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

fn mesh() -> TriMesh {
    let dir = std::env::var_os("MERIDIAN_DATA").map(PathBuf::from).unwrap_or_else(|| {
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/meshes")
    });
    match meridian_mesh_core::io::read(dir.join("armadillo.obj")) {
        Ok(m) => m,
        Err(_) => shapes::torus(1.0, 0.3, 400, 108).expect("torus"),
    }
}

fn queries(mesh: &TriMesh, n: usize) -> Vec<Point3<f64>> {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in mesh.positions() {
        for d in 0..3 {
            lo[d] = lo[d].min(p[d]);
            hi[d] = hi[d].max(p[d]);
        }
    }
    let mut rng = Pcg64::seed_from_u64(0);
    (0..n).map(|_| Point3::from([0, 1, 2].map(|d| rng.random_range(lo[d]..hi[d])))).collect()
}

fn vertex_cloud(mesh: &TriMesh) -> OrientedPoints {
    let normals = geometry::face_normals(mesh);
    let areas = geometry::face_areas(mesh);
    let mut vn = vec![nalgebra::Vector3::zeros(); mesh.n_vertices()];
    let mut va = vec![0.0; mesh.n_vertices()];
    for ((f, n), a) in mesh.faces().iter().zip(&normals).zip(&areas) {
        for &v in f {
            vn[v as usize] += n * *a;
            va[v as usize] += a / 3.0;
        }
    }
    OrientedPoints::new(mesh.positions().to_vec(), Some(vn), Some(va)).expect("cloud")
}

fn bench(c: &mut Criterion) {
    let mesh = mesh();
    let mut g = c.benchmark_group("winding");
    g.sample_size(10);
    let q = queries(&mesh, 100_000);
    g.throughput(Throughput::Elements(q.len() as u64));
    g.bench_function("exact_build_and_1e5", |b| {
        b.iter(|| WindingNumber::new(&mesh).expect("wn").values(black_box(&q)).expect("eval"))
    });
    let q = queries(&mesh, 1_000_000);
    g.throughput(Throughput::Elements(q.len() as u64));
    g.bench_function("fast_build_and_1e6", |b| {
        b.iter(|| {
            FastWindingNumber::new(&mesh, &FastParams::default())
                .expect("f")
                .values(black_box(&q))
                .expect("eval")
        })
    });
    let cloud = vertex_cloud(&mesh);
    g.bench_function("fast_points_build_and_1e6", |b| {
        b.iter(|| {
            FastWindingNumber::from_points(&cloud, &FastParams::default())
                .expect("f")
                .values(black_box(&q))
                .expect("eval")
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
