//! End-to-end properties of screened Poisson reconstruction, trimming and bad input.

use meridian_mesh_core::nalgebra::{Point3, Vector3};
use meridian_reconstruction::{
    Boundary, Degree, PoissonParams, ReconstructionError, TrimParams, reconstruct, trim,
};

/// `n` points on a sphere (Fibonacci spiral) with outward normals.
fn sphere(n: usize, r: f64) -> (Vec<Point3<f64>>, Vec<Vector3<f64>>) {
    let pts: Vec<Point3<f64>> = (0..n)
        .map(|i| {
            let z = 1.0 - 2.0 * (i as f64 + 0.5) / n as f64;
            let t = i as f64 * 2.399_963_229_728_653;
            let s = (1.0 - z * z).sqrt();
            Point3::new(r * s * t.cos(), r * s * t.sin(), r * z)
        })
        .collect();
    let nrm = pts.iter().map(|p| p.coords / r).collect();
    (pts, nrm)
}

fn max_sphere_error(mesh: &meridian_mesh_core::TriMesh, r: f64) -> f64 {
    mesh.positions().iter().map(|p| (p.coords.norm() - r).abs()).fold(0.0, f64::max)
}

#[test]
fn sphere_is_closed_manifold_and_close_for_both_degrees_and_boundaries() {
    let (p, n) = sphere(3000, 1.0);
    for degree in [Degree::One, Degree::Two] {
        for boundary in [Boundary::Neumann, Boundary::Dirichlet] {
            let params = PoissonParams { depth: 6, degree, boundary, ..Default::default() };
            let rec = reconstruct(&p, &n, &params).unwrap();
            let t = rec.mesh.topology();
            assert!(
                t.is_closed() && t.is_edge_manifold() && t.is_orientable(),
                "{degree:?} {boundary:?}"
            );
            assert_eq!(t.euler_characteristic(), 2);
            assert!(rec.mesh.positions().iter().all(|q| q.iter().all(|x| x.is_finite())));
            // Outward: positive signed volume.
            let vol = meridian_mesh_core::geometry::signed_volume(&rec.mesh);
            assert!(vol > 0.0, "{degree:?} {boundary:?}: volume {vol}");
            let err = max_sphere_error(&rec.mesh, 1.0);
            assert!(err < 0.03, "{degree:?} {boundary:?}: {err}");
            assert_eq!(rec.density.len(), rec.mesh.n_vertices());
            assert!(rec.density.iter().all(|d| d.is_finite() && *d >= 0.0));
            assert!((rec.iso - 0.5).abs() < 0.25, "iso {}", rec.iso);
            // The octree is adaptive: the finest depth holds a band, not a grid.
            let last = rec.stats.last().unwrap();
            assert!(last.ghosts > 0 && last.unknowns < 66usize.pow(3) / 2);
        }
    }
}

#[test]
fn torus_has_genus_one() {
    let shape = meridian_mesh_core::shapes::torus(1.0, 0.4, 128, 64).unwrap();
    let p = shape.positions().to_vec();
    let n: Vec<Vector3<f64>> = p
        .iter()
        .map(|q| {
            let ring = Vector3::new(q.x, q.y, 0.0).normalize();
            (q.coords - ring).normalize()
        })
        .collect();
    let rec = reconstruct(&p, &n, &PoissonParams { depth: 6, ..Default::default() }).unwrap();
    let t = rec.mesh.topology();
    assert!(t.is_closed() && t.is_manifold());
    assert_eq!(t.genus(), Some(1));
}

#[test]
fn same_bits_on_one_and_two_threads() {
    let (p, n) = sphere(4000, 1.0);
    let params = PoissonParams { depth: 6, ..Default::default() };
    let run = |threads| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| reconstruct(&p, &n, &params).unwrap())
    };
    let (a, b) = (run(1), run(2));
    assert_eq!(a.mesh.faces(), b.mesh.faces());
    let bits = |m: &meridian_mesh_core::TriMesh| {
        m.positions()
            .iter()
            .flat_map(|q| q.iter().map(|x| x.to_bits()).collect::<Vec<_>>())
            .collect::<Vec<_>>()
    };
    assert_eq!(bits(&a.mesh), bits(&b.mesh));
    assert_eq!(a.iso.to_bits(), b.iso.to_bits());
    assert_eq!(
        a.density.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
        b.density.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
    );
}

#[test]
fn memory_bound_lowers_the_depth_and_says_so() {
    let (p, n) = sphere(3000, 1.0);
    let full = reconstruct(&p, &n, &PoissonParams { depth: 6, ..Default::default() }).unwrap();
    assert_eq!(full.depth, 6);
    assert!(full.notes.is_empty());
    // Exactly the estimate fits; one byte less lowers the depth.
    let fits =
        PoissonParams { depth: 6, max_memory: Some(full.memory_estimate), ..Default::default() };
    assert_eq!(reconstruct(&p, &n, &fits).unwrap().depth, 6);
    let params = PoissonParams {
        depth: 6,
        max_memory: Some(full.memory_estimate - 1),
        ..Default::default()
    };
    let low = reconstruct(&p, &n, &params).unwrap();
    assert_eq!(low.depth, 5);
    assert_eq!(low.notes.len(), 1, "{:?}", low.notes);
    assert!(low.notes[0].contains("stopped at depth 5"));
    assert!(low.memory_estimate < full.memory_estimate);
    assert!(low.mesh.topology().is_closed());
    let tiny = PoissonParams { depth: 6, max_memory: Some(1000), ..Default::default() };
    assert!(matches!(reconstruct(&p, &n, &tiny), Err(ReconstructionError::MemoryBound { .. })));
}

