//! Getting started with `meridian-mesh-core`: read a mesh, look at its topology and geometry,
//! write it in another format.
//!
//! `cargo run -p meridian-mesh-core --example getting_started -- [MESH] [OUT]`: MESH is any OBJ,
//! PLY, OFF, STL or glTF/GLB file (default: a built-in icosphere); OUT (default: `mesh.ply` in
//! the system's temporary folder) takes the format of its extension.
#![allow(clippy::print_stdout)]

use meridian_mesh_core::{geometry, io, shapes};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let mesh = match args.next() {
        Some(path) => io::read(&path)?,
        None => shapes::icosphere(3)?,
    };
    let topology = mesh.topology();
    println!("{} vertices, {} faces", mesh.n_vertices(), mesh.n_faces());
    println!(
        "closed: {}, manifold: {}, components: {}, genus: {:?}, boundary loops: {}",
        topology.is_closed(),
        topology.is_manifold(),
        topology.components().len(),
        topology.genus(),
        topology.boundary_loops().len(),
    );
    println!(
        "area {:.6}, signed volume {:.6}",
        geometry::total_area(&mesh),
        geometry::signed_volume(&mesh)
    );
    let out = args.next().map_or_else(|| std::env::temp_dir().join("mesh.ply"), Into::into);
    io::write(&out, &mesh)?;
    println!("wrote {}", out.display());
    Ok(())
}
