//! Exact geodesics against closed forms and invariants. Tolerances are relative to the mesh
//! scale (unit-sized meshes here), stated per test.
#![allow(missing_docs, clippy::unwrap_used)]

use meridian_geodesics::{
    ExactGeodesics, ExactParams, GeodesicsError, SurfacePoint, dijkstra_distance, exact_distance,
    fmm_distance,
};
use meridian_mesh_core::TriMesh;
use meridian_mesh_core::nalgebra::Point3;
use meridian_mesh_core::shapes::{self, NoiseDirection, add_noise};
use proptest::prelude::*;

fn noisy_sphere(level: u32, seed: u64) -> TriMesh {
    add_noise(&shapes::icosphere(level).unwrap(), 0.03, NoiseDirection::Isotropic, seed).unwrap()
}

fn path_length(mesh: &TriMesh, path: &[SurfacePoint]) -> f64 {
    path.windows(2).map(|w| (w[1].position(mesh) - w[0].position(mesh)).norm()).sum()
}

#[test]
fn flat_grid_is_euclidean() {
    let mesh = shapes::grid(12, 9).unwrap();
    let p = mesh.positions();
    for src in [0u32, 17, 64] {
        let d = exact_distance(&mesh, &[src]).unwrap();
        for (v, &dv) in d.iter().enumerate() {
            let e = (p[v] - p[src as usize]).norm();
            assert!((dv - e).abs() < 1e-12, "vertex {v}: {dv} vs {e}");
        }
    }
}

#[test]
fn face_point_source_on_a_grid_is_euclidean() {
    let mesh = shapes::grid(6, 6).unwrap();
    let src = SurfacePoint::Face { face: 20, bary: [0.2, 0.3, 0.5] };
    let s = src.position(&mesh);
    let field =
        ExactGeodesics::new(&mesh).unwrap().propagate(&[src], &ExactParams::default()).unwrap();
    for (v, &dv) in field.distances().iter().enumerate() {
        assert!((dv - (mesh.positions()[v] - s).norm()).abs() < 1e-12);
    }
    // Paths on a flat convex domain are straight: source and target only.
    let path = field.path(&SurfacePoint::Vertex(3)).unwrap();
    assert_eq!(path.first(), Some(&src));
    assert!((path_length(&mesh, &path) - field.distances()[3]).abs() < 1e-12);
}

#[test]
fn cube_closed_forms() {
    // Unit cube: adjacent corner 1, face diagonal √2, opposite corner √5 (two faces unfolded).
    let mesh = shapes::cube().unwrap();
    let p = mesh.positions();
    let d = exact_distance(&mesh, &[0]).unwrap();
    for v in 1..8 {
        let manhattan = (p[v] - p[0]).abs().sum();
        let expected = match manhattan.round() as i32 {
            1 => 1.0,
            2 => 2f64.sqrt(),
            _ => 5f64.sqrt(),
        };
        assert!((d[v] - expected).abs() < 1e-12, "corner {v}: {} vs {expected}", d[v]);
    }
    let field = ExactGeodesics::new(&mesh)
        .unwrap()
        .propagate(&[SurfacePoint::Vertex(0)], &ExactParams::default())
        .unwrap();
    let path = field.path(&SurfacePoint::Vertex(7)).unwrap();
    assert!((path_length(&mesh, &path) - 5f64.sqrt()).abs() < 1e-12);
    assert!(path.len() >= 3, "the path to the opposite corner crosses an edge: {path:?}");
}

#[test]
fn regular_tetrahedron_edges_are_geodesics() {
    let s = 1.0 / 8f64.sqrt();
    let pos = vec![
        Point3::new(s, s, s),
        Point3::new(s, -s, -s),
        Point3::new(-s, s, -s),
        Point3::new(-s, -s, s),
    ];
    let mesh = TriMesh::new(pos, vec![[0, 1, 2], [0, 3, 1], [0, 2, 3], [1, 3, 2]]).unwrap();
    let d = exact_distance(&mesh, &[0]).unwrap();
    assert!(d[1..].iter().all(|x| (x - 1.0).abs() < 1e-12));
    // Centre of the opposite face: 1/√3 from its corners, reached through a neighbouring face
    // unfolded flat: the distance is the planar one in the rhombus, √3/2 + 1/(2√3) = 2/√3.
    let field = ExactGeodesics::new(&mesh)
        .unwrap()
        .propagate(&[SurfacePoint::Vertex(0)], &ExactParams::default())
        .unwrap();
    let c = field.distance_at(&SurfacePoint::Face { face: 3, bary: [1.0 / 3.0; 3] }).unwrap();
    assert!((c - 2.0 / 3f64.sqrt()).abs() < 1e-12, "{c}");
}

