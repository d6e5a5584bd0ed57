//! Training matches PyTorch: the committed dump `testdata/reference/neural-sdf/` holds samples,
//! the initial model (the original 8 × 124 architecture) and the per-epoch losses of the same
//! training in PyTorch (`xtask/py/refs_neural_sdf.py`); ours must equal them to 1e-5.

use std::path::PathBuf;

use meridian_neural_sdf::data::TrainingData;
use meridian_neural_sdf::model::Model;
use meridian_neural_sdf::train::train;

#[test]
fn ten_epochs_equal_pytorch() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../testdata/reference/neural-sdf");
    let data = TrainingData::load(&dir).expect("reference samples");
    let mut model = Model::load(&dir.join("init.safetensors")).expect("initial model");
    let text = std::fs::read_to_string(dir.join("torch_losses.json")).expect("torch losses");
    let torch: serde_json::Value = serde_json::from_str(&text).expect("json");
    let expected: Vec<f64> = torch["epoch_losses"]
        .as_array()
        .expect("epoch_losses")
        .iter()
        .map(|v| v.as_f64().expect("number"))
        .collect();
    let params = model.settings.train.clone();
    assert_eq!(expected.len(), params.epochs);
    let ours = train(&mut model, &data, &params, |_| {}).expect("train");
    let worst = ours.iter().zip(&expected).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    eprintln!("largest |ours - torch| over {} epochs: {worst:.2e}", ours.len());
    for (e, (a, b)) in ours.iter().zip(&expected).enumerate() {
        assert!((a - b).abs() < 1e-5, "epoch {e}: ours {a:.8}, torch {b:.8}");
    }
    assert!(ours[9] < ours[0], "the loss falls: {ours:?}");
}
