//! The fast winding number: within its stated bound of the exact one, for meshes and points.

mod common;

use common::{hemisphere, random_points};
use meridian_inside_outside::{
    ExpansionOrder, FastParams, FastWindingNumber, InsideOutside, InsideOutsideError,
    OrientedPoints, WindingNumber,
};
use meridian_mesh_core::{geometry, shapes};
use nalgebra::Point3;
use proptest::prelude::*;

#[test]
fn every_order_within_its_bound() {
    let mesh = shapes::torus(1.0, 0.3, 60, 30).expect("torus");
    let exact = WindingNumber::new(&mesh).expect("wn");
    let q = random_points(2000, -1.6, 1.6, 11);
    let ex = exact.values(&q).expect("exact");
    let mut last_mean = f64::INFINITY;
    for order in [ExpansionOrder::Zeroth, ExpansionOrder::First, ExpansionOrder::Second] {
        let fwn = FastWindingNumber::new(&mesh, &FastParams { order, ..Default::default() })
            .expect("fwn");
        let vb = fwn.values_and_bounds(&q).expect("fast");
        let mut mean = 0.0;
        for ((w, b), e) in vb.iter().zip(&ex) {
            assert!((w - e).abs() <= b + 1e-12, "{order:?}: {w} vs {e}, bound {b}");
            mean += (w - e).abs() / q.len() as f64;
        }
        // Higher orders are more accurate on average.
        assert!(mean < last_mean, "{order:?}: {mean}");
        last_mean = mean;
    }
    assert!(last_mean < 1e-3, "{last_mean}");
}

#[test]
fn larger_beta_is_more_accurate() {
    let mesh = hemisphere(4);
    let q = random_points(1000, -1.5, 1.5, 12);
    let ex = WindingNumber::new(&mesh).expect("wn").values(&q).expect("exact");
    let err = |beta: f64| {
        let f =
            FastWindingNumber::new(&mesh, &FastParams { beta, ..Default::default() }).expect("f");
        let w = f.values(&q).expect("w");
        w.iter().zip(&ex).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max)
    };
    assert!(err(4.0) < err(2.0));
}

#[test]
fn oriented_points_of_a_sphere() {
    // Vertices of a fine icosphere with their exact normals and the mesh's vertex areas.
    let s = shapes::icosphere(4).expect("sphere");
    let normals: Vec<_> = s.positions().iter().map(|p| p.coords).collect();
    let areas = geometry::face_areas(&s);
    let mut va = vec![0.0; s.n_vertices()];
    for (f, a) in s.faces().iter().zip(&areas) {
        for &v in f {
            va[v as usize] += a / 3.0;
        }
    }
    let cloud = OrientedPoints::new(s.positions().to_vec(), Some(normals.clone()), Some(va))
        .expect("cloud");
    let fwn = FastWindingNumber::from_points(&cloud, &FastParams::default()).expect("fwn");
    for (q, e) in [
        (Point3::new(0.1, 0.2, -0.3), 1.0),
        (Point3::new(0.0, 1.6, 0.0), 0.0),
        (Point3::origin(), 1.0),
    ] {
        let w = fwn.value(q);
        assert!((w - e).abs() < 0.02, "{q:?}: {w}");
    }
    // Estimated areas give nearly the same field.
    let est = OrientedPoints::new(s.positions().to_vec(), Some(normals), None).expect("estimated");
    let total: f64 = est.areas().iter().sum();
    assert!(
        (total - 4.0 * std::f64::consts::PI).abs() < 0.05 * 4.0 * std::f64::consts::PI,
        "{total}"
    );
    let f2 = FastWindingNumber::from_points(&est, &FastParams::default()).expect("fwn");
    assert!((f2.value(Point3::new(0.1, 0.2, -0.3)) - 1.0).abs() < 0.05);
    assert!(f2.value(Point3::new(0.0, 1.6, 0.0)).abs() < 0.05);
}

#[test]
fn bad_input_is_typed() {
    let s = shapes::icosphere(1).expect("sphere");
    let bad = FastWindingNumber::new(&s, &FastParams { beta: 1.0, ..Default::default() });
    assert!(matches!(bad, Err(InsideOutsideError::InvalidParameter { .. })));
    let p = vec![Point3::origin(); 3];
    assert!(matches!(
        OrientedPoints::new(p.clone(), None, None),
        Err(InsideOutsideError::MissingNormals)
    ));
    let zero = vec![nalgebra::Vector3::zeros(); 3];
    assert!(matches!(
        OrientedPoints::new(p.clone(), Some(zero), None),
        Err(InsideOutsideError::InvalidNormal { index: 0 })
    ));
    let n = vec![nalgebra::Vector3::x(); 2];
    assert!(matches!(
        OrientedPoints::new(p, Some(n), None),
        Err(InsideOutsideError::LengthMismatch { what: "normals", expected: 3, got: 2 })
    ));
    let f = FastWindingNumber::new(&s, &FastParams::default()).expect("fwn");
    assert!(matches!(
        f.values(&[Point3::new(0.0, f64::INFINITY, 0.0)]),
        Err(InsideOutsideError::NonFiniteQuery { index: 0 })
    ));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    #[test]
    fn fast_within_bound_of_exact(x in -2.0..2.0f64, y in -2.0..2.0f64, z in -2.0..2.0f64, beta in 1.2..4.0f64) {
        let mesh = hemisphere(3);
        let q = Point3::new(x, y, z);
        let exact = WindingNumber::new(&mesh).expect("wn").value(q);
        let f = FastWindingNumber::new(&mesh, &FastParams { beta, ..Default::default() }).expect("f");
        let (w, b) = f.value_and_bound(q);
        prop_assert!((w - exact).abs() <= b + 1e-12, "{} vs {}, bound {}", w, exact, b);
    }
}

#[test]
fn batched_evaluation_equals_single_queries_bit_for_bit() {
    let mesh = shapes::torus(1.0, 0.3, 40, 20).expect("torus");
    let q = random_points(20_000, -1.5, 1.5, 13);
    let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().expect("pool");
    for order in [ExpansionOrder::Zeroth, ExpansionOrder::First, ExpansionOrder::Second] {
        let f =
            FastWindingNumber::new(&mesh, &FastParams { order, ..Default::default() }).expect("f");
        let w = f.values(&q).expect("eval");
        assert!(q.iter().zip(&w).all(|(q, w)| f.value(*q).to_bits() == w.to_bits()));
        // Packets of Z-ordered queries, split over threads or not: the same bits.
        let alone = one.install(|| f.values(&q).expect("eval"));
        assert!(alone.iter().zip(&w).all(|(a, b)| a.to_bits() == b.to_bits()));
    }
}
