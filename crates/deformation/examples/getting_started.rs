//! Read a mesh, bend it with two handles by ARAP, write it:
//! `cargo run --release -p meridian-deformation --example getting_started [IN] [OUT]`.
//!
//! Without arguments the mesh is the built-in bar (`demo::bar`) and the output `bar-bent.obj` in the system's temporary folder.
//! The handles are the vertices within 5% of each end along z: the low end stays, the high end
//! turns 90° (`demo::bend_handles`).
#![allow(clippy::print_stdout)]

use meridian_deformation::demo::{bar, bend_handles};
use meridian_deformation::{ArapParams, ArapSolver};
use meridian_mesh_core::io;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let mesh = match args.next() {
        Some(path) => io::read(path)?,
        None => bar()?,
    };
    let out = args.next().map_or_else(|| std::env::temp_dir().join("bar-bent.obj"), Into::into);
    let (handles, targets) = bend_handles(&mesh);
    // Factor once for these handles; each new pose would be another `deform`.
    let solver = ArapSolver::new(&mesh, &handles, &ArapParams::default())?;
    let result = solver.deform(&targets)?;
    println!(
        "{} vertices, {} handles: {} ARAP iterations, energy {:.4e} -> {:.4e}",
        mesh.n_vertices(),
        handles.len(),
        result.iterations(),
        result.energies[0],
        result.energy()
    );
    io::write(&out, &mesh.with_positions(result.positions)?)?;
    println!("wrote {}", out.display());
    Ok(())
}
