//! Our side of the neural-sdf benchmark cases (listed in [`super::cases::CASES`]): the issue's
//! grid evaluation, the original 8 × 124 network on 128³ points for one code.
//!
//! The network is trained in the untimed setup, on the demo's built-in torus and cup-like solid
//! (no dev mesh needed) for [`EPOCHS`] epochs: enough for a surface whose narrow band is that of
//! a trained model (the coarse-to-fine case's cost depends on it; the dense case's does not).
//! Timed: the values at every grid point, the dense case evaluating all of them, the default one
//! coarse to fine ([`meridian_neural_sdf::extract`]); marching cubes has its own case.

use std::path::Path;

use anyhow::Result;
use meridian_mesh_core::shapes;
use meridian_neural_sdf::data::{self, DataParams};
use meridian_neural_sdf::extract::{Extraction, sdf_grid};
use meridian_neural_sdf::model::Model;
use meridian_neural_sdf::network::Architecture;
use meridian_neural_sdf::testing::cup;
use meridian_neural_sdf::train::{TrainParams, train};

use super::cases::Timed;

/// Training epochs of the setup.
pub const EPOCHS: usize = 60;

fn trained() -> Result<Model> {
    let meshes = [shapes::torus(1.0, 0.3, 48, 24)?, cup(48)?];
    let names = ["torus".to_string(), "cup".to_string()];
    let dp = DataParams { radius: 0.04, ..DataParams::default() };
    let samples = data::build(&meshes, &names, &dp, 10_000_000)?;
    let tp = TrainParams { epochs: EPOCHS, batch_size: 8192, ..TrainParams::default() };
    let mut model = Model::new(&Architecture::default(), samples.shapes.clone(), &tp, &dp)?;
    train(&mut model, &samples, &tp, |_| {})?;
    Ok(model)
}

fn grid_case(extraction: Extraction) -> Result<Timed> {
    let model = trained()?;
    // The cup: the larger surface of the two, so the larger narrow band.
    let z = model.latent(1)?.to_vec();
    Ok(Box::new(move || {
        std::hint::black_box(sdf_grid(&model, &z, &extraction)?);
        Ok(())
    }))
}

/// Every point of the 128³ grid evaluated.
pub fn grid_128_dense(_: &Path) -> Result<Timed> {
    grid_case(Extraction::dense(128))
}

/// The 128³ grid coarse to fine (the default extraction).
pub fn grid_128(_: &Path) -> Result<Timed> {
    grid_case(Extraction::default())
}
