//! Reading benchmarks: OBJ and binary PLY of a generated ~1.3M-face icosphere, from memory, with
//! `tobj` on the same OBJ bytes for comparison.
#![allow(missing_docs)]

use criterion::{Criterion, criterion_group, criterion_main};
use meridian_mesh_core::{io, shapes};
use std::hint::black_box;

fn bench_read(c: &mut Criterion) {
    let mesh = shapes::icosphere(8).expect("icosphere");
    let obj = io::write_bytes(&mesh, io::Format::Obj).expect("obj");
    let ply = io::write_bytes(&mesh, io::Format::Ply).expect("ply");
    let mut g = c.benchmark_group("io_read_1.3M_faces");
    g.sample_size(10);
    g.bench_function("ply_binary", |b| {
        b.iter(|| io::read_bytes(black_box(&ply), io::Format::Ply, "b.ply").expect("read"))
    });
    g.bench_function("obj", |b| {
        b.iter(|| io::read_bytes(black_box(&obj), io::Format::Obj, "b.obj").expect("read"))
    });
    g.bench_function("obj_tobj", |b| {
        let opts =
            tobj::LoadOptions { single_index: false, triangulate: false, ..Default::default() };
        b.iter(|| {
            let mut r = black_box(&obj[..]);
            tobj::load_obj_buf(&mut r, &opts, |_| Err(tobj::LoadError::OpenFileFailed))
                .expect("tobj")
        })
    });
    g.finish();
}

criterion_group!(benches, bench_read);
criterion_main!(benches);
