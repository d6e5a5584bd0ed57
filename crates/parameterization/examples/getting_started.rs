//! Getting started with `meridian-parameterization`: flatten a disk-like mesh with LSCM and with
//! a harmonic map, print their distortion, write the UVs.
//!
//! `cargo run -p meridian-parameterization --example getting_started -- [MESH]`: MESH must have a
//! boundary (default: a built-in disk bent into a dome). Writes `u v` per vertex to `uv.txt` in
//! the system's temporary folder.
#![allow(clippy::print_stdout)]

use std::io::Write;

use meridian_mesh_core::nalgebra::Point3;
use meridian_mesh_core::{TriMesh, io, shapes};
use meridian_parameterization::{Method, parameterize, summarize};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mesh = match std::env::args().nth(1) {
        Some(path) => io::read(&path)?,
        None => {
            // A flat disk lifted into a dome, so the maps have something to flatten.
            let disk = shapes::disk(1.0, 8, 32)?;
            let lifted: Vec<Point3<f64>> = disk
                .positions()
                .iter()
                .map(|p| Point3::new(p.x, p.y, 0.5 * (1.0 - p.x * p.x - p.y * p.y)))
                .collect();
            TriMesh::new(lifted, disk.faces().to_vec())?
        }
    };
    for method in [Method::Harmonic, Method::Lscm] {
        let uv = parameterize(&mesh, method, None)?;
        println!("{method:?}: {}", summarize(&mesh, &uv)?);
        if method == Method::Lscm {
            let out = std::env::temp_dir().join("uv.txt");
            let mut w = std::io::BufWriter::new(std::fs::File::create(&out)?);
            for [u, v] in &uv {
                writeln!(w, "{u} {v}")?;
            }
            println!("wrote {}", out.display());
        }
    }
    Ok(())
}
