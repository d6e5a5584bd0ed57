//! Our side of the neural-sdf benchmark cases (listed in [`super::cases::CASES`]): one training
//! epoch of the original configuration against PyTorch, and the grid evaluation, the
//! original 8 × 124 network on 128³ points for one code.
//!
//! The epoch case trains on `torus.obj` + `cup.obj` with the default sampling (the original
//! project's: blue-noise radius 0.02, 5 jittered copies, as many uniform samples), every sample
//! each epoch in batches of 16,384, δ = 0.1. The setup writes the samples and the initial model to
//! [`EPOCH_DIR`] (`xtask/py/bench_neural_sdf.py` trains from the same files); each timed run is one
//! epoch, the model carrying on from the previous run (as the peer's does). Both sides use every
//! core of the machine.
//!
//! The network is trained in the untimed setup, on the demo's built-in torus and cup-like solid
//! (no dev mesh needed) for [`EPOCHS`] epochs: enough for a surface whose narrow band is that of
//! a trained model (the coarse-to-fine case's cost depends on it; the dense case's does not).
//! Timed: the values at every grid point, the dense case evaluating all of them, the default one
//! coarse to fine ([`meridian_neural_sdf::extract`]); marching cubes has its own case. The
//! coarse-to-fine setup first checks that its marching-cubes mesh is the dense grid's, vertex for
//! vertex and face for face, and fails the case otherwise.

use std::path::Path;

use anyhow::Result;
use anyhow::{Context, bail};
use meridian_mesh_core::marching::marching_cubes;
use meridian_mesh_core::shapes;
use meridian_neural_sdf::data::{self, DataParams, TrainingData};
use meridian_neural_sdf::extract::{Extraction, sdf_grid};
use meridian_neural_sdf::model::Model;
use meridian_neural_sdf::network::Architecture;
use meridian_neural_sdf::testing::cup;
use meridian_neural_sdf::train::{TrainParams, train};

use super::cases::{Peer, Timed};

/// PyTorch (CPU) training the same epoch from the files of [`EPOCH_DIR`].
pub const TORCH_EPOCH: Peer =
    Peer { label: "PyTorch (CPU)", script: "bench_neural_sdf.py", case: "epoch_torch" };

/// Training epochs of the setup.
pub const EPOCHS: usize = 60;
/// Where the epoch case's setup writes the samples and the initial model, under the workspace.
pub const EPOCH_DIR: &str = "target/bench-data/neural-sdf-epoch";
/// Samples per step of the epoch case (the CLI's default).
pub const EPOCH_BATCH: usize = 16384;

/// One epoch of the original configuration on `torus.obj` + `cup.obj` (`torus` is the dev
/// folder's torus; the cup is found beside it).
pub fn epoch(torus: &Path) -> Result<Timed> {
    let cup = torus.with_file_name("cup.obj");
    let meshes = [
        meridian_mesh_core::io::read(torus)?,
        meridian_mesh_core::io::read(&cup).context("cup.obj")?,
    ];
    let names = ["torus".to_string(), "cup".to_string()];
    let dp = DataParams::default();
    let samples = data::build(&meshes, &names, &dp, 50_000_000)?;
    let tp = TrainParams {
        epochs: 1,
        batch_size: EPOCH_BATCH,
        reshuffle: false,
        ..TrainParams::default()
    };
    let mut model = Model::new(&Architecture::default(), samples.shapes.clone(), &tp, &dp)?;
    let dir = crate::workspace_root().join(EPOCH_DIR);
    samples.save(&dir)?;
    model.save(&dir.join("init.safetensors"))?;
    eprintln!("sdf_epoch: {} samples written to {}", samples.len(), dir.display());
    let samples = TrainingData::load(&dir)?;
    Ok(Box::new(move || {
        std::hint::black_box(train(&mut model, &samples, &tp, |_| {})?);
        Ok(())
    }))
}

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
    if extraction.band > 0.0 {
        same_mesh_as_dense(&model, &z, &extraction)?;
    }
    Ok(Box::new(move || {
        std::hint::black_box(sdf_grid(&model, &z, &extraction)?);
        Ok(())
    }))
}

/// Fails unless the marching-cubes mesh of `extraction` is the dense grid's, vertex for vertex
/// and face for face.
fn same_mesh_as_dense(model: &Model, z: &[f32], extraction: &Extraction) -> Result<()> {
    let (g, dense) = sdf_grid(model, z, &Extraction::dense(extraction.resolution))?;
    let (_, fast) = sdf_grid(model, z, extraction)?;
    let a = marching_cubes(&g, &dense, 0.0)?;
    let b = marching_cubes(&g, &fast, 0.0)?;
    if a.faces() != b.faces() || a.positions() != b.positions() {
        bail!(
            "coarse to fine gives {} vertices / {} faces, the dense grid {} / {}",
            b.n_vertices(),
            b.n_faces(),
            a.n_vertices(),
            a.n_faces()
        );
    }
    let evaluated = dense.iter().zip(&fast).filter(|(d, f)| d == f).count();
    eprintln!(
        "coarse to fine: the dense grid's mesh ({} vertices, {} faces, same positions); \
         {evaluated} of {} values evaluated (equal to the dense ones)",
        a.n_vertices(),
        a.n_faces(),
        dense.len()
    );
    Ok(())
}

/// Every point of the 128³ grid evaluated.
pub fn grid_128_dense(_: &Path) -> Result<Timed> {
    grid_case(Extraction::dense(128))
}

/// The 128³ grid coarse to fine (the default extraction), after checking that its mesh is the
/// dense grid's.
pub fn grid_128(_: &Path) -> Result<Timed> {
    grid_case(Extraction::default())
}
