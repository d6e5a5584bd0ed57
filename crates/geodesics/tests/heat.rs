//! The heat method against exact distances and its own invariants.
#![allow(missing_docs, clippy::unwrap_used)]

use meridian_geodesics::{
    Boundary, GeodesicsError, HeatParams, HeatSolver, SurfacePoint, exact_distance,
};
use meridian_mesh_core::TriMesh;
use meridian_mesh_core::nalgebra::Point3;
use meridian_mesh_core::shapes;

#[test]
fn close_to_exact_on_a_sphere() {
    let mesh = shapes::icosphere(3).unwrap();
    let solver = HeatSolver::new(&mesh, &HeatParams::default()).unwrap();
    let d = solver.distance(&[SurfacePoint::Vertex(0)]).unwrap();
    let x = exact_distance(&mesh, &[0]).unwrap();
    assert_eq!(d[0], 0.0);
    let max = x.iter().cloned().fold(0.0, f64::max);
    let mean = d.iter().zip(&x).map(|(a, b)| (a - b).abs()).sum::<f64>() / d.len() as f64 / max;
    // Measured 4e-3 of the largest distance (libigl: 3.9e-3 on icosphere4, peer notes).
    assert!(mean < 1e-2, "mean error {mean}");
}

#[test]
fn multi_column_solve_equals_single_solves() {
    let mesh = shapes::torus(1.0, 0.3, 32, 16).unwrap();
    let solver = HeatSolver::new(&mesh, &HeatParams::default()).unwrap();
    let a = [SurfacePoint::Vertex(3)];
    let b = [SurfacePoint::Vertex(100), SurfacePoint::Face { face: 7, bary: [0.2, 0.3, 0.5] }];
    let both = solver.distances(&[&a, &b]).unwrap();
    let (da, db) = (solver.distance(&a).unwrap(), solver.distance(&b).unwrap());
    for v in 0..mesh.n_vertices() {
        assert!((both[0][v] - da[v]).abs() < 1e-10 && (both[1][v] - db[v]).abs() < 1e-10);
        assert!(db[v].is_finite());
    }
}

#[test]
fn boundary_conditions_on_a_flat_grid() {
    let mesh = shapes::grid(24, 24).unwrap();
    let p = mesh.positions();
    for boundary in [Boundary::Neumann, Boundary::Dirichlet, Boundary::Average] {
        let solver =
            HeatSolver::new(&mesh, &HeatParams { boundary, ..Default::default() }).unwrap();
        let src = 12 * 25 + 12;
        let d = solver.distance(&[SurfacePoint::Vertex(src)]).unwrap();
        let err = (0..p.len()).map(|v| (d[v] - (p[v] - p[src as usize]).norm()).abs()).sum::<f64>()
            / p.len() as f64;
        assert!(err < 0.02, "{boundary:?}: mean error {err}");
    }
}

#[test]
fn unreachable_components_are_infinite_and_bad_input_is_an_error() {
    let mut pos = shapes::icosphere(2).unwrap().positions().to_vec();
    let mut faces = shapes::icosphere(2).unwrap().faces().to_vec();
    let n = pos.len() as u32;
    pos.extend([
        Point3::new(5.0, 0.0, 0.0),
        Point3::new(6.0, 0.0, 0.0),
        Point3::new(5.0, 1.0, 0.0),
    ]);
    faces.push([n, n + 1, n + 2]);
    let mesh = TriMesh::new(pos, faces).unwrap();
    let solver = HeatSolver::new(&mesh, &HeatParams::default()).unwrap();
    let d = solver.distance(&[SurfacePoint::Vertex(0)]).unwrap();
    assert!(d[..n as usize].iter().all(|x| x.is_finite()));
    assert!(d[n as usize..].iter().all(|x| x.is_infinite()));
    assert!(matches!(solver.distance(&[]), Err(GeodesicsError::EmptySources)));
    assert!(matches!(
        solver.distance(&[SurfacePoint::Vertex(n + 7)]),
        Err(GeodesicsError::SourceOutOfRange { .. })
    ));
    let bad = HeatParams { time_factor: 0.0, ..Default::default() };
    assert!(matches!(HeatSolver::new(&mesh, &bad), Err(GeodesicsError::InvalidParameter { .. })));
}
