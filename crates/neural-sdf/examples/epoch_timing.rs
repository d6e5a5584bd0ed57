//! Epoch time of the training, for comparison with `xtask/py/bench_neural_sdf.py` (PyTorch) on
//! the same samples and initial model, in the same run:
//!
//! `cargo run --release -p meridian-neural-sdf --example epoch_timing -- DATA_DIR MODEL THREADS EPOCHS BATCH`
//!
//! Also times the evaluation of a 128³ grid for the first code (dense and coarse to fine).
#![allow(clippy::print_stdout)]

use std::path::PathBuf;
use std::time::Instant;

use meridian_neural_sdf::data::TrainingData;
use meridian_neural_sdf::extract::{Extraction, sdf_grid};
use meridian_neural_sdf::model::Model;
use meridian_neural_sdf::train::{TrainParams, train};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let a: Vec<String> = std::env::args().collect();
    if a.len() < 6 {
        return Err("usage: epoch_timing DATA_DIR MODEL THREADS EPOCHS BATCH".into());
    }
    let data = TrainingData::load(&PathBuf::from(&a[1]))?;
    let mut model = Model::load(&PathBuf::from(&a[2]))?;
    let threads: usize = a[3].parse()?;
    let params = TrainParams {
        epochs: a[4].parse()?,
        batch_size: a[5].parse()?,
        reshuffle: false,
        ..model.settings.train.clone()
    };
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build()?;
    let mut times = Vec::new();
    pool.install(|| train(&mut model, &data, &params, |r| times.push(r.seconds)))?;
    times.sort_by(f64::total_cmp);
    println!(
        "meridian: {} samples, batch {}, {threads} threads: median epoch {:.3} s over {}",
        data.len(),
        if params.batch_size == 0 { data.len() } else { params.batch_size },
        times[times.len() / 2],
        times.len()
    );
    for (name, ex) in [("dense", Extraction::dense(128)), ("coarse to fine", Extraction::default())]
    {
        let mut t = Vec::new();
        for _ in 0..3 {
            let s = Instant::now();
            pool.install(|| {
                sdf_grid(&model, model.latent(0).map_err(|e| e.to_string())?, &ex)
                    .map_err(|e| e.to_string())
            })?;
            t.push(s.elapsed().as_secs_f64());
        }
        t.sort_by(f64::total_cmp);
        println!("128³ grid ({name}): median {:.3} s of 3", t[1]);
    }
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    if let Some(l) = status.lines().find(|l| l.starts_with("VmHWM")) {
        println!("peak memory {l}");
    }
    Ok(())
}
