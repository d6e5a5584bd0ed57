use super::*;
use meridian_mesh_core::shapes;

/// A flat disk with its vertices moved in the plane (an irregular flat triangulation).
fn flat_irregular() -> TriMesh {
    let d = shapes::disk(1.0, 6, 24).unwrap();
    let pos: Vec<Point3<f64>> = d
        .positions()
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let r = p.coords.norm();
            // Interior vertices only, by a fifth of the spacing around their ring.
            let s = if r < 0.99 { 0.05 * r } else { 0.0 };
            let a = (i as f64 * 2.399).sin();
            let b = (i as f64 * 1.618).cos();
            Point3::new(p.x + s * a, p.y + s * b, 0.0)
        })
        .collect();
    TriMesh::new(pos, d.faces().to_vec()).unwrap()
}

fn handles() -> Vec<Vec<u32>> {
    // A region (the centre fan), three point handles in the middle ring, one on the rim.
    vec![vec![0, 1, 2, 3, 4], vec![80], vec![88], vec![94], vec![130]]
}

fn affine() -> (Matrix3<f64>, Vector3<f64>) {
    let a = Matrix3::new(1.2, -0.4, 0.1, 0.3, 0.9, -0.2, 0.5, 0.7, 1.1);
    (a, Vector3::new(0.3, -2.0, 0.7))
}

/// On a flat mesh `W · dofs` reproduces any affine map exactly, in the raw form (linear
/// precision: `W · rest_dofs = V`) as in the displacement form, for k = 2 and 3.
#[test]
fn reproduces_affine_maps_on_flat_meshes() {
    let m = flat_irregular();
    let hs = handles();
    let (a, t) = affine();
    for k in [2, 3] {
        let bc = BiharmonicCoordinates::new(&m, &hs, k, Unhandled::Error).unwrap();
        let raw = &bc.weights * bc.rest_dofs();
        for (v, p) in m.positions().iter().enumerate() {
            for d in 0..3 {
                assert!((raw[(v, d)] - p[d]).abs() < 1e-10, "k={k} v={v}: linear precision");
            }
        }
        let motions: Vec<HandleMotion> = hs
            .iter()
            .map(|h| match h.len() {
                1 => HandleMotion::Point(a * m.positions()[h[0] as usize] + t),
                _ => HandleMotion::Affine(a, t),
            })
            .collect();
        let moved = bc.deform(&motions).unwrap();
        let direct = &bc.weights * bc.dofs(&motions).unwrap();
        for (v, (p, q)) in moved.iter().zip(m.positions()).enumerate() {
            let want = a * q + t;
            assert!((p - want).norm() < 1e-10, "k={k} v={v}: {}", (p - want).norm());
            let w = Vector3::new(direct[(v, 0)], direct[(v, 1)], direct[(v, 2)]);
            assert!((w - want.coords).norm() < 1e-10);
        }
    }
}

/// Handles are interpolated: a point handle's column is its indicator at the handle
/// vertices, a region vertex's row is its `(x, y, z, 1)`; arbitrary motions land exactly.
#[test]
fn interpolates_handles() {
    let m = shapes::add_noise(
        &shapes::cylinder(0.3, 2.0, 16, 12).unwrap(),
        0.01,
        shapes::NoiseDirection::Isotropic,
        5,
    )
    .unwrap();
    let n = m.n_vertices() as u32;
    let hs = vec![(0..16).collect::<Vec<u32>>(), vec![100], vec![n - 5]];
    let bc = BiharmonicCoordinates::new(&m, &hs, 2, Unhandled::Error).unwrap();
    let w = bc.weights();
    for (h, verts) in hs.iter().enumerate() {
        for &v in verts {
            for c in 0..w.ncols() {
                let want = if !bc.columns(h).contains(&c) {
                    0.0
                } else if verts.len() == 1 {
                    1.0
                } else {
                    let j = c - bc.columns(h).start;
                    if j == 3 { 1.0 } else { m.positions()[v as usize][j] }
                };
                assert!((w[(v as usize, c)] - want).abs() < 1e-12, "h={h} v={v} c={c}");
            }
        }
    }
    let (a, t) = affine();
    let p1 = Point3::new(0.5, 0.5, 0.5);
    let p2 = Point3::new(-1.0, 0.0, 3.0);
    let moved = bc
        .deform(&[HandleMotion::Affine(a, t), HandleMotion::Point(p1), HandleMotion::Point(p2)])
        .unwrap();
    for &v in &hs[0] {
        assert!((moved[v as usize] - (a * m.positions()[v as usize] + t)).norm() < 1e-12);
    }
    assert!((moved[100] - p1).norm() < 1e-12);
    assert!((moved[(n - 5) as usize] - p2).norm() < 1e-12);
}

