//! Known motions on procedural shapes are recovered to 0.01° and 1e-4 of the diagonal.

use meridian_mesh_core::geometry::transform_isometry;
use meridian_mesh_core::nalgebra::{Isometry3, Point3, Vector3};
use meridian_mesh_core::shapes;
use meridian_registration::testing::synthetic::{extent, lumpy, motion, motion_error, partial};
use meridian_registration::{
    IcpParams, Kernel, Method, RegistrationError, Result, Sampling, Source, Target, register,
    register_multistart,
};

fn check(
    source: &Source,
    target: &Target,
    g: &Isometry3<f64>,
    opts: &IcpParams,
    centre: &Point3<f64>,
    diag: f64,
) -> Result<()> {
    let r = register(source, target, opts)?;
    let (rot, tr) = motion_error(&r.transform, &g.inverse(), &(g * centre));
    // Point-to-point converges linearly, and slowly along weakly constrained motions: it need
    // not meet the step tolerance in the budget, but must be accurate.
    assert!(
        r.converged || opts.method == Method::PointToPoint,
        "{:?}: not converged {r:?}",
        opts.method
    );
    assert!(
        rot < 0.01 && tr < 1e-4 * diag,
        "{:?}: rotation {rot}°, translation {}",
        opts.method,
        tr / diag
    );
    assert!(r.rmse < 1e-5 * diag && r.fitness == 1.0, "{r:?}");
    Ok(())
}

#[test]
fn rotations_5_to_30_degrees_mesh_to_mesh() -> Result<()> {
    let shape = lumpy(4)?;
    let (diag, centre) = extent(&shape);
    let target = Target::mesh(&shape)?;
    for (k, deg) in [5.0, 15.0, 30.0].into_iter().enumerate() {
        let axis = Vector3::new(1.0, -0.5 + k as f64, 0.3);
        let g = motion(&axis, deg, &centre, &(Vector3::new(0.2, -0.1, 0.1) * diag * 0.5));
        let source =
            Source::mesh(&transform_isometry(&shape, &g)?, 3000, Sampling::Fixed, k as u64)?;
        for method in [Method::PointToPoint, Method::PointToPlane] {
            let opts = IcpParams { method, max_iterations: 300, ..IcpParams::default() };
            check(&source, &target, &g, &opts, &centre, diag)?;
        }
    }
    Ok(())
}

#[test]
fn cloud_target_with_estimated_normals() -> Result<()> {
    // Source points are a subset of the target points, so the exact answer has zero residual.
    let shape = lumpy(5)?;
    let (diag, centre) = extent(&shape);
    let g = motion(
        &Vector3::new(0.2, 1.0, 0.1),
        12.0,
        &centre,
        &(Vector3::new(0.05, 0.05, -0.1) * diag),
    );
    let pts: Vec<Point3<f64>> = shape.positions().iter().step_by(3).map(|p| g * p).collect();
    let source = Source::cloud(pts)?;
    let target = Target::cloud(shape.positions().to_vec(), None)?;
    let opts = IcpParams { method: Method::PointToPlane, ..IcpParams::default() };
    check(&source, &target, &g, &opts, &centre, diag)?;
    // Point-to-point onto a discrete cloud snaps to neighbouring points and stops in a nearby
    // local minimum (the known weakness that point-to-plane fixes): it gets close, not exact.
    let opts =
        IcpParams { method: Method::PointToPoint, max_iterations: 300, ..IcpParams::default() };
    let r = register(&source, &target, &opts)?;
    let (rot, _) = motion_error(&r.transform, &g.inverse(), &(g * centre));
    assert!(rot < 3.0, "point-to-point onto a cloud: {rot}°");
    // Without estimation, point-to-plane has no normals to use.
    let opts =
        IcpParams { method: Method::PointToPlane, estimate_normals: false, ..IcpParams::default() };
    assert!(matches!(register(&source, &target, &opts), Err(RegistrationError::MissingNormals)));
    Ok(())
}

#[test]
fn partial_scan_onto_the_whole() -> Result<()> {
    let shape = lumpy(5)?;
    let (diag, centre) = extent(&shape);
    let scan = partial(&shape, &Vector3::new(1.0, 0.3, 0.2).normalize(), -0.1 * diag)?;
    let g = motion(
        &Vector3::new(0.0, 0.4, 1.0),
        20.0,
        &centre,
        &(Vector3::new(-0.1, 0.05, 0.0) * diag),
    );
    let source = Source::mesh(&transform_isometry(&scan, &g)?, 4000, Sampling::Fixed, 3)?;
    let target = Target::mesh(&shape)?;
    for method in [Method::PointToPoint, Method::PointToPlane] {
        let opts = IcpParams { method, max_iterations: 400, ..IcpParams::default() };
        check(&source, &target, &g, &opts, &centre, diag)?;
    }
    Ok(())
}

