//! The DeepSDF decoder: a fully connected ReLU network `f(z, x)` with the input re-injected
//! before one layer and a tanh output, forward and backward written by hand.
//!
//! Layout follows PyTorch's `nn.Linear`, so a model moves between the two unchanged: layer `l`
//! has a weight `[out, in]` (row-major) and a bias `[out]`; with weight normalisation the weight
//! is `g_i · v_i / ‖v_i‖` per output row `i` (`torch.nn.utils.weight_norm`, `dim = 0`) and `v`, `g`
//! are the parameters. Activations are stored sample-major (`[n, width]`, i.e. a column-major
//! `width × n` matrix), and every matrix product goes through faer's dense `matmul` on one
//! thread: parallelism is over fixed chunks of samples ([`crate::train`]), so a result never
//! depends on the thread count.
//!
//! As in DeepSDF's code, the layer before the skip outputs `hidden − (latent + 3)` units, so the
//! concatenation `[h, z, x]` feeding the skip layer is again `hidden` wide; dropout (when on)
//! follows the ReLU of every hidden layer, weight normalisation applies to the hidden layers only.

use std::ops::Range;

use faer::linalg::matmul::matmul;
use faer::{Accum, MatMut, MatRef, Par};
use rand::{Rng, SeedableRng};
use rand_distr::{Distribution, Normal};
use rand_pcg::Pcg64;
use serde::{Deserialize, Serialize};

use crate::error::{NeuralSdfError, Result};

/// Network sizes and options. The default is the original project's network.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Architecture {
    /// Latent code size (16).
    pub latent_dim: usize,
    /// Width of the hidden layers (124).
    pub hidden: usize,
    /// Number of hidden fully connected layers (8); a linear output layer follows.
    pub layers: usize,
    /// Zero-based hidden layer whose input is `[h, z, x]` (4: the fifth); `None` for no skip.
    pub skip: Option<usize>,
    /// Weight normalisation of the hidden layers.
    pub weight_norm: bool,
    /// Dropout probability after each hidden ReLU during training (0: off).
    pub dropout: f32,
}

impl Default for Architecture {
    fn default() -> Self {
        Self {
            latent_dim: 16,
            hidden: 124,
            layers: 8,
            skip: Some(4),
            weight_norm: false,
            dropout: 0.0,
        }
    }
}

/// Where one linear layer's parameters sit in the flat parameter vector.
#[derive(Clone, Debug, PartialEq)]
pub struct LayerSlots {
    /// Input width.
    pub inputs: usize,
    /// Output width.
    pub outputs: usize,
    /// The weight `[outputs, inputs]` (the direction `v` under weight normalisation).
    pub weight: Range<usize>,
    /// The bias `[outputs]`.
    pub bias: Range<usize>,
    /// The per-row scale `g` under weight normalisation.
    pub scale: Option<Range<usize>>,
}

impl Architecture {
    /// Width of the network input `[z, x]`.
    pub fn input_dim(&self) -> usize {
        self.latent_dim + 3
    }

    /// Checks the sizes.
    ///
    /// # Errors
    /// [`NeuralSdfError::InvalidParameter`] naming the bad size; mesh-core's
    /// [`meridian_mesh_core::MeshError::OutOfMemory`] for parameters beyond the memory limit.
    pub fn validate(&self) -> Result<()> {
        let bad = |name, reason: String| Err(NeuralSdfError::InvalidParameter { name, reason });
        if self.latent_dim == 0 || self.latent_dim > 4096 {
            return bad(
                "latent",
                format!("latent size must be in 1..=4096, got {}", self.latent_dim),
            );
        }
        if self.hidden == 0 || self.hidden > 8192 {
            return bad("hidden", format!("hidden width must be in 1..=8192, got {}", self.hidden));
        }
        if self.layers == 0 || self.layers > 64 {
            return bad(
                "layers",
                format!("hidden layer count must be in 1..=64, got {}", self.layers),
            );
        }
        if let Some(s) = self.skip {
            if s == 0 || s >= self.layers {
                return bad(
                    "skip",
                    format!(
                        "the skip layer must be in 1..{} (a hidden layer after the first), got {s}",
                        self.layers
                    ),
                );
            }
            if self.hidden <= self.input_dim() {
                return bad(
                    "hidden",
                    format!(
                        "with a skip the hidden width ({}) must exceed the input width {}",
                        self.hidden,
                        self.input_dim()
                    ),
                );
            }
        }
        if !(0.0..1.0).contains(&self.dropout) {
            return bad("dropout", format!("dropout must be in [0, 1), got {}", self.dropout));
        }
        // Each size is bounded, but together they can still ask for tens of gigabytes (8192
        // wide, 64 deep: 4.3 billion parameters): checked before the parameters are allocated.
        meridian_mesh_core::memory::MemoryNeed::new(
            format!(
                "a network of {} parameters ({} hidden layers of {})",
                self.n_params(),
                self.layers,
                self.hidden
            ),
            "fewer or narrower hidden layers",
        )
        .array::<f32>(self.n_params() as u128)
        .check()?;
        Ok(())
    }

