//! Training matches PyTorch: the committed dump `testdata/reference/neural-sdf/` holds samples,
//! the initial model (the original 8 × 124 architecture) and the per-epoch losses of the same
//! training in PyTorch (`xtask/py/refs_neural_sdf.py`) at δ = 0.1 and δ = 1; ours must equal
//! them to 1e-5 (`cargo xtask validate --area neural-sdf` prints the same comparison).

use std::path::PathBuf;

use meridian_neural_sdf::data::TrainingData;
use meridian_neural_sdf::model::Model;
use meridian_neural_sdf::train::{TrainParams, train};

#[test]
fn ten_epochs_equal_pytorch_at_both_clamps() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../testdata/reference/neural-sdf");
    let data = TrainingData::load(&dir).expect("reference samples");
    let init = Model::load(&dir.join("init.safetensors")).expect("initial model");
    let text = std::fs::read_to_string(dir.join("torch_losses.json")).expect("torch losses");
    let torch: serde_json::Value = serde_json::from_str(&text).expect("json");
    let runs = torch["runs"].as_array().expect("runs");
    let deltas: Vec<f64> = runs.iter().map(|r| r["delta"].as_f64().expect("delta")).collect();
    assert_eq!(deltas, [0.1, 1.0]);
    for run in runs {
        let delta = run["delta"].as_f64().expect("delta") as f32;
        let expected: Vec<f64> = run["epoch_losses"]
            .as_array()
            .expect("epoch_losses")
            .iter()
            .map(|v| v.as_f64().expect("number"))
            .collect();
        let params = TrainParams { delta, ..init.settings.train.clone() };
        assert_eq!(expected.len(), params.epochs);
        let mut model = init.clone();
        let ours = train(&mut model, &data, &params, |_| {}).expect("train");
        for (e, (a, b)) in ours.iter().zip(&expected).enumerate() {
            assert!(
                (a - b).abs() <= 1e-5 * b.abs(),
                "δ = {delta}, epoch {e}: ours {a:.8}, torch {b:.8}"
            );
        }
        assert!(ours[9] < ours[0], "δ = {delta}: the loss falls: {ours:?}");
    }
}
