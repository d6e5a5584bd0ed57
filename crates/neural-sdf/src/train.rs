//! Auto-decoder training: clamped L1 loss with a latent regulariser, Adam with separate learning
//! rates for the network and the codes, a step schedule.
//!
//! The loss of a batch `B` is DeepSDF's
//! `(1/|B|) Σ_i |clamp(f(z_{s_i}, x_i), ±δ) − clamp(s_i, ±δ)| + λ (1/|B|) Σ_i ‖z_{s_i}‖`
//! (the regulariser is the norm of each sample's code, averaged over the batch, as DeepSDF's
//! `code_reg_lambda · Σ‖z‖ / num_samples`, without its warm-up ramp).
//!
//! Determinism: a batch is cut into [`LANES`] contiguous ranges (a fixed number, whatever the
//! thread count), each processed in chunks of [`CHUNK`] samples by one rayon task with its own
//! buffers; the lanes' gradients are summed in lane order. So the result is the same bits for any
//! thread count, and no buffer is allocated inside the loop.

use std::time::Instant;

use rand::seq::SliceRandom;
use rand_pcg::Pcg64;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::data::TrainingData;
use crate::error::{NeuralSdfError, Result};
use crate::model::Model;
use crate::network::{self, Dropout, Weights, Workspace};

/// Independent ranges a batch is split into (fixed, for thread-count independence).
pub const LANES: usize = 8;
/// Samples per forward/backward call inside a lane.
pub const CHUNK: usize = 256;

/// Training settings. The default is the original project's (λ = 1e-4, learning rates 1e-3 for
/// the network and 1e-2 for the codes, halved every 500 epochs) except for the clamp: DeepSDF's
/// δ = 0.1 instead of the original project's 1.
///
/// Why δ = 0.1: with δ = 1 almost nothing is clamped (of the dev meshes' samples, 3 in 100,000
/// have |SDF| > 1, 12% have |SDF| > 0.1), so far samples pull on the network as hard as
/// near-surface ones. On `torus.obj` + `cup.obj` (8 × 124, 300 epochs) the cup's wall, 0.03
/// thick in the normalised cube (under two steps of a 128³ grid), came out thinner in places
/// (0.011 where the true wall is 0.02) and the 128³ extraction saw holes through it: genus 14
/// (seed 0) and 3 (seed 1), 1 at 256³. With δ = 0.1, where far samples already on the right side
/// stop contributing, the cup has genus 1 at 128³ and 256³ for both seeds, the Chamfer distance
/// the same (3.6e-5 of the squared bounding-box diagonal).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrainParams {
    /// Passes over the data.
    pub epochs: usize,
    /// Samples per optimisation step; 0 means all samples (one step per epoch).
    pub batch_size: usize,
    /// Clamp δ of the L1 loss (0.1, DeepSDF's; see the type's documentation).
    pub delta: f32,
    /// Weight λ of the latent-norm regulariser.
    pub latent_reg: f32,
    /// Adam learning rate of the network.
    pub lr_net: f32,
    /// Adam learning rate of the latent codes.
    pub lr_latent: f32,
    /// Multiply both learning rates by `schedule_factor` every this many epochs (0: never).
    pub schedule_every: usize,
    /// The step schedule's factor.
    pub schedule_factor: f32,
    /// Standard deviation of the initial codes (0.01).
    pub latent_sigma: f32,
    /// Seed of the initial weights, codes, dropout and batch order.
    pub seed: u64,
    /// Shuffle the sample order every epoch (the stored data is shuffled once already).
    pub reshuffle: bool,
}

impl Default for TrainParams {
    fn default() -> Self {
        Self {
            epochs: 500,
            batch_size: 16384,
            delta: 0.1,
            latent_reg: 1e-4,
            lr_net: 1e-3,
            lr_latent: 1e-2,
            schedule_every: 500,
            schedule_factor: 0.5,
            latent_sigma: 0.01,
            seed: 0,
            reshuffle: true,
        }
    }
}

