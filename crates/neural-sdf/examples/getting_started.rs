//! Getting started: train a small auto-decoder on a sphere and a torus, extract both shapes, and
//! print the genus along the straight interpolation between their codes.
//!
//! `cargo run --release -p meridian-neural-sdf --example getting_started`
#![allow(clippy::print_stdout)]

use meridian_mesh_core::shapes;
use meridian_neural_sdf::data::{self, DataParams};
use meridian_neural_sdf::extract::{Extraction, extract};
use meridian_neural_sdf::interpolate::{MeshTopology, interpolate};
use meridian_neural_sdf::model::Model;
use meridian_neural_sdf::network::Architecture;
use meridian_neural_sdf::train::{TrainParams, train};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let meshes = [shapes::icosphere(3)?, shapes::torus(1.0, 0.35, 48, 24)?];
    let names = ["sphere".to_string(), "torus".to_string()];
    let dp = DataParams { radius: 0.05, ..DataParams::default() };
    let data = data::build(&meshes, &names, &dp, 10_000_000)?;
    let arch = Architecture {
        latent_dim: 8,
        hidden: 64,
        layers: 6,
        skip: Some(3),
        ..Architecture::default()
    };
    let tp = TrainParams { epochs: 100, batch_size: 8192, ..TrainParams::default() };
    let mut model = Model::new(&arch, data.shapes.clone(), &tp, &dp)?;
    let losses = train(&mut model, &data, &tp, |r| {
        if r.epoch % 20 == 0 {
            println!("epoch {:>4}: loss {:.5}", r.epoch, r.loss);
        }
    })?;
    println!("final loss {:.5}", losses[losses.len() - 1]);
    let ex = Extraction { resolution: 64, ..Extraction::default() };
    for i in 0..model.n_shapes() {
        let t = MeshTopology::of(&extract(&model, model.latent(i)?, &ex)?);
        println!("{}: genus {:?}, {} components", model.shapes[i].name, t.genus, t.components);
    }
    let it = interpolate(&model, model.latent(0)?, model.latent(1)?, 9, &ex)?;
    println!("{}", it.table());
    Ok(())
}
