//! Ray parity and voting agree with the winding number on closed meshes.

mod common;

use common::random_points;
use meridian_inside_outside::rays::{RayParams, RayTest};
use meridian_inside_outside::{InsideOutside, InsideOutsideError, WindingNumber};
use meridian_mesh_core::shapes;
use nalgebra::Point3;

#[test]
fn parity_and_votes_agree_with_gwn_away_from_the_surface() {
    for mesh in
        [shapes::torus(1.0, 0.35, 48, 24).expect("torus"), shapes::icosphere(3).expect("sphere")]
    {
        let q = random_points(3000, -1.5, 1.5, 31);
        let w = WindingNumber::new(&mesh).expect("wn").values(&q).expect("w");
        let t = RayTest::new(&mesh, &RayParams::default()).expect("rays");
        let p = t.parities(&q).expect("p");
        let v = t.votes(&q).expect("v");
        for i in 0..q.len() {
            // Clear of the surface: the winding number is 0 or 1 to well within 1e-3.
            if (w[i] - w[i].round()).abs() > 1e-6 {
                continue;
            }
            assert_eq!(p[i], w[i].round(), "{:?}", q[i]);
            assert_eq!(v[i], w[i].round(), "{:?}", q[i]);
        }
    }
}

#[test]
fn rays_through_vertices_and_edges_count_once() {
    // Rays along a vertex direction of an icosphere pass exactly through that vertex, where six
    // triangles meet: still one crossing.
    let s = shapes::icosphere(2).expect("sphere");
    let v = s.positions()[5].coords;
    let t = RayTest::new(&s, &RayParams { rays: 1, seed: 3 }).expect("rays");
    let inside: Vec<Point3<f64>> = [0.1, 0.5, 0.9].iter().map(|&a| Point3::from(v * a)).collect();
    let outside: Vec<Point3<f64>> = [1.1, 2.0].iter().map(|&a| Point3::from(v * a)).collect();
    assert!(t.parities(&inside).expect("in").iter().all(|&x| x == 1.0));
    assert!(t.parities(&outside).expect("out").iter().all(|&x| x == 0.0));
}

#[test]
fn bad_input() {
    let s = shapes::icosphere(1).expect("sphere");
    assert!(matches!(
        RayTest::new(&s, &RayParams { rays: 0, seed: 0 }),
        Err(InsideOutsideError::InvalidParameter { .. })
    ));
    let t = RayTest::new(&s, &RayParams::default()).expect("rays");
    assert!(matches!(
        t.votes(&[Point3::new(f64::NAN, 0.0, 0.0)]),
        Err(InsideOutsideError::NonFiniteQuery { index: 0 })
    ));
}