    /// The linear layers (hidden ones, then the output) and their parameter slots.
    pub fn layout(&self) -> Vec<LayerSlots> {
        let d_in = self.input_dim();
        let mut at = 0;
        let mut take = |n: usize| {
            at += n;
            at - n..at
        };
        let mut slots = Vec::with_capacity(self.layers + 1);
        for l in 0..=self.layers {
            let inputs = if l == 0 { d_in } else { self.hidden };
            let outputs = if l == self.layers {
                1
            } else if self.skip == Some(l + 1) {
                self.hidden - d_in
            } else {
                self.hidden
            };
            let weight = take(inputs * outputs);
            let bias = take(outputs);
            let scale = (self.weight_norm && l < self.layers).then(|| take(outputs));
            slots.push(LayerSlots { inputs, outputs, weight, bias, scale });
        }
        slots
    }

    /// Number of network parameters (latents not included).
    pub fn n_params(&self) -> usize {
        self.layout().last().map_or(0, |s| s.scale.as_ref().unwrap_or(&s.bias).end)
    }
}

/// The decoder's parameters: one flat vector in [`Architecture::layout`] order.
#[derive(Clone, Debug, PartialEq)]
pub struct Decoder {
    arch: Architecture,
    layout: Vec<LayerSlots>,
    params: Vec<f32>,
}

impl Decoder {
    /// PyTorch's default `nn.Linear` initialisation (weights and biases uniform in `±1/√in`),
    /// from a seeded PCG stream, except for the output layer's bias, which starts at 0; under
    /// weight normalisation `g = ‖v‖` so the initial weights are the same.
    ///
    /// Why the zero output bias: the clamped L1 loss has no gradient where the output is beyond
    /// ±δ, and at the start every output is close to that bias. PyTorch's `±1/√in` reaches 0.125
    /// for 64 hidden units, beyond DeepSDF's δ = 0.1: the demo's 6 × 64 network started at
    /// outputs 0.116 to 0.137 everywhere and its loss never moved.
    ///
    /// # Errors
    /// As [`Architecture::validate`].
    pub fn new(arch: &Architecture, seed: u64) -> Result<Self> {
        arch.validate()?;
        let layout = arch.layout();
        let mut params = vec![0.0f32; arch.n_params()];
        let mut rng = Pcg64::seed_from_u64(seed);
        let last = layout.len() - 1;
        for (l, s) in layout.iter().enumerate() {
            let bound = 1.0 / (s.inputs as f32).sqrt();
            for p in &mut params[s.weight.clone()] {
                *p = rng.random_range(-bound..bound);
            }
            for p in &mut params[s.bias.clone()] {
                *p = rng.random_range(-bound..bound);
            }
            if l == last {
                // Drawn and then cleared, so the other parameters are the ones drawn without it.
                params[s.bias.clone()].fill(0.0);
            }
            if let Some(g) = &s.scale {
                for i in 0..s.outputs {
                    let row = &params[s.weight.start + i * s.inputs..][..s.inputs];
                    params[g.start + i] = row.iter().map(|v| v * v).sum::<f32>().sqrt();
                }
            }
        }
        Ok(Self { arch: arch.clone(), layout, params })
    }

