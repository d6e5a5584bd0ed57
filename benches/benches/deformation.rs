//! Deformation benches on a procedural tube of 40,960 faces (radius 0.15, length 2, 128 × 160
//! quads split) bent by its end rings (`testing::end_handles(m, 0.04, 0.5)`, the rule of the
//! validation and of `cargo xtask bench --case deform`, which compares against libigl on real
//! meshes): the ARAP precomputation (terms and the factorisation of the global system), one
//! ARAP iteration, and one further pose of a prefactored biharmonic solver.
#![allow(missing_docs, clippy::unwrap_used)]

use criterion::{Criterion, criterion_group, criterion_main};
use meridian_deformation::testing::end_handles;
use meridian_deformation::{ArapParams, ArapSolver, KHarmonic, KHarmonicParams};

fn deformation(c: &mut Criterion) {
    let tube = meridian_mesh_core::shapes::cylinder(0.15, 2.0, 128, 160).unwrap();
    let (handles, targets) = end_handles(&tube, 0.04, 0.5);
    let (_, other) = end_handles(&tube, 0.04, 0.8);
    let mut g = c.benchmark_group("deformation_tube_41k");
    g.sample_size(10);
    g.bench_function("arap_precompute", |b| {
        b.iter(|| ArapSolver::new(&tube, &handles, &ArapParams::plain(1)).unwrap())
    });
    // One iteration as `deform` runs it: the local step at the start, one back-substitution,
    // and the local step at the new iterate (its rotations and energy).
    let arap = ArapSolver::new(&tube, &handles, &ArapParams::plain(1)).unwrap();
    g.bench_function("arap_iteration", |b| b.iter(|| arap.deform(&targets).unwrap()));
    let k2 = KHarmonic::new(&tube, &handles, &KHarmonicParams::with_k(2)).unwrap();
    let mut flip = false;
    g.bench_function("biharmonic_further_pose", |b| {
        b.iter(|| {
            // Alternate two poses: every solve answers a new handle position.
            flip = !flip;
            k2.deform(if flip { &other } else { &targets }).unwrap()
        })
    });
    g.finish();
}

criterion_group!(benches, deformation);
criterion_main!(benches);