impl TrainParams {
    /// Checks the ranges.
    ///
    /// # Errors
    /// [`NeuralSdfError::InvalidParameter`] naming the bad value.
    pub fn validate(&self) -> Result<()> {
        let ok = |v: f32| v.is_finite() && v >= 0.0;
        if self.epochs == 0 {
            // Zero epochs would return the random initial network as if trained.
            return Err(NeuralSdfError::InvalidParameter {
                name: "epochs",
                reason: "at least one epoch is needed (an untrained model is `Model::new`)".into(),
            });
        }
        if !(self.delta > 0.0 && self.delta.is_finite()) {
            return Err(NeuralSdfError::InvalidParameter {
                name: "delta",
                reason: format!("the loss clamp δ must be positive, got {}", self.delta),
            });
        }
        for (field, what, v) in [
            ("latent_reg", "latent regulariser", self.latent_reg),
            ("lr_net", "network learning rate", self.lr_net),
            ("lr_latent", "latent learning rate", self.lr_latent),
            ("schedule_factor", "schedule factor", self.schedule_factor),
            ("latent_sigma", "latent σ", self.latent_sigma),
        ] {
            if !ok(v) {
                return Err(NeuralSdfError::InvalidParameter {
                    name: field,
                    reason: format!("the {what} must be finite and non-negative, got {v}"),
                });
            }
        }
        Ok(())
    }

    /// The learning-rate factor of an epoch.
    pub fn rate_factor(&self, epoch: usize) -> f32 {
        epoch.checked_div(self.schedule_every).map_or(1.0, |k| self.schedule_factor.powi(k as i32))
    }
}

/// Adam (β = 0.9, 0.999, ε = 1e-8, no weight decay) in PyTorch's operation order.
#[derive(Clone, Debug)]
pub struct Adam {
    m: Vec<f32>,
    v: Vec<f32>,
    t: i32,
}

impl Adam {
    const B1: f32 = 0.9;
    const B2: f32 = 0.999;
    const EPS: f32 = 1e-8;

    /// Zero moments for `n` parameters.
    pub fn new(n: usize) -> Self {
        Self { m: vec![0.0; n], v: vec![0.0; n], t: 0 }
    }

    /// One update of `params` by `grad` at learning rate `lr`.
    pub fn step(&mut self, params: &mut [f32], grad: &[f32], lr: f32) {
        self.t += 1;
        let bc1 = 1.0 - f64::from(Self::B1).powi(self.t);
        let bc2 = 1.0 - f64::from(Self::B2).powi(self.t);
        let step = (f64::from(lr) / bc1) as f32;
        let bc2_sqrt = bc2.sqrt() as f32;
        for (((p, g), m), v) in params.iter_mut().zip(grad).zip(&mut self.m).zip(&mut self.v) {
            *m += (1.0 - Self::B1) * (g - *m);
            *v = *v * Self::B2 + (1.0 - Self::B2) * g * g;
            let denom = v.sqrt() / bc2_sqrt + Self::EPS;
            *p -= step * *m / denom;
        }
    }
}

/// Per-epoch progress.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EpochReport {
    /// Zero-based epoch.
    pub epoch: usize,
    /// Mean loss over the epoch's samples (data term plus regulariser).
    pub loss: f64,
    /// Wall time of the epoch.
    pub seconds: f64,
}

/// One lane's buffers and partial sums.
#[derive(Clone, Debug, Default)]
struct Lane {
    ws: Workspace,
    grad: Vec<f32>,
    latent_grad: Vec<f32>,
    loss: f64,
    dfdz: Vec<f32>,
}

/// What a step optimises.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Optimise {
    /// The network and the codes (training).
    All,
    /// Only the codes, the network frozen (inference of a new shape).
    LatentsOnly,
}

/// The memory training adds to the model: per parameter (and per latent entry) a gradient in
/// every lane and a summed one, Adam's two moments; per lane a workspace of a chunk's
/// activations and their gradients through every layer.
fn training_memory(
    arch: &network::Architecture,
    n_params: usize,
    n_latent: usize,
) -> meridian_mesh_core::memory::MemoryNeed {
    let per_value = 4 * (LANES + 1 + 2);
    let workspace = 4 * 4 * CHUNK as u128 * arch.hidden as u128 * (arch.layers as u128 + 1);
    let values = (n_params + n_latent) as u128;
    meridian_mesh_core::memory::MemoryNeed::new(
        format!("training a network of {n_params} parameters"),
        "fewer or narrower hidden layers",
    )
    .items(values, per_value)
    .items(LANES as u128, usize::try_from(workspace).unwrap_or(usize::MAX))
}

/// A training run in progress: the model, its optimisers and the reusable buffers.
pub struct Trainer<'a> {
    model: &'a mut Model,
    params: TrainParams,
    lanes: Vec<Lane>,
    adam_net: Adam,
    adam_latent: Adam,
    grad: Vec<f32>,
    latent_grad: Vec<f32>,
    counts: Vec<u32>,
    step: u64,
    optimise: Optimise,
}

