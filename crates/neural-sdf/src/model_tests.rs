//! Model files: round trip and refusals.

use super::*;
use crate::network::Architecture;
use crate::train::tests::{tiny_arch, tiny_data};

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("neural-sdf-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).expect("temp dir");
    d
}

fn model(arch: &Architecture) -> Model {
    let data = tiny_data();
    Model::new(arch, data.shapes, &TrainParams::default(), &DataParams::default()).expect("model")
}

#[test]
fn round_trip_is_exact() {
    for arch in [tiny_arch(), Architecture { weight_norm: true, ..tiny_arch() }] {
        let m = model(&arch);
        let path = dir("round").join("m.safetensors");
        m.save(&path).expect("save");
        let back = Model::load(&path).expect("load");
        assert_eq!(back.decoder, m.decoder);
        assert_eq!(back.latents, m.latents);
        assert_eq!(back.shapes, m.shapes);
        let pts = [[0.1f32, 0.2, 0.3], [0.0, -0.5, 0.9]];
        let z = m.latent(1).expect("shape 1");
        assert_eq!(back.evaluate(z, &pts).expect("eval"), m.evaluate(z, &pts).expect("eval"));
    }
}

#[test]
fn truncated_and_foreign_files_are_refused() {
    let d = dir("refuse");
    let path = d.join("m.safetensors");
    model(&tiny_arch()).save(&path).expect("save");
    let bytes = std::fs::read(&path).expect("read");
    std::fs::write(&path, &bytes[..bytes.len() - 10]).expect("truncate");
    let e = Model::load(&path).expect_err("truncated");
    assert!(e.to_string().contains("truncated"), "{e}");
    // Tensors of a wider network under the settings of the tiny one.
    let other = d.join("o.safetensors");
    model(&Architecture { hidden: 32, ..tiny_arch() }).save(&other).expect("save");
    std::fs::copy(&other, &path).expect("copy");
    let e = Model::load(&path).expect_err("other architecture");
    assert!(e.to_string().contains("different models"), "{e}");
    assert!(matches!(
        model(&tiny_arch()).latent(2),
        Err(NeuralSdfError::ShapeOutOfRange { index: 2, count: 2 })
    ));
    std::fs::remove_dir_all(&d).ok();
}