#[test]
fn multiple_sources_are_the_minimum_of_single_ones() {
    let mesh = noisy_sphere(2, 3);
    let (a, b) = (exact_distance(&mesh, &[5]).unwrap(), exact_distance(&mesh, &[77]).unwrap());
    let ex = ExactGeodesics::new(&mesh).unwrap();
    let both = ex
        .propagate(&[SurfacePoint::Vertex(5), SurfacePoint::Vertex(77)], &ExactParams::default())
        .unwrap();
    for v in 0..mesh.n_vertices() {
        assert!((both.distances()[v] - a[v].min(b[v])).abs() < 1e-12);
        let near = if a[v] <= b[v] { 0 } else { 1 };
        if (a[v] - b[v]).abs() > 1e-9 {
            assert_eq!(both.nearest_source(v as u32), Some(near));
        }
    }
}

#[test]
fn paths_have_the_reported_length() {
    let mesh = noisy_sphere(3, 7);
    let field = ExactGeodesics::new(&mesh)
        .unwrap()
        .propagate(&[SurfacePoint::Vertex(0)], &ExactParams::default())
        .unwrap();
    for t in (1..mesh.n_vertices() as u32).step_by(37) {
        let path = field.path(&SurfacePoint::Vertex(t)).unwrap();
        let d = field.distances()[t as usize];
        let l = path_length(&mesh, &path);
        assert!((l - d).abs() < 1e-9 * d.max(1.0), "target {t}: path {l} vs distance {d}");
        assert_eq!(path[0], SurfacePoint::Vertex(0));
        assert_eq!(*path.last().unwrap(), SurfacePoint::Vertex(t));
    }
    let target = SurfacePoint::Face { face: 100, bary: [0.1, 0.6, 0.3] };
    let path = field.path(&target).unwrap();
    let d = field.distance_at(&target).unwrap();
    assert!((path_length(&mesh, &path) - d).abs() < 1e-9);
}

#[test]
fn cutoff_keeps_near_values_and_drops_far_ones() {
    let mesh = noisy_sphere(3, 1);
    let ex = ExactGeodesics::new(&mesh).unwrap();
    let src = [SurfacePoint::Vertex(0)];
    let full = ex.propagate(&src, &ExactParams::default()).unwrap();
    let cut =
        ex.propagate(&src, &ExactParams { max_distance: Some(1.0), ..Default::default() }).unwrap();
    assert!(cut.n_windows() < full.n_windows());
    for (f, c) in full.distances().iter().zip(cut.distances()) {
        if *f <= 1.0 {
            assert!((f - c).abs() < 1e-12);
        } else {
            assert_eq!(*c, f64::INFINITY);
        }
    }
}

#[test]
fn distances_only_gives_the_same_distances_in_less_memory() {
    let lean = ExactParams { distances_only: true, ..Default::default() };
    let grid = shapes::grid(24, 17).unwrap();
    for (mesh, src) in [
        (noisy_sphere(4, 3), vec![SurfacePoint::Vertex(0)]),
        (
            noisy_sphere(3, 5),
            vec![SurfacePoint::Vertex(7), SurfacePoint::Face { face: 40, bary: [0.2, 0.3, 0.5] }],
        ),
        (grid, vec![SurfacePoint::Vertex(3)]),
    ] {
        let ex = ExactGeodesics::new(&mesh).unwrap();
        let full = ex.propagate(&src, &ExactParams::default()).unwrap();
        let part = ex.propagate(&src, &lean).unwrap();
        for (v, (f, p)) in full.distances().iter().zip(part.distances()).enumerate() {
            assert!((f - p).abs() <= 1e-14 * f.max(1.0), "vertex {v}: {f} vs {p}");
            assert_eq!(full.nearest_source(v as u32), part.nearest_source(v as u32));
        }
        assert!(
            part.peak_windows() < full.peak_windows(),
            "{} vs {}",
            part.peak_windows(),
            full.peak_windows()
        );
        assert_eq!(part.n_windows(), 0);
        assert!(matches!(
            part.path(&SurfacePoint::Vertex(1)),
            Err(GeodesicsError::WindowsReleased)
        ));
        let inside = SurfacePoint::Face { face: 0, bary: [0.2, 0.3, 0.5] };
        assert!(matches!(part.distance_at(&inside), Err(GeodesicsError::WindowsReleased)));
        assert_eq!(part.distance_at(&SurfacePoint::Vertex(2)).unwrap(), part.distances()[2]);
    }
    // With a cutoff as well.
    let mesh = noisy_sphere(3, 1);
    let ex = ExactGeodesics::new(&mesh).unwrap();
    let cut = ExactParams { max_distance: Some(1.0), distances_only: true };
    let a = ex.propagate(&[SurfacePoint::Vertex(0)], &cut).unwrap();
    let b = ex
        .propagate(
            &[SurfacePoint::Vertex(0)],
            &ExactParams { max_distance: Some(1.0), ..Default::default() },
        )
        .unwrap();
    assert_eq!(a.distances(), b.distances());
}

