//! The exact generalized winding number: closed forms, invariants and the hierarchy's identity.

mod common;

use common::{hemisphere, random_points, sphere_gap, uv_hemisphere};
use meridian_inside_outside::{
    InsideOutside, InsideOutsideError, WindingNumber, winding_number_direct,
};
use meridian_mesh_core::{TriMesh, shapes};
use nalgebra::Point3;
use proptest::prelude::*;

#[test]
fn one_inside_zero_outside_a_closed_sphere() {
    let s = shapes::icosphere(3).expect("sphere");
    let wn = WindingNumber::new(&s).expect("wn");
    let q = random_points(2000, -1.5, 1.5, 1);
    let w = wn.values(&q).expect("eval");
    let mut checked = 0;
    for (q, w) in q.iter().zip(&w) {
        // The icosphere's faces lie within 1 - cos(edge) of the unit sphere: stay clear of that.
        if sphere_gap(q) < 0.02 {
            continue;
        }
        let expect = if q.coords.norm() < 1.0 { 1.0 } else { 0.0 };
        assert!((w - expect).abs() < 1e-12, "{q:?}: {w}");
        checked += 1;
    }
    assert!(checked > 1500);
}

#[test]
fn hierarchy_equals_the_triangle_sum() {
    for mesh in [shapes::torus(1.0, 0.3, 40, 20).expect("torus"), hemisphere(3)] {
        let wn = WindingNumber::new(&mesh).expect("wn");
        let q = random_points(3000, -1.6, 1.6, 2);
        let h = wn.values(&q).expect("eval");
        let d = winding_number_direct(&mesh, &q).expect("direct");
        let max = h.iter().zip(&d).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        assert!(max < 1e-11, "max deviation {max}");
    }
}

#[test]
fn half_on_the_rim_plane_of_an_open_hemisphere() {
    // The rim is a planar polygon P: hemisphere + P is closed, and on P's plane P contributes
    // nothing, so w = ½ inside the rim (the on-surface mean) and 0 outside it, exactly.
    let h = uv_hemisphere(12, 48);
    let wn = WindingNumber::new(&h).expect("wn");
    for q in [
        Point3::new(0.0, 0.0, 0.0),
        Point3::new(0.3, -0.2, 0.0),
        Point3::new(-0.5, 0.1, 0.0),
        Point3::new(0.9, 0.0, 0.0),
    ] {
        let w = wn.value(q);
        assert!((w - 0.5).abs() < 1e-12, "{q:?}: {w}");
    }
    for q in [Point3::new(1.5, 0.0, 0.0), Point3::new(-3.0, 2.0, 0.0)] {
        assert!(wn.value(q).abs() < 1e-12, "{q:?}: {}", wn.value(q));
    }
    let above = wn.value(Point3::new(0.0, 0.0, 0.5));
    let below = wn.value(Point3::new(0.0, 0.0, -0.5));
    assert!(above > 0.5 && below < 0.5 && below > 0.0, "{above} {below}");
    // The field is continuous across the rim's disk: ½ is the mean of the limits from above and
    // below, which differ by one (the disk's solid-angle jump).
    let (up, down) =
        (wn.value(Point3::new(0.2, 0.1, 1e-7)), wn.value(Point3::new(0.2, 0.1, -1e-7)));
    assert!((up - down).abs() < 1e-5 && (0.5 * (up + down) - 0.5).abs() < 1e-5, "{up} {down}");
}

#[test]
fn on_the_surface_the_mean_of_both_sides() {
    let s = shapes::icosphere(2).expect("sphere");
    let wn = WindingNumber::new(&s).expect("wn");
    // Centroid of face 0: on the surface.
    let [a, b, c] = s.triangle(0);
    let q = Point3::from((a.coords + b.coords + c.coords) / 3.0);
    assert!((wn.value(q) - 0.5).abs() < 1e-9, "{}", wn.value(q));
}

/// Splits every triangle into three around its centroid: the same surface.
fn retriangulate(m: &TriMesh) -> TriMesh {
    let mut pos = m.positions().to_vec();
    let mut faces = Vec::new();
    for (f, &[a, b, c]) in m.faces().iter().enumerate() {
        let [pa, pb, pc] = m.triangle(f);
        let k = pos.len() as u32;
        pos.push(Point3::from((pa.coords + pb.coords + pc.coords) / 3.0));
        faces.extend([[a, b, k], [b, c, k], [c, a, k]]);
    }
    TriMesh::new(pos, faces).expect("retriangulated")
}

