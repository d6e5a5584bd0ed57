//! Neural-sdf area: DeepSDF training against PyTorch (`xtask/py/refs_neural_sdf.py`, torch on
//! the CPU). Not a per-mesh area: its reference set is `testdata/reference/neural-sdf/`, the
//! training samples of a procedural sphere and torus (2,016 samples), the initial model (the
//! original project's 8 × 124 network, latent 16) and torch's losses of the same training from
//! the same weights, at each clamp δ of [`DELTAS`]: batches of 1,024 in the stored order (no
//! reshuffle), Adam with the two learning rates.
//!
//! Compared: the mean loss of each of the first 10 epochs (the sample-weighted mean of the
//! epoch's two batch losses, data term plus latent regulariser), value by value, relative to
//! torch's value of that epoch. Both sides compute in `f32`; the bound is the 1e-5.
//!
//! [`write_inputs`] makes the inputs (`cargo xtask refs --area neural-sdf` calls it before the
//! script).

use std::path::Path;

use anyhow::{Context, Result};
use meridian_mesh_core::shapes;
use meridian_neural_sdf::data::{self, DataParams, TrainingData};
use meridian_neural_sdf::model::Model;
use meridian_neural_sdf::network::Architecture;
use meridian_neural_sdf::train::{TrainParams, train};
use serde::Deserialize;

use super::{Ctx, Status, Tol};

/// Name of the reference set (its folder under `testdata/reference/`, and the mesh column).
pub const SET: &str = "neural-sdf";
/// The clamps compared: DeepSDF's (the library's default) and the original project's.
pub const DELTAS: [f32; 2] = [0.1, 1.0];
/// Epochs compared (and trained by the reference).
pub const EPOCHS: usize = 10;
/// Per-epoch loss against torch's: the bound, relative to each epoch's value.
const LOSS: Tol = Tol::rel(1e-5);

#[derive(Deserialize)]
struct TorchLosses {
    runs: Vec<TorchRun>,
}

#[derive(Deserialize)]
struct TorchRun {
    delta: f32,
    epoch_losses: Vec<f64>,
}

/// Writes the reference inputs to `dir`: samples of `icosphere(2)` and a torus (radius 0.15, so
/// the set is small and the comparison takes well under a second), the initial model with the
/// default architecture and training settings except 10 epochs, batches of 1,024, no reshuffle.
pub fn write_inputs(dir: &Path) -> Result<()> {
    let meshes = [shapes::icosphere(2)?, shapes::torus(1.0, 0.4, 24, 12)?];
    let names = ["sphere".to_string(), "torus".to_string()];
    let dp = DataParams { radius: 0.15, seed: 3, ..DataParams::default() };
    let data = data::build(&meshes, &names, &dp, 1 << 20)?;
    data.save(dir)?;
    let tp = TrainParams {
        epochs: EPOCHS,
        batch_size: 1024,
        reshuffle: false,
        seed: 11,
        ..TrainParams::default()
    };
    let model = Model::new(&Architecture::default(), data.shapes.clone(), &tp, &dp)?;
    model.save(&dir.join("init.safetensors"))?;
    eprintln!("{} samples and the initial model written to {}", data.len(), dir.display());
    Ok(())
}

/// Compares the loss curves at every δ of [`DELTAS`].
pub fn validate(ctx: &mut Ctx, root: &Path) -> Result<()> {
    let dir = root.join(SET);
    let file = dir.join("torch_losses.json");
    if !file.is_file() {
        ctx.note(
            SET,
            "(set)",
            Status::Missing,
            "no reference dump: run `cargo xtask refs --area neural-sdf`",
        );
        return Ok(());
    }
    let text = std::fs::read_to_string(&file)?;
    let torch: TorchLosses =
        serde_json::from_str(&text).with_context(|| format!("{}", file.display()))?;
    let data = TrainingData::load(&dir)?;
    let init = Model::load(&dir.join("init.safetensors"))?;
    for delta in DELTAS {
        let quantity = format!("loss_per_epoch_delta_{delta}");
        let Some(run) = torch.runs.iter().find(|r| r.delta == delta) else {
            ctx.note(SET, &quantity, Status::Missing, "no torch run at this δ: rerun the refs");
            continue;
        };
        let Some(reference) = run.epoch_losses.get(..EPOCHS) else {
            ctx.note(SET, &quantity, Status::Error, "torch ran fewer than 10 epochs");
            continue;
        };
        let params = TrainParams { delta, epochs: EPOCHS, ..init.settings.train.clone() };
        let mut model = init.clone();
        let ours = train(&mut model, &data, &params, |_| {})?;
        let note = format!(
            "mean loss of epochs 0-9 vs torch, {} samples in batches of {}; rel per epoch",
            data.len(),
            params.batch_size
        );
        ctx.compare_series(SET, &quantity, &ours, reference, LOSS, &note);
    }
    Ok(())
}