    /// A decoder from given parameters (e.g. loaded from a file).
    ///
    /// # Errors
    /// As [`Architecture::validate`], or a parameter count that does not match.
    pub fn from_params(arch: &Architecture, params: Vec<f32>) -> Result<Self> {
        arch.validate()?;
        if params.len() != arch.n_params() {
            return Err(NeuralSdfError::InvalidArgument(format!(
                "the architecture has {} parameters, {} were given",
                arch.n_params(),
                params.len()
            )));
        }
        Ok(Self { arch: arch.clone(), layout: arch.layout(), params })
    }

    /// The architecture.
    pub fn architecture(&self) -> &Architecture {
        &self.arch
    }

    /// The layer slots.
    pub fn layout(&self) -> &[LayerSlots] {
        &self.layout
    }

    /// The flat parameters.
    pub fn params(&self) -> &[f32] {
        &self.params
    }

    /// The flat parameters, mutable (the optimiser's view).
    pub fn params_mut(&mut self) -> &mut [f32] {
        &mut self.params
    }

    /// The weights the layers apply (`g·v/‖v‖` under weight normalisation, else the parameters),
    /// concatenated in layer order, and the norms `‖v_i‖` of every normalised row.
    pub fn effective_weights(&self) -> Weights {
        let mut w = Vec::with_capacity(self.params.len());
        let mut norms = Vec::new();
        for s in &self.layout {
            let v = &self.params[s.weight.clone()];
            match &s.scale {
                None => w.extend_from_slice(v),
                Some(g) => {
                    for (i, row) in v.chunks_exact(s.inputs).enumerate() {
                        let norm = row.iter().map(|x| x * x).sum::<f32>().sqrt();
                        let k = self.params[g.start + i] / norm;
                        w.extend(row.iter().map(|x| x * k));
                        norms.push(norm);
                    }
                }
            }
        }
        let mut offsets = Vec::with_capacity(self.layout.len());
        let mut at = 0;
        for s in &self.layout {
            offsets.push(at..at + s.inputs * s.outputs);
            at += s.inputs * s.outputs;
        }
        Weights { w, offsets, norms }
    }

    /// Turns the gradient with respect to the effective weights (in `grad`'s weight slots) into
    /// the gradient with respect to `v` and `g` under weight normalisation:
    /// `∂g_i = ∂W_i·v̂_i`, `∂v_i = (g_i/‖v_i‖)(∂W_i − ∂g_i v̂_i)`. A no-op without it.
    pub fn weight_norm_backward(&self, weights: &Weights, grad: &mut [f32]) {
        let mut row_at = 0;
        for s in &self.layout {
            let Some(g) = &s.scale else { continue };
            for i in 0..s.outputs {
                let norm = weights.norms[row_at + i];
                let v = &self.params[s.weight.start + i * s.inputs..][..s.inputs];
                let dw = &mut grad[s.weight.start + i * s.inputs..][..s.inputs];
                let dg = dw.iter().zip(v).map(|(d, x)| d * x).sum::<f32>() / norm;
                let k = self.params[g.start + i] / norm;
                for (d, x) in dw.iter_mut().zip(v) {
                    *d = k * (*d - dg * x / norm);
                }
                grad[g.start + i] = dg;
            }
            row_at += s.outputs;
        }
    }
}

/// Effective weights of a decoder for one optimisation step (see [`Decoder::effective_weights`]).
#[derive(Clone, Debug)]
pub struct Weights {
    w: Vec<f32>,
    offsets: Vec<Range<usize>>,
    norms: Vec<f32>,
}

impl Weights {
    fn layer(&self, l: usize) -> &[f32] {
        &self.w[self.offsets[l].clone()]
    }
}

/// Latent codes `N(0, σ²)` from a seeded stream (DeepSDF initialises with σ = 0.01).
pub fn init_latents(n_shapes: usize, latent_dim: usize, sigma: f32, seed: u64) -> Vec<f32> {
    let mut rng = Pcg64::new(seed as u128, 0xda3e_39cb_94b9_5bdb);
    let normal = Normal::new(0.0f32, sigma.max(0.0))
        .unwrap_or_else(|_| Normal::new(0.0, 0.0).expect("σ = 0 is valid"));
    (0..n_shapes * latent_dim).map(|_| normal.sample(&mut rng)).collect()
}

