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
    // Measured: 1.2e-15 at worst, down to 1e-6 from a face (the paper's √(1 − c²) gave 7e-7
    // there).
    assert_linear_precision(&c, &pts, &l, 1e-12);
}

/// Every row of `l` sums to one and reproduces its point from the cage vertices, within `tol`.
fn assert_linear_precision(c: &Cage, pts: &[Point3<f64>], l: &faer::Mat<f64>, tol: f64) {
    for (i, x) in pts.iter().enumerate() {
        let sum: f64 = (0..c.n_vertices()).map(|j| l[(i, j)]).sum();
        assert!((sum - 1.0).abs() < tol, "point {i}: {sum}");
        let back = (0..c.n_vertices())
            .fold(Point3::origin(), |p, j| p + c.mesh().positions()[j].coords * l[(i, j)]);
        assert!((back - x).norm() < tol, "point {i}: {:e}", (back - x).norm());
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

/// Harmonic coordinates on the grid: rows sum to one, linear functions (so affine maps of the
/// cage) are reproduced to rounding, at points deep inside and near the faces.
#[test]
fn harmonic_coordinates_have_linear_precision() {
    let c = cage();
    let hc = HarmonicCage::new(&c, 24).unwrap();
    let pts = inside_points(&c);
    let l = hc.coordinates(&pts, Outside::Refuse).unwrap();
    assert_linear_precision(&c, &pts, &l, 1e-10);
    let a = Matrix3::new(1.1, 0.2, -0.3, 0.0, 0.9, 0.4, 0.25, -0.1, 1.3);
    let t = Vector3::new(0.5, -1.0, 2.0);
    let moved: Vec<Point3<f64>> = c.mesh().positions().iter().map(|p| a * p + t).collect();
    let out = hc.deform(&moved, &pts, Outside::Refuse).unwrap();
    for (p, x) in out.iter().zip(&pts) {
        assert!((p - (a * x + t)).norm() < 1e-9);
    }
}

/// On a non-convex cage the harmonic coordinates stay nearly non-negative inside, where the
/// mean value coordinates reach across the slot and go negative: a U-shaped cage (a box with a
/// slot cut from the top), points in one arm.
#[test]
fn harmonic_coordinates_are_non_negative_where_mvc_are_not() {
    let u = u_shape();
    let c = Cage::new(u).unwrap();
    let pts: Vec<Point3<f64>> =
        (0..5).map(|i| Point3::new(-0.6, 0.2 + 0.15 * i as f64, 0.0)).collect();
    let h = HarmonicCage::new(&c, 40).unwrap().coordinates(&pts, Outside::Refuse).unwrap();
    let m = mean_value_coordinates(&c, &pts, Outside::Refuse).unwrap();
    let min = |l: &faer::Mat<f64>| {
        l.col_iter().flat_map(|c| c.iter().copied().collect::<Vec<_>>()).fold(f64::MAX, f64::min)
    };
    // Measured: harmonic −3.4e-3 (from the band's mean value coordinates, outside the cage
    // and within a cell of it), mean value −1.8e-2.
    assert!(min(&h) > -5e-3, "harmonic min {}", min(&h));
    assert!(min(&m) < 3.0 * min(&h), "mvc min {} vs harmonic {}", min(&m), min(&h));
}

/// A U-shaped closed cage: the box [−1, 1] × [−1, 1] × [−½, ½] with the slot
/// [−0.2, 0.2] × [0, 1] removed, as an extruded polygon.
fn u_shape() -> TriMesh {
    // The outline (counter-clockwise seen from +z).
    let outline = [
        (-1.0, -1.0),
        (1.0, -1.0),
        (1.0, 1.0),
        (0.2, 1.0),
        (0.2, 0.0),
        (-0.2, 0.0),
        (-0.2, 1.0),
        (-1.0, 1.0),
    ];
    let n = outline.len() as u32;
    let mut pos: Vec<Point3<f64>> = Vec::new();
    for z in [-0.5, 0.5] {
        pos.extend(outline.iter().map(|&(x, y)| Point3::new(x, y, z)));
    }
    let mut faces = Vec::new();
    // Caps: the U as three convex pieces (the bottom bar and two arms), fanned.
    let pieces: [&[u32]; 3] = [&[0, 1, 4, 5], &[1, 2, 3, 4], &[5, 6, 7, 0]];
    for piece in pieces {
        for w in 1..piece.len() - 1 {
            let (a, b, c) = (piece[0], piece[w], piece[w + 1]);
            faces.push([a + n, b + n, c + n]); // top, +z
            faces.push([c, b, a]); // bottom, −z
        }
    }
    // Sides.
    for i in 0..n {
        let j = (i + 1) % n;
        faces.push([i, j, j + n]);
        faces.push([i, j + n, i + n]);
    }
    TriMesh::new(pos, faces).unwrap()
}

#[test]
fn harmonic_cage_refuses_bad_input() {
    let c = cage();
    assert!(matches!(
        HarmonicCage::new(&c, 2),
        Err(DeformError::InvalidParameter { name: "resolution", .. })
    ));
    let hc = HarmonicCage::new(&c, 8).unwrap();
    let far = [Point3::new(10.0, 0.0, 0.0)];
    assert!(matches!(hc.coordinates(&far, Outside::Refuse), Err(DeformError::OutsideCage { .. })));
    assert!(matches!(
        hc.coordinates(&far, Outside::Allow),
        Err(DeformError::InvalidParameter { name: "resolution", .. })
    ));
    assert!(hc.deform(&[Point3::origin()], &[Point3::origin()], Outside::Refuse).is_err());
}