#[test]
fn invariant_under_retriangulation() {
    for mesh in [hemisphere(2), shapes::torus(1.0, 0.4, 16, 8).expect("torus")] {
        let fine = retriangulate(&mesh);
        let q = random_points(500, -1.5, 1.5, 3);
        let a = WindingNumber::new(&mesh).expect("wn").values(&q).expect("a");
        let b = WindingNumber::new(&fine).expect("wn").values(&q).expect("b");
        for (x, y) in a.iter().zip(&b) {
            assert!((x - y).abs() < 1e-11, "{x} {y}");
        }
    }
}

#[test]
fn non_manifold_and_overlapping_meshes_stay_defined() {
    // Two overlapping spheres (self-intersecting union) count twice in the overlap.
    let s = shapes::icosphere(3).expect("sphere");
    let n = s.n_vertices() as u32;
    let mut pos = s.positions().to_vec();
    pos.extend(s.positions().iter().map(|p| p + nalgebra::Vector3::new(0.5, 0.0, 0.0)));
    let mut faces = s.faces().to_vec();
    faces.extend(s.faces().iter().map(|f| f.map(|v| v + n)));
    let two = TriMesh::new(pos, faces.clone()).expect("two");
    let wn = WindingNumber::new(&two).expect("wn");
    assert!((wn.value(Point3::new(0.25, 0.0, 0.0)) - 2.0).abs() < 1e-12);
    assert!((wn.value(Point3::new(-0.8, 0.0, 0.0)) - 1.0).abs() < 1e-12);
    assert!(wn.value(Point3::new(3.0, 0.0, 0.0)).abs() < 1e-12);
    // A fin: three triangles on one edge (non-manifold) added to the sphere.
    let mut pos = s.positions().to_vec();
    let k = pos.len() as u32;
    pos.extend([
        Point3::new(2.0, 0.0, 0.0),
        Point3::new(2.0, 1.0, 0.0),
        Point3::new(2.0, 0.0, 1.0),
        Point3::new(3.0, 0.5, 0.5),
        Point3::new(1.0, 0.5, 0.5),
    ]);
    let mut faces = s.faces().to_vec();
    faces.extend([[k, k + 1, k + 2], [k + 1, k + 2, k + 3], [k + 1, k + 2, k + 4]]);
    let fin = TriMesh::new(pos, faces).expect("fin");
    let q = random_points(300, -1.5, 3.5, 4);
    let h = WindingNumber::new(&fin).expect("wn").values(&q).expect("h");
    let d = winding_number_direct(&fin, &q).expect("d");
    assert!(h.iter().zip(&d).all(|(a, b)| (a - b).abs() < 1e-11 && a.is_finite()));
}

#[test]
fn nan_queries_are_rejected() {
    let s = shapes::icosphere(1).expect("sphere");
    let wn = WindingNumber::new(&s).expect("wn");
    let err = wn.values(&[Point3::origin(), Point3::new(f64::NAN, 0.0, 0.0)]);
    assert!(matches!(err, Err(InsideOutsideError::NonFiniteQuery { index: 1 })));
}

#[test]
fn deterministic_across_thread_counts() {
    let mesh = shapes::torus(1.0, 0.3, 30, 15).expect("torus");
    let wn = WindingNumber::new(&mesh).expect("wn");
    let q = random_points(5000, -1.5, 1.5, 5);
    let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().expect("pool");
    let a = one.install(|| wn.values(&q)).expect("a");
    let b = wn.values(&q).expect("b");
    assert!(a.iter().zip(&b).all(|(x, y)| x.to_bits() == y.to_bits()));
}

proptest! {
    #[test]
    fn hierarchy_matches_direct_anywhere(x in -2.0..2.0f64, y in -2.0..2.0f64, z in -2.0..2.0f64) {
        let mesh = hemisphere(2);
        let q = [Point3::new(x, y, z)];
        let h = WindingNumber::new(&mesh).expect("wn").values(&q).expect("h");
        let d = winding_number_direct(&mesh, &q).expect("d");
        prop_assert!((h[0] - d[0]).abs() < 1e-11);
    }
}

#[test]
fn batched_evaluation_equals_single_queries_bit_for_bit() {
    // Large enough for Morton-ordered blocks.
    let mesh = shapes::torus(1.0, 0.3, 40, 20).expect("torus");
    let wn = WindingNumber::new(&mesh).expect("wn");
    let q = random_points(20_000, -1.5, 1.5, 6);
    let w = wn.values(&q).expect("eval");
    assert!(q.iter().zip(&w).all(|(q, w)| wn.value(*q).to_bits() == w.to_bits()));
}
