//! Tests of mean value coordinates and cage deformation.

use meridian_mesh_core::nalgebra::{Matrix3, Point3, Vector3};
use meridian_mesh_core::{TriMesh, shapes};

use super::*;
use crate::error::DeformError;

/// An irregular closed cage: a noisy icosphere (not convex), scaled up to radius ~2.
fn cage() -> Cage {
    let s = shapes::icosphere(1).unwrap();
    let s = shapes::add_noise(&s, 0.08, shapes::NoiseDirection::AlongNormals, 5).unwrap();
    let p: Vec<Point3<f64>> = s.positions().iter().map(|p| p * 2.0).collect();
    Cage::new(s.with_positions(p).unwrap()).unwrap()
}

/// Points well inside: a small sphere, plus points near (but not on) the cage surface.
fn inside_points(c: &Cage) -> Vec<Point3<f64>> {
    let mut pts: Vec<Point3<f64>> =
        shapes::icosphere(2).unwrap().positions().iter().map(|p| p * 0.9).collect();
    // Just inside face centroids, down to 1e-6 of the face.
    for (k, f) in c.mesh().faces().iter().enumerate().take(20) {
        let [a, b, cc] = f.map(|v| c.mesh().positions()[v as usize]);
        let centroid = Point3::from((a.coords + b.coords + cc.coords) / 3.0);
        let n = (b - a).cross(&(cc - a)).normalize();
        let depth = 10f64.powi(-(1 + (k % 6) as i32));
        pts.push(centroid - n * depth);
    }
    pts
}

#[test]
fn coordinates_have_linear_precision_and_sum_to_one() {
    let c = cage();
    let pts = inside_points(&c);
    let l = mean_value_coordinates(&c, &pts, Outside::Refuse).unwrap();
    for (i, x) in pts.iter().enumerate() {
        let sum: f64 = (0..c.n_vertices()).map(|j| l[(i, j)]).sum();
        assert!((sum - 1.0).abs() < 1e-12, "point {i}: {sum}");
        let back = (0..c.n_vertices())
            .fold(Point3::origin(), |p, j| p + c.mesh().positions()[j].coords * l[(i, j)]);
        // Measured: 1.2e-15 at worst, down to 1e-6 from a face (the paper's √(1 − c²) gave
        // 7e-7 there).
        assert!((back - x).norm() < 1e-12, "point {i}: {:e}", (back - x).norm());
    }
}

#[test]
fn an_affine_cage_motion_moves_the_mesh_by_it() {
    let c = cage();
    let mesh = shapes::torus(0.8, 0.3, 24, 12).unwrap();
    let a = Matrix3::new(1.2, 0.3, -0.1, 0.0, 0.8, 0.4, 0.2, -0.3, 1.5);
    let t = Vector3::new(0.5, -2.0, 3.0);
    let f = |p: &Point3<f64>| Point3::from(a * p.coords + t);
    let moved: Vec<Point3<f64>> = c.mesh().positions().iter().map(f).collect();
    let out = cage_deform(&c, &moved, mesh.positions(), Outside::Refuse).unwrap();
    for (p, q) in mesh.positions().iter().zip(&out) {
        assert!((f(p) - q).norm() < 1e-10);
    }
    // The cage at rest reproduces the mesh.
    let rest = cage_deform(&c, c.mesh().positions(), mesh.positions(), Outside::Refuse).unwrap();
    for (p, q) in mesh.positions().iter().zip(&rest) {
        assert!((p - q).norm() < 1e-12);
    }
}

#[test]
fn points_on_the_cage_get_its_vertex_or_barycentric_coordinates() {
    let c = Cage::new(shapes::cube().unwrap()).unwrap();
    let cp = c.mesh().positions();
    let [a, b, d] = c.mesh().faces()[3].map(|v| v as usize);
    let on_face = Point3::from(cp[a].coords * 0.2 + cp[b].coords * 0.3 + cp[d].coords * 0.5);
    let l = mean_value_coordinates(&c, &[cp[5], on_face], Outside::Refuse).unwrap();
    for j in 0..8 {
        assert_eq!(l[(0, j)], if j == 5 { 1.0 } else { 0.0 });
    }
    assert!((l[(1, a)] - 0.2).abs() < 1e-12 && (l[(1, b)] - 0.3).abs() < 1e-12);
    assert!((l[(1, d)] - 0.5).abs() < 1e-12);
    // A convex cage: positive coordinates inside.
    let inside =
        mean_value_coordinates(&c, &[Point3::new(0.4, 0.1, -0.3)], Outside::Refuse).unwrap();
    assert!((0..8).all(|j| inside[(0, j)] > 0.0));
}

#[test]
fn outside_points_and_bad_cages_are_refused() {
    let c = cage();
    let far = [Point3::origin(), Point3::new(5.0, 0.0, 0.0)];
    let e = mean_value_coordinates(&c, &far, Outside::Refuse).unwrap_err();
    assert!(
        matches!(e, DeformError::OutsideCage { point: 1, winding } if winding.abs() < 1e-9),
        "{e}"
    );
    // Allowed, they still have linear precision.
    let l = mean_value_coordinates(&c, &far, Outside::Allow).unwrap();
    let back = (0..c.n_vertices())
        .fold(Point3::origin(), |p, j| p + c.mesh().positions()[j].coords * l[(1, j)]);
    assert!((back - far[1]).norm() < 1e-9);
    let moved = vec![Point3::origin(); 3];
    assert!(matches!(
        cage_deform(&c, &moved, &far[..1], Outside::Refuse),
        Err(DeformError::LengthMismatch { .. })
    ));
    // Holes, flipped faces, inward faces.
    let open = shapes::cylinder(1.0, 1.0, 8, 2).unwrap();
    assert!(
        matches!(Cage::new(open), Err(DeformError::InvalidCage { reason }) if reason.contains("hole"))
    );
    let cube = shapes::cube().unwrap();
    let mut f = cube.faces().to_vec();
    f[0] = [f[0][0], f[0][2], f[0][1]];
    let flipped = TriMesh::new(cube.positions().to_vec(), f).unwrap();
    assert!(
        matches!(Cage::new(flipped), Err(DeformError::InvalidCage { reason }) if reason.contains("oriented"))
    );
    let inward: Vec<[u32; 3]> = cube.faces().iter().map(|t| [t[0], t[2], t[1]]).collect();
    let inward = TriMesh::new(cube.positions().to_vec(), inward).unwrap();
    assert!(
        matches!(Cage::new(inward), Err(DeformError::InvalidCage { reason }) if reason.contains("inward"))
    );
}
