//! The code of a new shape with the network frozen (DeepSDF's reconstruction step): Adam on one
//! latent code alone, started at `N(0, σ²)`, on the shape's samples.

use crate::data::TrainingData;
use crate::error::{NeuralSdfError, Result};
use crate::model::Model;
use crate::network::init_latents;
use crate::train::{EpochReport, Optimise, TrainParams, Trainer};

/// Infers a code for the single shape of `data` (built by [`crate::data::build`] from one
/// mesh), keeping `model`'s network. `params.lr_latent`, `epochs`, `batch_size`, `delta`,
/// `latent_reg` and `latent_sigma` apply. Returns the code and the loss per epoch.
///
/// # Errors
/// [`NeuralSdfError::InvalidArgument`] unless `data` has exactly one shape; as
/// [`Trainer::run`].
pub fn infer_latent(
    model: &Model,
    data: &TrainingData,
    params: &TrainParams,
    progress: impl FnMut(&EpochReport),
) -> Result<(Vec<f32>, Vec<f64>)> {
    if data.shapes.len() != 1 {
        return Err(NeuralSdfError::InvalidArgument(format!(
            "inference takes the samples of one shape, got {}",
            data.shapes.len()
        )));
    }
    let mut single = Model {
        decoder: model.decoder.clone(),
        latents: init_latents(1, model.latent_dim(), params.latent_sigma, params.seed),
        shapes: data.shapes.clone(),
        settings: model.settings.clone(),
    };
    let losses = Trainer::new(&mut single, params, Optimise::LatentsOnly)?.run(data, progress)?;
    Ok((single.latents, losses))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::DataParams;
    use crate::train::tests::{tiny_arch, tiny_data};
    use crate::train::train;

    #[test]
    fn a_trained_shape_is_recovered_with_the_network_frozen() {
        let data = tiny_data();
        let params = TrainParams { epochs: 25, batch_size: 2048, ..TrainParams::default() };
        let mut model =
            Model::new(&tiny_arch(), data.shapes.clone(), &params, &DataParams::default())
                .expect("model");
        let losses = train(&mut model, &data, &params, |_| {}).expect("train");
        // The torus's samples alone.
        let keep: Vec<usize> = (0..data.len()).filter(|&i| data.shape[i] == 1).collect();
        let torus = TrainingData {
            points: keep.iter().map(|&i| data.points[i]).collect(),
            sdf: keep.iter().map(|&i| data.sdf[i]).collect(),
            shape: vec![0; keep.len()],
            shapes: vec![data.shapes[1].clone()],
        };
        let p = TrainParams { epochs: 30, seed: 9, ..params };
        let (z, l) = infer_latent(&model, &torus, &p, |_| {}).expect("infer");
        assert_eq!(z.len(), 4);
        assert!(l[29] < l[0], "inference lowers the loss: {l:?}");
        // It fits the torus about as well as training did (both shapes' mean loss).
        assert!(l[29] < 1.5 * losses[24], "{} vs {}", l[29], losses[24]);
        assert!(infer_latent(&model, &data, &p, |_| {}).is_err(), "two shapes refused");
    }
}
