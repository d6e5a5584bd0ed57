//! Getting started with `meridian-inside-outside`: is a point inside a closed surface? The
//! exact generalized winding number and the fast one (Barill et al. 2018) on a grid of queries
//! over a mesh's box, with how often they agree and how long each took.
//!
//! `cargo run -p meridian-inside-outside --example inside_outside_getting_started -- [MESH]`:
//! MESH is any closed mesh file (default: a built-in torus).
#![allow(clippy::print_stdout)]

use std::time::Instant;

use meridian_inside_outside::{FastParams, FastWindingNumber, InsideOutside, WindingNumber};
use meridian_mesh_core::geometry::bounding_box;
use meridian_mesh_core::nalgebra::Point3;
use meridian_mesh_core::{io, shapes};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mesh = match std::env::args().nth(1) {
        Some(path) => io::read(&path)?,
        None => shapes::torus(1.0, 0.35, 64, 32)?,
    };
    // 32³ queries over the mesh's box grown by 10%.
    let b = bounding_box(&mesh);
    let (lo, size) = (b.min - 0.05 * (b.max - b.min), 1.1 * (b.max - b.min));
    let n = 32;
    let at = |i: usize| (i as f64 + 0.5) / n as f64;
    let queries: Vec<Point3<f64>> = (0..n * n * n)
        .map(|k| {
            let (i, j, l) = (k % n, (k / n) % n, k / (n * n));
            Point3::new(lo.x + size.x * at(i), lo.y + size.y * at(j), lo.z + size.z * at(l))
        })
        .collect();

    let t = Instant::now();
    let exact = WindingNumber::new(&mesh)?.values(&queries)?;
    let t_exact = t.elapsed();
    let t = Instant::now();
    let fast = FastWindingNumber::new(&mesh, &FastParams::default())?.values(&queries)?;
    let t_fast = t.elapsed();

    // A point is inside where the winding number exceeds 1/2.
    let inside = exact.iter().filter(|&&w| w > 0.5).count();
    let agree = exact.iter().zip(&fast).filter(|(e, f)| (**e > 0.5) == (**f > 0.5)).count();
    let worst = exact.iter().zip(&fast).map(|(e, f)| (e - f).abs()).fold(0.0, f64::max);
    println!("{} faces, {} queries: {inside} inside", mesh.n_faces(), queries.len());
    println!("exact winding number: {:.1} ms", t_exact.as_secs_f64() * 1e3);
    println!(
        "fast winding number:  {:.1} ms, same answer at {agree} of {} queries (largest difference {worst:.1e})",
        t_fast.as_secs_f64() * 1e3,
        queries.len()
    );
    Ok(())
}
