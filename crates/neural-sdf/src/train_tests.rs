//! Training on small procedural data.

use meridian_mesh_core::shapes;

use super::*;
use crate::data::{self, DataParams};
use crate::network::Architecture;

pub(crate) fn tiny_data() -> TrainingData {
    let meshes =
        [shapes::icosphere(2).expect("sphere"), shapes::torus(1.0, 0.4, 24, 12).expect("torus")];
    let names = ["sphere".to_string(), "torus".to_string()];
    let params = DataParams { radius: 0.12, ..DataParams::default() };
    data::build(&meshes, &names, &params, 1 << 20).expect("data")
}

pub(crate) fn tiny_arch() -> Architecture {
    Architecture { latent_dim: 4, hidden: 24, layers: 4, skip: Some(2), ..Architecture::default() }
}

fn tiny_model(data: &TrainingData, params: &TrainParams) -> Model {
    Model::new(&tiny_arch(), data.shapes.clone(), params, &DataParams::default()).expect("model")
}

#[test]
fn data_is_shuffled_signed_and_repeatable() {
    let d = tiny_data();
    assert_eq!(d.shapes.len(), 2);
    let per: usize = d.shapes.iter().map(|s| s.samples).sum();
    assert_eq!(per, d.len());
    for s in &d.shapes {
        assert_eq!(s.samples, s.surface_samples * 7, "surface + 5 jittered + as many uniform");
        assert_eq!(s.sign, data::SignMethod::PseudoNormal);
    }
    // Both shapes appear within the first tenth: the order is mixed.
    let head = &d.shape[..d.len() / 10];
    assert!(head.contains(&0) && head.contains(&1));
    // Points far inside the sphere (normalised to volume 1, radius ~0.62 before the fit) are
    // negative, points near the cube corners positive.
    for ((p, &s), &k) in d.points.iter().zip(&d.sdf).zip(&d.shape) {
        let r = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
        if k == 0 && r < 0.1 {
            assert!(s < 0.0);
        }
        if r > 1.5 {
            assert!(s > 0.0);
        }
    }
    assert_eq!(tiny_data(), d, "same seed, same data");
    let dir = std::env::temp_dir().join(format!("neural-sdf-data-{}", std::process::id()));
    d.save(&dir).expect("save");
    assert_eq!(TrainingData::load(&dir).expect("load"), d);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn loss_falls_and_is_the_same_for_any_thread_count() {
    let data = tiny_data();
    let params = TrainParams { epochs: 12, batch_size: 2048, ..TrainParams::default() };
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("pool");
        pool.install(|| {
            let mut model = tiny_model(&data, &params);
            let losses = train(&mut model, &data, &params, |_| {}).expect("train");
            (model, losses)
        })
    };
    let (m1, l1) = run(1);
    let (m3, l3) = run(3);
    assert_eq!(l1, l3, "bit-identical losses");
    assert_eq!(m1, m3, "bit-identical parameters");
    assert!(l1[11] < 0.6 * l1[0], "losses {l1:?}");
}

#[test]
fn nan_stops_with_the_epoch() {
    let mut data = tiny_data();
    data.sdf[5] = f32::NAN;
    let params = TrainParams { epochs: 3, batch_size: 0, ..TrainParams::default() };
    let mut model = tiny_model(&data, &params);
    match train(&mut model, &data, &params, |_| {}) {
        Err(NeuralSdfError::NonFinite { epoch: 0, loss }) => assert!(loss.is_nan()),
        other => panic!("expected a divergence error, got {other:?}"),
    }
}

#[test]
fn latent_only_steps_leave_the_network_alone() {
    let data = tiny_data();
    let params = TrainParams { epochs: 2, batch_size: 1024, ..TrainParams::default() };
    let mut model = tiny_model(&data, &params);
    let before = model.clone();
    Trainer::new(&mut model, &params, Optimise::LatentsOnly)
        .expect("trainer")
        .run(&data, |_| {})
        .expect("run");
    assert_eq!(model.decoder, before.decoder);
    assert_ne!(model.latents, before.latents);
}

#[test]
fn dropout_and_weight_norm_train() {
    let data = tiny_data();
    let params = TrainParams { epochs: 6, batch_size: 2048, ..TrainParams::default() };
    let arch = Architecture { weight_norm: true, dropout: 0.1, ..tiny_arch() };
    let mut model =
        Model::new(&arch, data.shapes.clone(), &params, &DataParams::default()).expect("model");
    let l = train(&mut model, &data, &params, |_| {}).expect("train");
    assert!(l[5] < l[0], "losses {l:?}");
}