#[test]
fn trimming_opens_a_scanned_hemisphere() {
    // Only the upper half is scanned: the closed reconstruction bubbles below, trimming cuts
    // the unsupported part away.
    let (p, n) = sphere(6000, 1.0);
    let (p, n): (Vec<_>, Vec<_>) = p.into_iter().zip(n).filter(|(q, _)| q.z > 0.0).unzip();
    let rec = reconstruct(&p, &n, &PoissonParams { depth: 6, ..Default::default() }).unwrap();
    // The bubble below reaches the bounding cube (1.1 × the hemisphere's extent), where the
    // level set is cut: edge-manifold, not closed.
    assert!(rec.mesh.topology().is_edge_manifold());
    let faces_before = rec.mesh.n_faces();
    let t = trim(&rec.mesh, &rec.density, &TrimParams { quantile: 0.3, island_fraction: 0.01 })
        .unwrap();
    assert!(t.removed_low_density > 0);
    assert!(t.mesh.n_faces() < faces_before);
    assert_eq!(t.density.len(), t.mesh.n_vertices());
    let topo = t.mesh.topology();
    assert!(!topo.is_closed(), "trimmed mesh should be open");
    // What is left is the scanned part: mostly above the equator.
    let below = t.mesh.positions().iter().filter(|q| q.z < -0.3).count();
    assert!(below * 20 < t.mesh.n_vertices(), "{below} of {}", t.mesh.n_vertices());
    assert!(
        trim(&rec.mesh, &rec.density, &TrimParams { quantile: 1.5, island_fraction: 0.0 }).is_err()
    );
    assert!(trim(&rec.mesh, &rec.density[1..], &TrimParams::default()).is_err());
}

#[test]
fn bad_input_gives_typed_errors() {
    let (p, n) = sphere(500, 1.0);
    let params = PoissonParams { depth: 5, ..Default::default() };
    assert!(matches!(reconstruct(&[], &[], &params), Err(ReconstructionError::Empty)));
    assert!(matches!(
        reconstruct(&p, &n[1..], &params),
        Err(ReconstructionError::LengthMismatch { .. })
    ));
    let mut bad = p.clone();
    bad[7].y = f64::NAN;
    assert!(matches!(
        reconstruct(&bad, &n, &params),
        Err(ReconstructionError::NonFinitePoint { index: 7 })
    ));
    bad[7].y = f64::INFINITY;
    assert!(matches!(
        reconstruct(&bad, &n, &params),
        Err(ReconstructionError::NonFinitePoint { index: 7 })
    ));
    let mut bn = n.clone();
    bn[3] = Vector3::zeros();
    assert!(matches!(
        reconstruct(&p, &bn, &params),
        Err(ReconstructionError::InvalidNormal { index: 3 })
    ));
    bn[3] = Vector3::new(f64::NAN, 0.0, 0.0);
    assert!(matches!(
        reconstruct(&p, &bn, &params),
        Err(ReconstructionError::InvalidNormal { index: 3 })
    ));
    for depth in [0, 17] {
        let q = PoissonParams { depth, ..Default::default() };
        assert!(matches!(
            reconstruct(&p, &n, &q),
            Err(ReconstructionError::InvalidParameter { .. })
        ));
    }
    let q = PoissonParams { screening: -1.0, ..params.clone() };
    assert!(matches!(reconstruct(&p, &n, &q), Err(ReconstructionError::InvalidParameter { .. })));
    let same = vec![Point3::new(1.0, 2.0, 3.0); 10];
    let up = vec![Vector3::z(); 10];
    assert!(matches!(reconstruct(&same, &up, &params), Err(ReconstructionError::Degenerate(_))));
}

#[test]
fn duplicates_planes_and_lines_never_give_nan_vertices() {
    let params = PoissonParams { depth: 5, ..Default::default() };
    // Every point twice.
    let (p, n) = sphere(800, 1.0);
    let p2: Vec<_> = p.iter().chain(&p).copied().collect();
    let n2: Vec<_> = n.iter().chain(&n).copied().collect();
    let rec = reconstruct(&p2, &n2, &params).unwrap();
    assert!(rec.mesh.topology().is_closed());
    // A plane and a line: a documented result or a typed error, never a panic or NaN.
    let plane: Vec<Point3<f64>> =
        (0..400).map(|i| Point3::new((i % 20) as f64, (i / 20) as f64, 0.0)).collect();
    let line: Vec<Point3<f64>> = (0..100).map(|i| Point3::new(i as f64, 0.0, 0.0)).collect();
    for (pts, nrm) in [(plane, Vector3::z()), (line, Vector3::y())] {
        let nn = vec![nrm; pts.len()];
        match reconstruct(&pts, &nn, &params) {
            Ok(r) => assert!(r.mesh.positions().iter().all(|q| q.iter().all(|x| x.is_finite()))),
            Err(e) => assert!(!e.to_string().is_empty()),
        }
    }
}
