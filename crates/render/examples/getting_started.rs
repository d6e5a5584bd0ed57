//! Render a mesh to a PNG, coloured by height with isolines:
//! `cargo run --release -p meridian-render --example render_getting_started [MESH] [OUT.png]`.
//!
//! Without arguments the mesh is a procedural torus and the picture `torus.png` in the system's
//! temporary folder.
#![allow(clippy::print_stdout)]

use meridian_mesh_core::{io, shapes};
use meridian_render::{Paint, RenderParams, render};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let mesh = match args.next() {
        Some(path) => io::read(path)?,
        None => shapes::torus(1.0, 0.4, 96, 48)?,
    };
    let out = args.next().map_or_else(|| std::env::temp_dir().join("torus.png"), Into::into);
    // Any per-vertex values work: here the height above the mesh's lowest point.
    let heights: Vec<f64> = mesh.positions().iter().map(|p| p.y).collect();
    let params = RenderParams { width: 800, height: 600, ..Default::default() };
    let r = render(&mesh, Paint::Scalar { values: &heights, isolines: 10 }, &params)?;
    r.image.write_png(&out)?;
    let s = &r.summary;
    println!(
        "{} faces; colour map {} over {:?}; {:.0}% of the frame covered; wrote {}",
        mesh.n_faces(),
        s.colormap.map_or("none", |m| m.name()),
        s.range,
        100.0 * s.covered_samples as f64 / s.samples as f64,
        out.display()
    );
    Ok(())
}