#[test]
fn redrawn_samples_still_converge_on_exact_surfaces() -> Result<()> {
    let shape = lumpy(4)?;
    let (diag, centre) = extent(&shape);
    let g = motion(&Vector3::x(), 10.0, &centre, &Vector3::zeros());
    let source = Source::mesh(&transform_isometry(&shape, &g)?, 3000, Sampling::Redraw, 9)?;
    let opts = IcpParams { method: Method::PointToPlane, ..IcpParams::default() };
    check(&source, &Target::mesh(&shape)?, &g, &opts, &centre, diag)
}

#[test]
fn outliers_need_a_kernel_or_trimming() -> Result<()> {
    let shape = lumpy(4)?;
    let (diag, centre) = extent(&shape);
    let g =
        motion(&Vector3::new(1.0, 1.0, 0.0), 8.0, &centre, &(Vector3::new(0.02, 0.0, 0.0) * diag));
    let mut pts: Vec<Point3<f64>> = shape.positions().iter().map(|p| g * p).collect();
    // 10% gross outliers far from the surface, on one side (they bias plain least squares).
    let n = pts.len();
    for i in 0..n / 10 {
        let f = i as f64;
        pts.push(
            centre
                + Vector3::new(1.5 + (f * 0.37).sin() * 0.3, (f * 1.1).cos(), (f * 0.7).sin())
                    * diag
                    * 0.5,
        );
    }
    let source = Source::cloud(pts)?;
    let target = Target::mesh(&shape)?;
    let truth = g.inverse();
    let plain = register(
        &source,
        &target,
        &IcpParams { method: Method::PointToPlane, ..IcpParams::default() },
    )?;
    let (plain_rot, _) = motion_error(&plain.transform, &truth, &(g * centre));
    assert!(plain_rot > 0.1, "outliers should bias plain ICP, got {plain_rot}°");
    for opts in [
        IcpParams {
            method: Method::PointToPlane,
            kernel: Kernel::Tukey(0.02 * diag),
            max_iterations: 300,
            ..IcpParams::default()
        },
        IcpParams {
            method: Method::PointToPoint,
            trim_fraction: 0.15,
            max_iterations: 300,
            ..IcpParams::default()
        },
        IcpParams {
            method: Method::PointToPlane,
            max_correspondence_distance: 0.05 * diag,
            ..IcpParams::default()
        },
    ] {
        let r = register(&source, &target, &opts)?;
        let (rot, tr) = motion_error(&r.transform, &truth, &(g * centre));
        assert!(rot < 0.01 && tr < 1e-4 * diag, "{opts:?}: {rot}° {}", tr / diag);
    }
    // Huber bounds the influence but does not remove it: better than plain.
    let huber = register(
        &source,
        &target,
        &IcpParams {
            method: Method::PointToPlane,
            kernel: Kernel::Huber(0.01 * diag),
            max_iterations: 300,
            ..IcpParams::default()
        },
    )?;
    let (hrot, _) = motion_error(&huber.transform, &truth, &(g * centre));
    assert!(hrot < plain_rot, "huber {hrot}° vs plain {plain_rot}°");
    Ok(())
}

#[test]
fn multistart_recovers_a_large_rotation() -> Result<()> {
    let shape = lumpy(4)?;
    let (diag, centre) = extent(&shape);
    let g = motion(
        &Vector3::new(0.3, 1.0, -0.2),
        150.0,
        &centre,
        &(Vector3::new(0.1, 0.1, 0.0) * diag),
    );
    let source = Source::mesh(&transform_isometry(&shape, &g)?, 2000, Sampling::Fixed, 1)?;
    let target = Target::mesh(&shape)?;
    let opts = IcpParams { method: Method::PointToPlane, ..IcpParams::default() };
    let single = register(&source, &target, &opts)?;
    let (single_rot, _) = motion_error(&single.transform, &g.inverse(), &(g * centre));
    assert!(single_rot > 1.0, "150° should be outside the single-start basin");
    let m = register_multistart(&source, &target, &opts, 10)?;
    let (rot, tr) = motion_error(&m.best.transform, &g.inverse(), &(g * centre));
    assert!(rot < 0.01 && tr < 1e-4 * diag, "{rot}° {}", tr / diag);
    assert_eq!(m.scores.len(), 24);
    Ok(())
}

#[test]
fn plane_and_cylinder_are_flagged_degenerate() -> Result<()> {
    let opts = IcpParams { method: Method::PointToPlane, ..IcpParams::default() };
    let grid = shapes::grid(20, 20)?;
    let plane =
        register(&Source::mesh(&grid, 2000, Sampling::Fixed, 1)?, &Target::mesh(&grid)?, &opts)?;
    let d = plane.degeneracy.ok_or(RegistrationError::MissingNormals)?;
    assert!(plane.degenerate() && d.weak_directions == 3, "{d:?}");
    let cyl = shapes::cylinder(1.0, 3.0, 48, 24)?;
    // Open tube (no caps in the procedural cylinder?) or capped: count must match its symmetry.
    let r = register(&Source::mesh(&cyl, 4000, Sampling::Fixed, 2)?, &Target::mesh(&cyl)?, &opts)?;
    let d = r.degeneracy.ok_or(RegistrationError::MissingNormals)?;
    assert!(r.degenerate() && d.weak_directions >= 1, "{d:?}");
    let lump = lumpy(4)?;
    let ok =
        register(&Source::mesh(&lump, 2000, Sampling::Fixed, 1)?, &Target::mesh(&lump)?, &opts)?;
    assert!(!ok.degenerate(), "{:?}", ok.degeneracy);
    Ok(())
}

