//! Getting started with `meridian-remeshing`: decimate a mesh with quadric-error collapses,
//! keep its UV seams, store the collapse sequence as a progressive mesh and read a level back.
//!
//! `cargo run -p meridian-remeshing --example remeshing_getting_started -- [MESH] [FACES]`:
//! MESH is any mesh file (default: a built-in textured torus), FACES the target (default: a
//! quarter of the input's faces). The progressive mesh goes to the system's temporary folder.
#![allow(clippy::print_stdout)]

use meridian_mesh_core::{io, shapes};
use meridian_remeshing::{DecimateParams, ProgressiveMesh, progressive};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let mesh = match args.next() {
        Some(path) => io::read_seamed(&path)?.0,
        None => shapes::textured_torus(1.0, 0.4, 48, 24)?,
    };
    let n = mesh.mesh().n_faces();
    let target = match args.next() {
        Some(f) => f.parse()?,
        None => n / 4,
    };

    // Decimate, recording the collapses as vertex splits.
    let params = DecimateParams::to_faces(target);
    let (pm, out) = ProgressiveMesh::build_seamed(&mesh, &params)?;
    let q =
        out.quality.ok_or("the decimation measured nothing (DecimateParams::measure is off)")?;
    println!("{n} faces -> {} ({} collapses)", q.faces_after, out.report.collapses);
    println!(
        "Hausdorff {:.2e}, mean distance {:.2e}, min angle {:.1}° (input {:.1}°)",
        q.hausdorff, q.mean_distance, q.min_angle, q.min_angle_before
    );
    println!("UV seam edges: {} -> {}", mesh.uv_seam_edges().len(), out.mesh.uv_seam_edges().len());

    // One file holds every level from the decimated mesh back to the input.
    let path = std::env::temp_dir().join("remeshing_getting_started.pm");
    progressive::write(&path, &pm)?;
    let pm = progressive::read(&path)?;
    let half = pm.mesh_at((pm.n_base_faces() + pm.n_full_faces()) / 2)?;
    println!(
        "{}: levels from {} to {} faces; the middle one has {} faces",
        path.display(),
        pm.n_base_faces(),
        pm.n_full_faces(),
        half.n_faces()
    );
    assert_eq!(pm.mesh_at(pm.n_full_faces())?.n_faces(), n);
    Ok(())
}