/// Buffers for one chunk of samples, reused between chunks and steps (no allocation in the
/// training loop).
#[derive(Clone, Debug, Default)]
pub struct Workspace {
    n: usize,
    /// `[n, input]`: the network inputs `[z, x]`.
    pub input: Vec<f32>,
    /// Per linear layer, its output after ReLU/dropout (tanh for the last), `[n, outputs]`.
    acts: Vec<Vec<f32>>,
    /// `[n, hidden]`: the skip layer's concatenated input.
    cat: Vec<f32>,
    grad_a: Vec<f32>,
    grad_b: Vec<f32>,
    /// `[n, input]`: the gradient with respect to the inputs after [`backward`].
    pub grad_input: Vec<f32>,
}

impl Workspace {
    /// Sizes the buffers for `n` samples (grows only).
    pub fn prepare(&mut self, arch: &Architecture, layout: &[LayerSlots], n: usize) {
        self.n = n;
        let d_in = arch.input_dim();
        self.input.resize(n * d_in, 0.0);
        self.acts.resize(layout.len(), Vec::new());
        for (a, s) in self.acts.iter_mut().zip(layout) {
            a.resize(n * s.outputs, 0.0);
        }
        self.cat.resize(if arch.skip.is_some() { n * arch.hidden } else { 0 }, 0.0);
        let width = arch.hidden.max(d_in);
        self.grad_a.resize(n * width, 0.0);
        self.grad_b.resize(n * width, 0.0);
        self.grad_input.resize(n * d_in, 0.0);
    }

    /// Samples in the prepared chunk.
    pub fn len(&self) -> usize {
        self.n
    }

    /// True when no samples are prepared.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// The network outputs of the chunk after [`forward`].
    pub fn output(&self) -> &[f32] {
        self.acts.last().map_or(&[], |a| &a[..self.n])
    }
}

fn col_major(a: &[f32], rows: usize, cols: usize) -> MatRef<'_, f32> {
    MatRef::from_column_major_slice(&a[..rows * cols], rows, cols)
}

fn col_major_mut(a: &mut [f32], rows: usize, cols: usize) -> MatMut<'_, f32> {
    MatMut::from_column_major_slice_mut(&mut a[..rows * cols], rows, cols)
}

/// Dropout masks: `None` in evaluation, else a seeded stream per chunk.
pub struct Dropout<'a> {
    /// Drop probability.
    pub p: f32,
    /// The chunk's random stream.
    pub rng: &'a mut Pcg64,
}

/// Forward pass of the chunk in `ws.input` (prepared for `ws.len()` samples).
pub fn forward(
    arch: &Architecture,
    layout: &[LayerSlots],
    params: &[f32],
    weights: &Weights,
    ws: &mut Workspace,
    mut dropout: Option<Dropout<'_>>,
) {
    let n = ws.n;
    let d_in = arch.input_dim();
    let last = layout.len() - 1;
    for (l, s) in layout.iter().enumerate() {
        let (before, rest) = ws.acts.split_at_mut(l);
        let out = &mut rest[0];
        let x: &[f32] = if l == 0 {
            &ws.input
        } else if arch.skip == Some(l) {
            let h = &before[l - 1];
            let hw = arch.hidden - d_in;
            for j in 0..n {
                ws.cat[j * arch.hidden..][..hw].copy_from_slice(&h[j * hw..][..hw]);
                ws.cat[j * arch.hidden + hw..][..d_in]
                    .copy_from_slice(&ws.input[j * d_in..][..d_in]);
            }
            &ws.cat
        } else {
            &before[l - 1]
        };
        let w = MatRef::from_row_major_slice(weights.layer(l), s.outputs, s.inputs);
        matmul(
            col_major_mut(out, s.outputs, n),
            Accum::Replace,
            w,
            col_major(x, s.inputs, n),
            1.0,
            Par::Seq,
        );
        let bias = &params[s.bias.clone()];
        for row in out[..n * s.outputs].chunks_exact_mut(s.outputs) {
            for (v, b) in row.iter_mut().zip(bias) {
                *v += b;
            }
            if l == last {
                for v in row.iter_mut() {
                    *v = v.tanh();
                }
            } else {
                for v in row.iter_mut() {
                    *v = v.max(0.0);
                }
                if let Some(d) = dropout.as_mut() {
                    let keep = 1.0 / (1.0 - d.p);
                    for v in row.iter_mut() {
                        *v = if d.rng.random::<f32>() < d.p { 0.0 } else { *v * keep };
                    }
                }
            }
        }
    }
}

