//! The full experiment on the dev meshes `torus.obj` and `cup.obj` (from `$MERIDIAN_DATA`, else
//! `../shared/meshes`): training data, one network for both shapes, reconstruction with Chamfer
//! distance and genus, the straight interpolation's genus table, and a genus-keeping path.
//!
//! `cargo run --release -p meridian-neural-sdf --example torus_cup -- [EPOCHS] [BATCH] [OUT_DIR]`
#![allow(clippy::print_stdout)]

use std::path::PathBuf;
use std::time::Instant;

use meridian_mesh_core::io;
use meridian_neural_sdf::data::{self, DataParams};
use meridian_neural_sdf::extract::{Extraction, chamfer, extract};
use meridian_neural_sdf::interpolate::{MeshTopology, interpolate};
use meridian_neural_sdf::model::Model;
use meridian_neural_sdf::network::Architecture;
use meridian_neural_sdf::path::{PathParams, keep_genus_path};
use meridian_neural_sdf::train::{TrainParams, train};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let epochs: usize = args.get(1).map_or(Ok(300), |s| s.parse())?;
    let batch: usize = args.get(2).map_or(Ok(16384), |s| s.parse())?;
    let out = PathBuf::from(args.get(3).map_or("target/neural-sdf-torus-cup", String::as_str));
    let dir = std::env::var_os("MERIDIAN_DATA").map_or_else(
        || PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/meshes"),
        PathBuf::from,
    );
    let names = ["torus".to_string(), "cup".to_string()];
    let meshes = [io::read(dir.join("torus.obj"))?, io::read(dir.join("cup.obj"))?];
    let t = Instant::now();
    let dp = DataParams::default();
    let data = data::build(&meshes, &names, &dp, 50_000_000)?;
    println!("data: {} samples in {:.1} s", data.len(), t.elapsed().as_secs_f64());
    for s in &data.shapes {
        println!(
            "  {}: {} surface samples, {} in all, sign {:?}",
            s.name, s.surface_samples, s.samples, s.sign
        );
    }
    data.save(&out.join("data"))?;
    let tp = TrainParams { epochs, batch_size: batch, ..TrainParams::default() };
    let mut model = Model::new(&Architecture::default(), data.shapes.clone(), &tp, &dp)?;
    let t = Instant::now();
    let mut times = Vec::new();
    let losses = train(&mut model, &data, &tp, |r| {
        times.push(r.seconds);
        if r.epoch % 10 == 0 || r.epoch + 1 == epochs {
            println!("epoch {:>5}  loss {:.6}  {:.2} s", r.epoch, r.loss, r.seconds);
        }
    })?;
    times.sort_by(f64::total_cmp);
    println!(
        "trained {epochs} epochs in {:.1} s, median epoch {:.3} s, final loss {:.6}",
        t.elapsed().as_secs_f64(),
        times[times.len() / 2],
        losses.last().copied().unwrap_or(f64::NAN)
    );
    model.settings.losses = losses;
    model.save(&out.join("model.safetensors"))?;
    let ex = Extraction::default();
    for (i, (mesh, info)) in meshes.iter().zip(&data.shapes).enumerate() {
        let t = Instant::now();
        let rec = extract(&model, model.latent(i)?, &ex)?;
        let secs = t.elapsed().as_secs_f64();
        let gt = info.normalisation.apply(mesh)?;
        let c = chamfer(&rec, &gt, 30_000, 7)?;
        let diag2 = meridian_mesh_core::geometry::bounding_box(&gt).diagonal().powi(2);
        let topo = MeshTopology::of(&rec);
        println!(
            "{}: 128³ extraction {secs:.2} s, Chamfer {c:.3e} = {:.3e} of the squared bbox diagonal, chi {}, genus {:?}, components {}",
            info.name,
            c / diag2,
            topo.chi,
            topo.genus,
            topo.components
        );
        io::write(out.join(format!("{}_rec.obj", info.name)), &rec)?;
    }
    let t = Instant::now();
    let it = interpolate(
        &model,
        model.latent(0)?,
        model.latent(1)?,
        11,
        &Extraction { resolution: 64, ..ex },
    )?;
    println!(
        "straight interpolation torus -> cup (64³, {:.1} s):\n{}",
        t.elapsed().as_secs_f64(),
        it.table()
    );
    let t = Instant::now();
    match keep_genus_path(&model, model.latent(0)?, model.latent(1)?, &PathParams::default()) {
        Ok(p) => println!(
            "genus-keeping path ({:.1} s, {} extractions): found {}, length {:.4} (straight {:.4}), {} waypoints{}\n{}",
            t.elapsed().as_secs_f64(),
            p.extractions,
            p.found,
            p.length,
            p.straight_length,
            p.waypoints.len(),
            p.reason.as_deref().map(|r| format!(", {r}")).unwrap_or_default(),
            p.table()
        ),
        Err(e) => println!("genus-keeping path: {e}"),
    }
    Ok(())
}