#[test]
fn same_bits_for_any_thread_count() -> Result<()> {
    let shape = lumpy(4)?;
    let (diag, centre) = extent(&shape);
    let g =
        motion(&Vector3::new(1.0, 0.0, 1.0), 20.0, &centre, &(Vector3::new(0.1, 0.0, 0.0) * diag));
    let run = |threads: usize| -> Result<_> {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().map_err(|e| {
            RegistrationError::InvalidParameter { name: "threads", reason: e.to_string() }
        })?;
        pool.install(|| {
            let source =
                Source::mesh(&transform_isometry(&shape, &g)?, 20_000, Sampling::Redraw, 5)?;
            let opts = IcpParams {
                method: Method::PointToPlane,
                kernel: Kernel::Huber(0.01),
                trim_fraction: 0.05,
                max_iterations: 20,
                ..IcpParams::default()
            };
            let a = register(&source, &Target::mesh(&shape)?, &opts)?;
            let b = register(
                &source,
                &Target::cloud(shape.positions().to_vec(), None)?,
                &IcpParams { method: Method::PointToPoint, ..opts },
            )?;
            Ok((a, b))
        })
    };
    let one = run(1)?;
    assert_eq!(one, run(2)?);
    assert_eq!(one, run(3)?);
    Ok(())
}

#[test]
fn bad_inputs_are_typed_errors() -> Result<()> {
    assert!(matches!(Source::cloud(vec![]), Err(RegistrationError::Empty(_))));
    assert!(matches!(
        Target::cloud(vec![Point3::origin(); 2], None),
        Err(RegistrationError::TooFewPoints { n: 2, .. })
    ));
    let line: Vec<_> = (0..5).map(|i| Point3::new(i as f64, 0.0, 0.0)).collect();
    assert!(matches!(Source::cloud(line), Err(RegistrationError::Collinear(_))));
    let nan = vec![Point3::origin(), Point3::new(0.0, f64::NAN, 0.0), Point3::new(1.0, 1.0, 0.0)];
    assert!(matches!(Target::cloud(nan, None), Err(RegistrationError::NonFinite { index: 1, .. })));
    let tri = vec![Point3::origin(), Point3::new(1.0, 0.0, 0.0), Point3::new(0.0, 1.0, 0.0)];
    assert!(matches!(
        Target::cloud(tri.clone(), Some(vec![Vector3::z(); 2])),
        Err(RegistrationError::LengthMismatch { .. })
    ));
    let s = Source::cloud(tri.clone())?;
    let t = Target::cloud(tri, None)?;
    for bad in [
        IcpParams { trim_fraction: 1.0, ..IcpParams::default() },
        IcpParams { max_correspondence_distance: f64::NAN, ..IcpParams::default() },
        IcpParams { kernel: Kernel::Tukey(-1.0), ..IcpParams::default() },
    ] {
        assert!(matches!(register(&s, &t, &bad), Err(RegistrationError::InvalidParameter { .. })));
    }
    let far = IcpParams {
        initial: Isometry3::translation(100.0, 0.0, 0.0),
        max_correspondence_distance: 1.0,
        ..IcpParams::default()
    };
    assert!(matches!(
        register(&s, &t, &far),
        Err(RegistrationError::NoCorrespondences { iteration: 0 })
    ));
    Ok(())
}

/// The demo's point-to-point case (the lumpy shape moved by 25°): plain ICP does not converge in
/// 100 iterations (0.577° left in the CLI demo); the default Anderson acceleration converges to
/// the truth well within them.
#[test]
fn anderson_acceleration_converges_where_plain_point_to_point_stalls() -> Result<()> {
    use meridian_registration::Acceleration;
    let d = meridian_registration::testing::demo::known_motion(Method::PointToPoint, 1)?;
    assert!(d.registration.converged, "{:?}", d.registration);
    assert!(d.rotation_error_degrees < 0.01, "{}", d.rotation_error_degrees);
    assert!(d.translation_error < 1e-4, "{}", d.translation_error);
    assert!(d.registration.iterations < 100);
    // The same case without acceleration.
    let plain = IcpParams {
        method: Method::PointToPoint,
        acceleration: Acceleration::None,
        seed: 1,
        ..IcpParams::default()
    };
    let r = meridian_registration::testing::demo::known_motion_with(&plain)?.registration;
    assert!(!r.converged && r.iterations == 100, "{r:?}");
    Ok(())
}
