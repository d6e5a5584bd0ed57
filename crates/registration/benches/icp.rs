//! ICP on 100k points each side: the bunny (when `$MERIDIAN_DATA` or `../shared/meshes` has
//! it) and a procedural lumpy ellipsoid, point-to-point and point-to-plane, Open3D's settings
//! (at most 30 iterations, maximum correspondence distance 5% of the diagonal, normals of the
//! target cloud from 12 neighbours estimated outside the timing). The timing includes the
//! target's kd-tree build, as Open3D's `registration_icp` does.
#![allow(missing_docs)]

use std::path::PathBuf;

use criterion::{Criterion, criterion_group, criterion_main};
use meridian_mesh_core::geometry::transform_isometry;
use meridian_mesh_core::nalgebra::Vector3;
use meridian_mesh_core::point_cloud::{NormalParams, estimate_normals_with_tree};
use meridian_mesh_core::spatial::KdTree;
use meridian_mesh_core::{TriMesh, io, sampling};
use meridian_registration::testing::synthetic::{extent, lumpy, motion};
use meridian_registration::{IcpParams, Method, Source, Target, register};

fn data(name: &str) -> Option<TriMesh> {
    let dir = std::env::var_os("MERIDIAN_DATA").map(PathBuf::from).unwrap_or_else(|| {
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/meshes")
    });
    io::read(dir.join(name)).ok()
}

fn case(c: &mut Criterion, name: &str, mesh: &TriMesh) {
    let (diag, centre) = extent(mesh);
    let g = motion(
        &Vector3::new(1.0, 2.0, 0.5),
        10.0,
        &centre,
        &(Vector3::new(0.03, -0.02, 0.02) * diag),
    );
    let pts = |m: &TriMesh, seed| -> Vec<_> {
        sampling::sample_uniform(m, 100_000, seed)
            .map(|s| s.into_iter().map(|s| s.point).collect())
            .unwrap_or_default()
    };
    let (Ok(moved), tgt) = (transform_isometry(mesh, &g), pts(mesh, 1)) else { return };
    let src = pts(&moved, 2);
    let Ok(tree) = KdTree::new(&tgt) else { return };
    let Ok(normals) = estimate_normals_with_tree(&tgt, &tree, &NormalParams::default()) else {
        return;
    };
    let Ok(source) = Source::cloud(src) else { return };
    let mut group = c.benchmark_group(format!("icp_{name}_100k"));
    group.sample_size(10);
    for method in [Method::PointToPoint, Method::PointToPlane] {
        let opts = IcpParams {
            method,
            max_iterations: 30,
            max_correspondence_distance: 0.05 * diag,
            ..IcpParams::default()
        };
        group.bench_function(format!("{method:?}"), |b| {
            b.iter(|| {
                let target = Target::cloud(tgt.clone(), Some(normals.clone())).ok()?;
                register(&source, &target, &opts).ok()
            })
        });
    }
    group.finish();
}

fn benches(c: &mut Criterion) {
    if let Some(bunny) = data("stanford-bunny.obj") {
        case(c, "bunny", &bunny);
    }
    if let Ok(shape) = lumpy(5) {
        case(c, "lumpy", &shape);
    }
}

criterion_group!(icp, benches);
criterion_main!(icp);
