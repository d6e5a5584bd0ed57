//! Read a mesh, bend it with two handles by ARAP, write it:
//! `cargo run --release -p meridian-deformation --example deformation_getting_started [IN] [OUT]`.
//!
//! Without arguments the mesh is a tube along z (radius 0.15, length 2) and the output
//! `bar-bent.obj` in the system's temporary folder. The handles are the vertices within 5% of
//! each end along z: the low end stays, the high end turns 90° about y and moves so that the
//! bar bends into a quarter circle.
#![allow(clippy::print_stdout)]

use meridian_deformation::{ArapParams, ArapSolver};
use meridian_mesh_core::nalgebra::{Point3, Rotation3, Vector3};
use meridian_mesh_core::{TriMesh, io, shapes};

/// The handle vertices (both ends) and their targets.
fn bend_handles(mesh: &TriMesh) -> (Vec<u32>, Vec<Point3<f64>>) {
    let p = mesh.positions();
    let zmax = p.iter().map(|q| q.z).fold(f64::MIN, f64::max);
    let zmin = p.iter().map(|q| q.z).fold(f64::MAX, f64::min);
    let h = zmax - zmin;
    let handles: Vec<u32> = (0..p.len() as u32)
        .filter(|&v| {
            let z = p[v as usize].z;
            // The slack keeps the ring at exactly 5% in, whatever its rounding.
            z >= zmax - (0.05 + 1e-9) * h || z <= zmin + (0.05 + 1e-9) * h
        })
        .collect();
    // A quarter circle of radius 2h/π ends 2h/π sideways and h(1 − 2/π) lower.
    let turn = Rotation3::from_axis_angle(&Vector3::y_axis(), std::f64::consts::FRAC_PI_2);
    let pivot = Vector3::new(0.0, 0.0, zmax);
    let radius = 2.0 * h / std::f64::consts::PI;
    let shift = Vector3::new(radius, 0.0, -(h - radius));
    let targets = handles
        .iter()
        .map(|&v| {
            let q = p[v as usize];
            if q.z > zmin + 0.5 * h {
                Point3::from(turn * (q.coords - pivot) + pivot + shift)
            } else {
                q
            }
        })
        .collect();
    (handles, targets)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let mesh = match args.next() {
        Some(path) => io::read(path)?,
        None => shapes::cylinder(0.15, 2.0, 16, 40)?,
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
