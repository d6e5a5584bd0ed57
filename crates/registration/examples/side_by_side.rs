//! Times our ICP on the point sets written by `scripts/peers_icp.py` (SRC.npy, TGT.npy: 100k
//! points each), with Open3D's settings: 30 iterations at most, maximum correspondence distance
//! 5% of the diagonal, target normals from 12 neighbours (estimated outside the timing, as in
//! the script). Prints seconds (best of 3) and final RMSE per method.
//!
//! `cargo run --release -p meridian-registration --example side_by_side -- SRC.npy TGT.npy`
#![allow(clippy::print_stdout)]

use std::time::Instant;

use meridian_mesh_core::io::points::read_points;
use meridian_mesh_core::point_cloud::{NormalParams, estimate_normals_with_tree};
use meridian_mesh_core::spatial::KdTree;
use meridian_registration::{IcpOptions, Method, Source, Target, register};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let (src, tgt) =
        (read_points(&args[1])?.positions().to_vec(), read_points(&args[2])?.positions().to_vec());
    let normals = estimate_normals_with_tree(&tgt, &KdTree::new(&tgt)?, &NormalParams::default())?;
    let source = Source::cloud(src)?;
    let diag = Target::cloud(tgt.clone(), None)?.diagonal();
    for method in [Method::PointToPoint, Method::PointToPlane] {
        let opts = IcpOptions {
            method,
            max_iterations: 30,
            max_correspondence_distance: 0.05 * diag,
            ..IcpOptions::default()
        };
        let mut best = f64::INFINITY;
        let mut last = None;
        for _ in 0..3 {
            let t0 = Instant::now();
            let target = Target::cloud(tgt.clone(), Some(normals.clone()))?;
            let r = register(&source, &target, &opts)?;
            best = best.min(t0.elapsed().as_secs_f64());
            last = Some(r);
        }
        if let Some(r) = last {
            println!(
                "{method:?}: {best:.3} s, rmse {:.6e}, fitness {:.4}, iterations {}, converged {}",
                r.rmse, r.fitness, r.iterations, r.converged
            );
        }
    }
    Ok(())
}
