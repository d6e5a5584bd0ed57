//! Getting started with `meridian-registration`: move a mesh by a known rigid motion, then
//! find the motion back with point-to-plane ICP and compare.
//!
//! `cargo run -p meridian-registration --example registration_getting_started -- [MESH]`: MESH
//! is any mesh file (default: a built-in ellipsoid, which has no rotational symmetry to slide
//! along).
#![allow(clippy::print_stdout)]

use meridian_mesh_core::geometry::transform_isometry;
use meridian_mesh_core::nalgebra::{Isometry3, Point3, Vector3};
use meridian_mesh_core::{io, shapes};
use meridian_registration::{IcpParams, Method, Sampling, Source, Target, register};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let target_mesh = match std::env::args().nth(1) {
        Some(path) => io::read(&path)?,
        None => {
            let sphere = shapes::icosphere(4)?;
            let squashed =
                sphere.positions().iter().map(|p| Point3::new(p.x, 0.7 * p.y, 0.5 * p.z));
            sphere.with_positions(squashed.collect())?
        }
    };
    // The scan: the mesh turned 15° about z and shifted by 2% of its size.
    let size = meridian_mesh_core::geometry::bounding_box(&target_mesh).diagonal();
    let motion =
        Isometry3::new(Vector3::new(0.02 * size, 0.0, 0.0), Vector3::z() * 15f64.to_radians());
    let scan = transform_isometry(&target_mesh, &motion)?;

    // 5,000 area-weighted samples of the scan onto the mesh's triangles.
    let source = Source::mesh(&scan, 5000, Sampling::Fixed, 7)?;
    let target = Target::mesh(&target_mesh)?;
    let params = IcpParams { method: Method::PointToPlane, ..IcpParams::default() };
    let r = register(&source, &target, &params)?;

    // The found transform should undo the motion.
    let rotation_error = r.transform.rotation.angle_to(&motion.inverse().rotation).to_degrees();
    let translation_error =
        (r.transform.translation.vector - motion.inverse().translation.vector).norm();
    println!(
        "converged: {} after {} iterations, RMSE {:.2e}, fitness {:.3}",
        r.converged, r.iterations, r.rmse, r.fitness
    );
    println!(
        "motion recovered to {rotation_error:.1e} degrees and {translation_error:.1e} (mesh size {size:.3})"
    );
    Ok(())
}