/// Backward pass of the chunk after [`forward`], given `∂L/∂f` per sample: accumulates the
/// gradient of the effective weights and biases into `grad` (in the layout's slots; weight
/// normalisation is applied afterwards by [`Decoder::weight_norm_backward`]) when `grad` is
/// given, and leaves `∂L/∂[z, x]` in `ws.grad_input`.
pub fn backward(
    arch: &Architecture,
    layout: &[LayerSlots],
    weights: &Weights,
    ws: &mut Workspace,
    grad_output: &[f32],
    dropout_p: f32,
    mut grad: Option<&mut [f32]>,
) {
    let n = ws.n;
    let d_in = arch.input_dim();
    let last = layout.len() - 1;
    let keep = 1.0 / (1.0 - dropout_p);
    // ∂L/∂z of the output layer: tanh' = 1 − f².
    for ((g, f), d) in ws.grad_a[..n].iter_mut().zip(&ws.acts[last][..n]).zip(grad_output) {
        *g = d * (1.0 - f * f);
    }
    ws.grad_input[..n * d_in].fill(0.0);
    for l in (0..layout.len()).rev() {
        let s = &layout[l];
        let x: &[f32] = if l == 0 {
            &ws.input
        } else if arch.skip == Some(l) {
            &ws.cat
        } else {
            &ws.acts[l - 1]
        };
        let dz = col_major(&ws.grad_a, s.outputs, n);
        if let Some(grad) = grad.as_deref_mut() {
            matmul(
                MatMut::from_row_major_slice_mut(&mut grad[s.weight.clone()], s.outputs, s.inputs),
                Accum::Add,
                dz,
                col_major(x, s.inputs, n).transpose(),
                1.0,
                Par::Seq,
            );
            let gb = &mut grad[s.bias.clone()];
            for row in ws.grad_a[..n * s.outputs].chunks_exact(s.outputs) {
                for (b, d) in gb.iter_mut().zip(row) {
                    *b += d;
                }
            }
        }
        let w = MatRef::from_row_major_slice(weights.layer(l), s.outputs, s.inputs);
        matmul(
            col_major_mut(&mut ws.grad_b, s.inputs, n),
            Accum::Replace,
            w.transpose(),
            dz,
            1.0,
            Par::Seq,
        );
        // ws.grad_b now holds ∂L/∂x of layer l, `[n, inputs]`.
        if l == 0 {
            for (g, d) in ws.grad_input[..n * d_in].iter_mut().zip(&ws.grad_b[..n * d_in]) {
                *g += d;
            }
            break;
        }
        let prev = layout[l - 1].outputs;
        if arch.skip == Some(l) {
            let hw = arch.hidden - d_in;
            for j in 0..n {
                let src = &ws.grad_b[j * arch.hidden..][..arch.hidden];
                for (g, d) in ws.grad_input[j * d_in..][..d_in].iter_mut().zip(&src[hw..]) {
                    *g += d;
                }
                ws.grad_a[j * hw..][..hw].copy_from_slice(&src[..hw]);
            }
        } else {
            ws.grad_a[..n * prev].copy_from_slice(&ws.grad_b[..n * prev]);
        }
        // Through the ReLU (and dropout): an activation is positive iff it passed both.
        let a = &ws.acts[l - 1];
        let scale = if dropout_p > 0.0 { keep } else { 1.0 };
        for (g, v) in ws.grad_a[..n * prev].iter_mut().zip(&a[..n * prev]) {
            *g = if *v > 0.0 { *g * scale } else { 0.0 };
        }
    }
}

#[cfg(test)]
#[path = "network_tests.rs"]
mod tests;