#[test]
fn baselines_bracket_and_approach_exact() {
    let mesh = shapes::icosphere(4).unwrap();
    let exact = exact_distance(&mesh, &[0]).unwrap();
    let graph = dijkstra_distance(&mesh, &[0]).unwrap();
    let fmm = fmm_distance(&mesh, &[0]).unwrap();
    let (mut fmm_err, mut graph_err) = (0.0, 0.0);
    for v in 1..mesh.n_vertices() {
        assert!(exact[v] <= graph[v] + 1e-12, "edge paths are never shorter");
        fmm_err += (fmm[v] - exact[v]).abs() / exact[v];
        graph_err += (graph[v] - exact[v]) / exact[v];
    }
    // Measured: mean relative error 1.5e-2 (fast marching) and 8.6e-2 (Dijkstra); fast marching's
    // largest errors (12%) sit two rings from the point source, where no wave is planar.
    let n = (mesh.n_vertices() - 1) as f64;
    assert!(fmm_err / n < 0.02, "fast marching mean relative error {}", fmm_err / n);
    assert!(fmm_err < graph_err / 4.0);
}

#[test]
fn non_manifold_fins_and_disconnected_parts() {
    // Three triangles on the edge 0–1, plus a separate triangle.
    let pos = vec![
        Point3::new(0.0, 0.0, 0.0),
        Point3::new(1.0, 0.0, 0.0),
        Point3::new(0.5, 1.0, 0.0),
        Point3::new(0.5, -1.0, 0.0),
        Point3::new(0.5, 0.0, 1.0),
        Point3::new(5.0, 0.0, 0.0),
        Point3::new(6.0, 0.0, 0.0),
        Point3::new(5.0, 1.0, 0.0),
    ];
    let faces = vec![[0, 1, 2], [1, 0, 3], [0, 1, 4], [5, 6, 7]];
    let mesh = TriMesh::new(pos, faces).unwrap();
    let ex = ExactGeodesics::new(&mesh).unwrap();
    let src = SurfacePoint::Face { face: 0, bary: [0.3, 0.3, 0.4] };
    let s = src.position(&mesh);
    let field = ex.propagate(&[src], &ExactParams::default()).unwrap();
    let d = field.distances();
    // Fin 1 through the shared edge: unfold fin 2 and fin 3 into the plane of fin 1.
    let unfold = |v: Point3<f64>, r: f64| Point3::new(v.x, -r, 0.0);
    assert!((d[3] - (unfold(mesh.positions()[3], 1.0) - s).norm()).abs() < 1e-12);
    assert!((d[4] - (unfold(mesh.positions()[4], 1.0) - s).norm()).abs() < 1e-12);
    assert!(d[5..].iter().all(|x| x.is_infinite()));
    assert!(matches!(field.path(&SurfacePoint::Vertex(6)), Err(GeodesicsError::Unreachable)));
    assert!(dijkstra_distance(&mesh, &[0]).unwrap()[6].is_infinite());
}

#[test]
fn bad_input_is_an_error() {
    let mesh = shapes::icosphere(1).unwrap();
    let ex = ExactGeodesics::new(&mesh).unwrap();
    let p = ExactParams::default();
    assert!(matches!(ex.propagate(&[], &p), Err(GeodesicsError::EmptySources)));
    assert!(matches!(
        ex.propagate(&[SurfacePoint::Vertex(9999)], &p),
        Err(GeodesicsError::SourceOutOfRange { index: 9999, .. })
    ));
    assert!(matches!(
        ex.propagate(&[SurfacePoint::Face { face: 0, bary: [0.5, 0.6, 0.1] }], &p),
        Err(GeodesicsError::InvalidBarycentric { .. })
    ));
    assert!(matches!(
        ex.propagate(
            &[SurfacePoint::Vertex(0)],
            &ExactParams { max_distance: Some(-1.0), ..Default::default() }
        ),
        Err(GeodesicsError::InvalidParameter { .. })
    ));
    assert!(matches!(dijkstra_distance(&mesh, &[]), Err(GeodesicsError::EmptySources)));
    assert!(matches!(fmm_distance(&mesh, &[500]), Err(GeodesicsError::SourceOutOfRange { .. })));
    let flat = TriMesh::new(
        vec![Point3::new(0.0, 0.0, 0.0), Point3::new(1.0, 0.0, 0.0), Point3::new(2.0, 0.0, 0.0)],
        vec![[0, 1, 2]],
    )
    .unwrap();
    assert!(matches!(ExactGeodesics::new(&flat), Err(GeodesicsError::DegenerateFace { face: 0 })));
    assert!(matches!(fmm_distance(&flat, &[0]), Err(GeodesicsError::DegenerateFace { .. })));
    assert_eq!(dijkstra_distance(&flat, &[0]).unwrap()[2], 2.0);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]

    #[test]
    fn symmetric_and_triangle_inequality(seed in 0u64..1000, a in 0u32..162, b in 0u32..162, c in 0u32..162) {
        let mesh = noisy_sphere(2, seed);
        let ex = ExactGeodesics::new(&mesh).unwrap();
        let run = |s: u32| ex.propagate(&[SurfacePoint::Vertex(s)], &ExactParams::default()).unwrap().into_distances();
        let (da, db) = (run(a), run(b));
        let (ab, ba) = (da[b as usize], db[a as usize]);
        prop_assert!((ab - ba).abs() <= 1e-10 * ab.max(1.0), "d(a,b) = {} but d(b,a) = {}", ab, ba);
        prop_assert!(da[c as usize] <= ab + db[c as usize] + 1e-12);
    }
}
