//! Measures the pipeline on a dev mesh: uniform samples with the true outward normals (the
//! sampled faces'), PCA normals oriented by the MST (agreement with the truth), screened
//! Poisson at a depth (topology, Chamfer distance in DeepSDF's definition on 30,000 samples
//! each way, Hausdorff distance), and the time of each stage.
//!
//! `cargo run --release -p meridian-reconstruction --example dev_mesh -- MESH [POINTS] [DEPTH]`

#![allow(clippy::print_stdout)]

use std::time::Instant;

use meridian_mesh_core::PointCloud;
use meridian_mesh_core::geometry::face_normals;
use meridian_mesh_core::point_cloud::{Neighbourhood, NormalParams, estimate_normals};
use meridian_mesh_core::sampling::sample_uniform;
use meridian_mesh_core::spatial::MeshBvh;
use meridian_mesh_core::{TriMesh, io};
use meridian_reconstruction::{OrientParams, PoissonParams, orient_mst, reconstruct};

/// Mean squared and largest nearest distance from samples of `a` to `b`.
fn one_way(a: &TriMesh, b: &MeshBvh, n: usize) -> Result<(f64, f64), Box<dyn std::error::Error>> {
    let pts: Vec<_> = sample_uniform(a, n, 11)?.into_iter().map(|s| s.point).collect();
    let d: Vec<f64> = b
        .closest_points(&pts, None)?
        .iter()
        .map(|c| c.map_or(f64::INFINITY, |c| c.distance_squared))
        .collect();
    Ok((d.iter().sum::<f64>() / n as f64, d.iter().copied().fold(0.0, f64::max).sqrt()))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let path = args.get(1).ok_or("usage: dev_mesh MESH [POINTS] [DEPTH]")?;
    let n: usize = args.get(2).map_or(Ok(100_000), |s| s.parse())?;
    let depth: u32 = args.get(3).map_or(Ok(8), |s| s.parse())?;
    let mesh = io::read(path)?;
    let fnorm = face_normals(&mesh);
    let samples = sample_uniform(&mesh, n, 7)?;
    let points: Vec<_> = samples.iter().map(|s| s.point).collect();
    let truth: Vec<_> = samples.iter().map(|s| fnorm[s.face as usize]).collect();
    let cloud = PointCloud::new(points.clone())?;
    let t = Instant::now();
    let params =
        NormalParams { neighbourhood: Neighbourhood::Nearest(10), ..NormalParams::default() };
    let pca = estimate_normals(&cloud, &params)?;
    let t_pca = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let o = orient_mst(&points, &pca, &OrientParams::default())?;
    let t_orient = t.elapsed().as_secs_f64();
    let agree = o.normals.iter().zip(&truth).filter(|(a, b)| a.dot(b) > 0.0).count();
    println!(
        "{path}: {n} points; PCA normals {t_pca:.2} s; MST orientation {t_orient:.2} s, agreement {:.3}% ({} parts, weakest confidence {:.3})",
        100.0 * agree as f64 / n as f64,
        o.components.len(),
        o.components.iter().map(|c| c.confidence).fold(f64::INFINITY, f64::min)
    );
    let t = Instant::now();
    let rec = reconstruct(&points, &truth, &PoissonParams { depth, ..Default::default() })?;
    let t_rec = t.elapsed().as_secs_f64();
    let topo = rec.mesh.topology();
    let (ab, hab) = one_way(&rec.mesh, &MeshBvh::new(&mesh), 30_000)?;
    let (ba, hba) = one_way(&mesh, &MeshBvh::new(&rec.mesh), 30_000)?;
    println!(
        "depth {depth} with true normals: {:.2} s, memory estimate {} MB, {} faces, closed {}, edge-manifold {}, genus {:?}; Chamfer {:.3e}, Hausdorff {:.3e} (diagonal {:.3})",
        t_rec,
        rec.memory_estimate >> 20,
        rec.mesh.n_faces(),
        topo.is_closed(),
        topo.is_edge_manifold(),
        topo.genus(),
        ab + ba,
        hab.max(hba),
        meridian_mesh_core::geometry::bounding_box(&mesh).diagonal()
    );
    Ok(())
}