impl<'a> Trainer<'a> {
    /// Prepares training of `model`.
    ///
    /// # Errors
    /// As [`TrainParams::validate`].
    pub fn new(model: &'a mut Model, params: &TrainParams, optimise: Optimise) -> Result<Self> {
        params.validate()?;
        let n_params = model.decoder.params().len();
        let n_latent = model.latents.len();
        training_memory(model.decoder.architecture(), n_params, n_latent).check()?;
        let lanes = (0..LANES)
            .map(|_| {
                let mut lane = Lane {
                    grad: vec![0.0; n_params],
                    latent_grad: vec![0.0; n_latent],
                    dfdz: vec![0.0; CHUNK],
                    ..Lane::default()
                };
                lane.ws.prepare(model.decoder.architecture(), model.decoder.layout(), CHUNK);
                lane
            })
            .collect();
        Ok(Self {
            params: params.clone(),
            lanes,
            adam_net: Adam::new(n_params),
            adam_latent: Adam::new(n_latent),
            grad: vec![0.0; n_params],
            latent_grad: vec![0.0; n_latent],
            counts: vec![0; model.n_shapes()],
            step: 0,
            optimise,
            model,
        })
    }

    /// One Adam step on the samples `batch` (indices into `data`) at learning-rate factor `rate`.
    /// Returns the batch loss.
    pub fn step(&mut self, data: &TrainingData, batch: &[usize], rate: f32) -> f64 {
        let n = batch.len();
        if n == 0 {
            return 0.0;
        }
        let model = &*self.model;
        let weights = model.decoder.effective_weights();
        let per_lane = n.div_ceil(LANES);
        let delta = self.params.delta;
        let inv_n = 1.0 / n as f32;
        let dropout = model.decoder.architecture().dropout;
        let want_params = self.optimise == Optimise::All;
        let seed = self.params.seed;
        let step = self.step;
        self.lanes.par_iter_mut().enumerate().for_each(|(li, lane)| {
            let lo = (li * per_lane).min(n);
            let hi = ((li + 1) * per_lane).min(n);
            lane_pass(
                model,
                &weights,
                data,
                &batch[lo..hi],
                lane,
                LaneSettings { delta, inv_n, dropout, want_params, seed, step, lane: li },
            );
        });
        // Fixed-order reduction.
        let mut loss = 0.0;
        self.grad.fill(0.0);
        self.latent_grad.fill(0.0);
        for lane in &self.lanes {
            loss += lane.loss;
            if want_params {
                for (g, l) in self.grad.iter_mut().zip(&lane.grad) {
                    *g += l;
                }
            }
            for (g, l) in self.latent_grad.iter_mut().zip(&lane.latent_grad) {
                *g += l;
            }
        }
        loss /= n as f64;
        // Latent regulariser: λ/|B| Σ_i ‖z_{s_i}‖.
        self.counts.fill(0);
        for &i in batch {
            self.counts[data.shape[i] as usize] += 1;
        }
        let d = model.latent_dim();
        let lambda = self.params.latent_reg;
        for (s, &c) in self.counts.iter().enumerate() {
            let z = &model.latents[s * d..][..d];
            let norm = z.iter().map(|v| v * v).sum::<f32>().sqrt();
            loss += f64::from(lambda) * f64::from(c) * f64::from(norm) / n as f64;
            if c > 0 && norm > 0.0 {
                let k = lambda * c as f32 * inv_n / norm;
                for (g, v) in self.latent_grad[s * d..][..d].iter_mut().zip(z) {
                    *g += k * v;
                }
            }
        }
        if want_params {
            model.decoder.weight_norm_backward(&weights, &mut self.grad);
            let lr = self.params.lr_net * rate;
            self.adam_net.step(self.model.decoder.params_mut(), &self.grad, lr);
        }
        let lr = self.params.lr_latent * rate;
        self.adam_latent.step(&mut self.model.latents, &self.latent_grad, lr);
        self.step += 1;
        loss
    }

