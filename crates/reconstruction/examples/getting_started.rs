//! Sample a torus, drop its connectivity, scramble the normals' signs, orient them again and
//! reconstruct a watertight surface; print its topology and its distance to the original.
//!
//! `cargo run -p meridian-reconstruction --example getting_started --release`

#![allow(clippy::print_stdout)]

use meridian_mesh_core::nalgebra::{Point3, Vector3};
use meridian_mesh_core::shapes::torus;
use meridian_reconstruction::{OrientParams, PoissonParams, orient_mst, reconstruct};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let (big, small) = (1.0, 0.35);
    let shape = torus(big, small, 256, 128)?;
    // The shape's vertices with their analytic normals, every third sign flipped.
    let points: Vec<Point3<f64>> = shape.positions().to_vec();
    let normals: Vec<Vector3<f64>> = points
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let ring = Vector3::new(p.x, p.y, 0.0).normalize() * big;
            let n = (p.coords - ring).normalize();
            if i % 3 == 0 { -n } else { n }
        })
        .collect();
    let oriented = orient_mst(&points, &normals, &OrientParams::default())?;
    println!(
        "orientation: {} normals flipped, {} part(s), confidence {:.3}",
        oriented.flipped,
        oriented.components.len(),
        oriented.components.first().map_or(0.0, |c| c.confidence)
    );
    let t = std::time::Instant::now();
    let rec =
        reconstruct(&points, &oriented.normals, &PoissonParams { depth: 7, ..Default::default() })?;
    let topo = rec.mesh.topology();
    let worst = rec
        .mesh
        .positions()
        .iter()
        .map(|p| {
            let ring = Vector3::new(p.x, p.y, 0.0).normalize() * big;
            ((p.coords - ring).norm() - small).abs()
        })
        .fold(0.0, f64::max);
    println!(
        "reconstruction: {} vertices, {} faces, closed {}, manifold {}, genus {:?}, max distance {:.4} ({:.2} s)",
        rec.mesh.n_vertices(),
        rec.mesh.n_faces(),
        topo.is_closed(),
        topo.is_edge_manifold(),
        topo.genus(),
        worst,
        t.elapsed().as_secs_f64()
    );
    for s in &rec.stats {
        println!(
            "  depth {}: {} unknowns, {} ghosts, {} CG iterations, residual {:.1e}",
            s.depth, s.unknowns, s.ghosts, s.iterations, s.residual
        );
    }
    Ok(())
}
