//! Writes the inputs of the PyTorch reference (`xtask/py/refs_neural_sdf.py`): training samples
//! of a procedural sphere and torus and the initial model (the original architecture), to
//! `testdata/reference/neural-sdf/` or the folder given.
//!
//! `cargo run -p meridian-neural-sdf --example reference_inputs [-- DIR]`, then
//! `target/peers-venv/bin/python xtask/py/refs_neural_sdf.py DIR`.
#![allow(clippy::print_stdout)]

use std::path::PathBuf;

use meridian_mesh_core::shapes;
use meridian_neural_sdf::data::{self, DataParams};
use meridian_neural_sdf::model::Model;
use meridian_neural_sdf::network::Architecture;
use meridian_neural_sdf::train::TrainParams;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::env::args().nth(1).map_or_else(
        || PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../testdata/reference/neural-sdf"),
        PathBuf::from,
    );
    let meshes = [shapes::icosphere(2)?, shapes::torus(1.0, 0.4, 24, 12)?];
    let names = ["sphere".to_string(), "torus".to_string()];
    let dp = DataParams { radius: 0.15, seed: 3, ..DataParams::default() };
    let data = data::build(&meshes, &names, &dp, 1 << 20)?;
    data.save(&dir)?;
    let tp = TrainParams {
        epochs: 10,
        batch_size: 1024,
        reshuffle: false,
        seed: 11,
        ..TrainParams::default()
    };
    let model = Model::new(&Architecture::default(), data.shapes.clone(), &tp, &dp)?;
    model.save(&dir.join("init.safetensors"))?;
    println!("{} samples and the initial model written to {}", data.len(), dir.display());
    Ok(())
}