    /// Runs every epoch, calling `progress` after each.
    ///
    /// # Errors
    /// [`NeuralSdfError::NonFinite`] with the epoch and loss when the loss stops being finite
    /// (the model then holds the parameters of that step); [`NeuralSdfError::InvalidArgument`]
    /// for data of other shapes than the model's.
    pub fn run(
        &mut self,
        data: &TrainingData,
        mut progress: impl FnMut(&EpochReport),
    ) -> Result<Vec<f64>> {
        check_data(self.model, data)?;
        let n = data.len();
        let batch = if self.params.batch_size == 0 { n } else { self.params.batch_size.min(n) };
        let mut order: Vec<usize> = (0..n).collect();
        let mut losses = Vec::with_capacity(self.params.epochs);
        for epoch in 0..self.params.epochs {
            let start = Instant::now();
            if self.params.reshuffle && epoch > 0 {
                order.shuffle(&mut Pcg64::new(u128::from(self.params.seed), epoch as u128));
            }
            let rate = self.params.rate_factor(epoch);
            let mut sum = 0.0;
            for b in order.chunks(batch) {
                let l = self.step(data, b, rate);
                if !l.is_finite() {
                    return Err(NeuralSdfError::NonFinite { epoch, loss: l });
                }
                sum += l * b.len() as f64;
            }
            let loss = sum / n as f64;
            losses.push(loss);
            progress(&EpochReport { epoch, loss, seconds: start.elapsed().as_secs_f64() });
        }
        Ok(losses)
    }
}

fn check_data(model: &Model, data: &TrainingData) -> Result<()> {
    if data.is_empty() {
        return Err(NeuralSdfError::InvalidArgument("the training data has no samples".into()));
    }
    if data.shapes.len() != model.n_shapes() {
        return Err(NeuralSdfError::InvalidArgument(format!(
            "the data has {} shapes, the model {}",
            data.shapes.len(),
            model.n_shapes()
        )));
    }
    Ok(())
}

#[derive(Clone, Copy)]
struct LaneSettings {
    delta: f32,
    inv_n: f32,
    dropout: f32,
    want_params: bool,
    seed: u64,
    step: u64,
    lane: usize,
}

fn lane_pass(
    model: &Model,
    weights: &Weights,
    data: &TrainingData,
    samples: &[usize],
    lane: &mut Lane,
    s: LaneSettings,
) {
    let dec = &model.decoder;
    let arch = dec.architecture();
    let d = arch.latent_dim;
    let d_in = arch.input_dim();
    lane.grad.fill(0.0);
    lane.latent_grad.fill(0.0);
    lane.loss = 0.0;
    let mut rng =
        Pcg64::new(u128::from(s.seed) << 64 | u128::from(s.step), (s.lane as u128) << 1 | 1);
    for chunk in samples.chunks(CHUNK) {
        let n = chunk.len();
        lane.ws.prepare(arch, dec.layout(), n);
        for (j, &i) in chunk.iter().enumerate() {
            let row = &mut lane.ws.input[j * d_in..][..d_in];
            let shape = data.shape[i] as usize;
            row[..d].copy_from_slice(&model.latents[shape * d..][..d]);
            row[d..].copy_from_slice(&data.points[i]);
        }
        let drop = (s.dropout > 0.0).then_some(Dropout { p: s.dropout, rng: &mut rng });
        network::forward(arch, dec.layout(), dec.params(), weights, &mut lane.ws, drop);
        for (j, &i) in chunk.iter().enumerate() {
            let f = lane.ws.output()[j];
            let cf = f.clamp(-s.delta, s.delta);
            let cs = data.sdf[i].clamp(-s.delta, s.delta);
            let r = cf - cs;
            lane.loss += f64::from(r.abs());
            let inside = (-s.delta..=s.delta).contains(&f);
            let sign = if r > 0.0 {
                1.0
            } else if r < 0.0 {
                -1.0
            } else {
                0.0
            };
            lane.dfdz[j] = if inside { sign * s.inv_n } else { 0.0 };
        }
        network::backward(
            arch,
            dec.layout(),
            weights,
            &mut lane.ws,
            &lane.dfdz[..n],
            s.dropout,
            s.want_params.then_some(&mut lane.grad[..]),
        );
        for (j, &i) in chunk.iter().enumerate() {
            let shape = data.shape[i] as usize;
            let g = &lane.ws.grad_input[j * d_in..][..d];
            for (a, b) in lane.latent_grad[shape * d..][..d].iter_mut().zip(g) {
                *a += b;
            }
        }
    }
}

/// Trains `model` on `data`.
///
/// # Errors
/// As [`Trainer::run`].
pub fn train(
    model: &mut Model,
    data: &TrainingData,
    params: &TrainParams,
    progress: impl FnMut(&EpochReport),
) -> Result<Vec<f64>> {
    Trainer::new(model, params, Optimise::All)?.run(data, progress)
}

#[cfg(test)]
#[path = "train_tests.rs"]
pub(crate) mod tests;