/// Every row sums to one over the constant columns (partition of unity), on a curved closed
/// surface and on a flat one, for k = 2 and 3; the rest pose gives the rest shape.
#[test]
fn rows_sum_to_one() {
    let sphere = shapes::icosphere(2).unwrap();
    let closed_handles = vec![vec![0], vec![5], vec![11], vec![20, 21, 22, 23, 60]];
    for (m, hs) in [(sphere, closed_handles), (flat_irregular(), handles())] {
        for k in [2, 3] {
            let bc = BiharmonicCoordinates::new(&m, &hs, k, Unhandled::Error).unwrap();
            let cols = bc.constant_columns();
            for v in 0..m.n_vertices() {
                let s: f64 = cols.iter().map(|&c| bc.weights()[(v, c)]).sum();
                assert!((s - 1.0).abs() < 1e-10, "k={k} v={v}: {s}");
            }
            let rest: Vec<HandleMotion> = hs
                .iter()
                .map(|h| match h.len() {
                    1 => HandleMotion::Point(m.positions()[h[0] as usize]),
                    _ => HandleMotion::Affine(Matrix3::identity(), Vector3::zeros()),
                })
                .collect();
            let same = bc.deform(&rest).unwrap();
            assert!(same.iter().zip(m.positions()).all(|(p, q)| (p - q).norm() < 1e-12));
        }
    }
}

#[test]
fn bad_handles_are_typed_errors() {
    let m = shapes::disk(1.0, 4, 12).unwrap();
    let err = |hs: Vec<Vec<u32>>, k| {
        BiharmonicCoordinates::new(&m, &hs, k, Unhandled::Error).unwrap_err()
    };
    assert!(matches!(err(vec![], 2), DeformError::NoHandles));
    assert!(matches!(
        err(vec![vec![0], vec![]], 2),
        DeformError::InvalidParameter { name: "handles", .. }
    ));
    assert!(matches!(err(vec![vec![0], vec![999]], 2), DeformError::HandleOutOfRange { .. }));
    assert!(matches!(err(vec![vec![0, 1, 2], vec![2]], 2), DeformError::DuplicateHandle { .. }));
    assert!(matches!(err(vec![vec![0, 1, 2]], 4), DeformError::InvalidParameter { name: "k", .. }));
    // Two point handles on a flat disk leave an affine function free: refused, not NaN.
    assert!(matches!(
        err(vec![vec![0], vec![30]], 2),
        DeformError::InvalidParameter { name: "handles", .. }
    ));
    let bc =
        BiharmonicCoordinates::new(&m, &[vec![0, 1, 2], vec![30]], 2, Unhandled::Error).unwrap();
    assert!(matches!(bc.deform_points(&[Point3::origin()]), Err(DeformError::TargetCount { .. })));
    assert!(bc.deform_points(&[Point3::origin(), Point3::origin()]).is_err());
    let nan = HandleMotion::Point(Point3::new(f64::NAN, 0.0, 0.0));
    assert!(matches!(
        bc.deform(&[HandleMotion::Affine(Matrix3::identity(), Vector3::zeros()), nan]),
        Err(DeformError::NonFiniteTarget { index: 1, .. })
    ));
}
