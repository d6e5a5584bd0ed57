//! A trained auto-decoder: the decoder, one latent code per shape, what the shapes were, and
//! its files (`MODEL.safetensors` with the tensors, `MODEL.json` with the settings).
//!
//! Tensor names follow PyTorch's `state_dict` of a stack of `nn.Linear`: `l{i}.weight` `[out, in]`
//! (the direction `v` under weight normalisation), `l{i}.bias` `[out]`, `l{i}.weight_g` `[out]`
//! under weight normalisation, and `latents` `[shapes, latent]`, all `F32`. The safetensors
//! metadata repeats the architecture, so a settings file of another model is refused.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use rayon::prelude::*;
use safetensors::tensor::{Dtype, SafeTensors, TensorView};
use serde::{Deserialize, Serialize};

use crate::data::{DataParams, ShapeInfo};
use crate::error::{NeuralSdfError, Result};
use crate::network::{self, Architecture, Decoder, Workspace, init_latents};
use crate::train::TrainParams;

/// Samples per forward call when evaluating.
pub const EVAL_CHUNK: usize = 1024;

/// A decoder with its latent codes.
#[derive(Clone, Debug, PartialEq)]
pub struct Model {
    /// The network.
    pub decoder: Decoder,
    /// `[shapes, latent]` codes, row-major.
    pub latents: Vec<f32>,
    /// What each shape is.
    pub shapes: Vec<ShapeInfo>,
    /// The settings the model was trained with (recorded in its JSON).
    pub settings: Settings,
}

/// The JSON beside a model's tensors.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Settings {
    /// Always `meridian-neural-sdf`.
    pub format: String,
    /// Format version (1).
    pub version: u32,
    /// The network.
    pub architecture: Architecture,
    /// The training settings.
    pub train: TrainParams,
    /// The sampling settings.
    pub data: DataParams,
    /// The shapes, in latent order.
    pub shapes: Vec<ShapeInfo>,
    /// Mean loss per epoch of the run that produced the model.
    pub losses: Vec<f64>,
}

const FORMAT: &str = "meridian-neural-sdf";

impl Model {
    /// A fresh model: initial weights from `train.seed`, codes `N(0, latent_sigma²)`.
    ///
    /// # Errors
    /// As [`Architecture::validate`]; no shapes.
    pub fn new(
        arch: &Architecture,
        shapes: Vec<ShapeInfo>,
        train: &TrainParams,
        data: &DataParams,
    ) -> Result<Self> {
        if shapes.is_empty() {
            return Err(NeuralSdfError::InvalidArgument("a model needs at least one shape".into()));
        }
        let decoder = Decoder::new(arch, train.seed)?;
        let latents = init_latents(shapes.len(), arch.latent_dim, train.latent_sigma, train.seed);
        let settings = Settings {
            format: FORMAT.into(),
            version: 1,
            architecture: arch.clone(),
            train: train.clone(),
            data: data.clone(),
            shapes: shapes.clone(),
            losses: Vec::new(),
        };
        Ok(Self { decoder, latents, shapes, settings })
    }

    /// Number of shapes (latent codes).
    pub fn n_shapes(&self) -> usize {
        self.shapes.len()
    }

    /// Latent size.
    pub fn latent_dim(&self) -> usize {
        self.decoder.architecture().latent_dim
    }

    /// The code of shape `i`.
    ///
    /// # Errors
    /// [`NeuralSdfError::ShapeOutOfRange`].
    pub fn latent(&self, i: usize) -> Result<&[f32]> {
        if i >= self.n_shapes() {
            return Err(NeuralSdfError::ShapeOutOfRange { index: i, count: self.n_shapes() });
        }
        let d = self.latent_dim();
        Ok(&self.latents[i * d..][..d])
    }

    /// The network's signed distance for code `z` at every point, in parallel over chunks of
    /// [`EVAL_CHUNK`] points, in input order.
    ///
    /// # Errors
    /// [`NeuralSdfError::InvalidArgument`] for a code of the wrong size.
    pub fn evaluate(&self, z: &[f32], points: &[[f32; 3]]) -> Result<Vec<f32>> {
        let mut out = vec![0.0; points.len()];
        self.evaluate_into(z, points, &mut out)?;
        Ok(out)
    }

    /// [`Model::evaluate`] into a given buffer (`out.len() == points.len()`).
    ///
    /// # Errors
    /// As [`Model::evaluate`].
    pub fn evaluate_into(&self, z: &[f32], points: &[[f32; 3]], out: &mut [f32]) -> Result<()> {
        let arch = self.decoder.architecture();
        if z.len() != arch.latent_dim || out.len() != points.len() {
            return Err(NeuralSdfError::InvalidArgument(format!(
                "a code of {} values and {} outputs for {} points; the model wants {} values",
                z.len(),
                out.len(),
                points.len(),
                arch.latent_dim
            )));
        }
        let weights = self.decoder.effective_weights();
        let d = arch.latent_dim;
        let d_in = arch.input_dim();
        out.par_chunks_mut(EVAL_CHUNK).zip(points.par_chunks(EVAL_CHUNK)).for_each_init(
            Workspace::default,
            |ws, (o, p)| {
                ws.prepare(arch, self.decoder.layout(), p.len());
                for (j, x) in p.iter().enumerate() {
                    let row = &mut ws.input[j * d_in..][..d_in];
                    row[..d].copy_from_slice(z);
                    row[d..].copy_from_slice(x);
                }
                network::forward(
                    arch,
                    self.decoder.layout(),
                    self.decoder.params(),
                    &weights,
                    ws,
                    None,
                );
                o.copy_from_slice(ws.output());
            },
        );
        Ok(())
    }

    /// The settings file beside a model file: `MODEL.json` for `MODEL.safetensors`.
    pub fn settings_path(path: &Path) -> PathBuf {
        path.with_extension("json")
    }

    /// Writes `path` (safetensors) and its settings JSON.
    ///
    /// # Errors
    /// [`NeuralSdfError::Io`].
    pub fn save(&self, path: &Path) -> Result<()> {
        let arch = self.decoder.architecture();
        let params = self.decoder.params();
        let mut tensors: Vec<(String, Vec<usize>, &[f32])> = Vec::new();
        for (l, s) in self.decoder.layout().iter().enumerate() {
            tensors.push((
                format!("l{l}.weight"),
                vec![s.outputs, s.inputs],
                &params[s.weight.clone()],
            ));
            tensors.push((format!("l{l}.bias"), vec![s.outputs], &params[s.bias.clone()]));
            if let Some(g) = &s.scale {
                tensors.push((format!("l{l}.weight_g"), vec![s.outputs], &params[g.clone()]));
            }
        }
        tensors.push(("latents".into(), vec![self.n_shapes(), arch.latent_dim], &self.latents));
        let bytes: Vec<(String, Vec<usize>, Vec<u8>)> = tensors
            .into_iter()
            .map(|(name, shape, v)| (name, shape, v.iter().flat_map(|x| x.to_le_bytes()).collect()))
            .collect();
        let views = bytes
            .iter()
            .map(|(name, shape, b)| {
                TensorView::new(Dtype::F32, shape.clone(), b).map(|v| (name.clone(), v))
            })
            .collect::<std::result::Result<Vec<_>, _>>()
            .map_err(|e| NeuralSdfError::InvalidArgument(format!("cannot build a tensor: {e}")))?;
        let meta = HashMap::from([
            ("format".to_string(), FORMAT.to_string()),
            ("architecture".to_string(), to_json(arch)?),
        ]);
        let buf = safetensors::serialize(views, Some(meta))
            .map_err(|e| NeuralSdfError::InvalidArgument(format!("cannot serialise: {e}")))?;
        write(path, &buf)?;
        let mut settings = self.settings.clone();
        settings.architecture = arch.clone();
        settings.shapes = self.shapes.clone();
        write(&Self::settings_path(path), to_json(&settings)?.as_bytes())
    }

    /// Reads a model written by [`Model::save`].
    ///
    /// # Errors
    /// [`NeuralSdfError::Io`]; [`NeuralSdfError::BadFile`] for a truncated or malformed file, a
    /// missing tensor, or tensors of another architecture than the settings say.
    pub fn load(path: &Path) -> Result<Self> {
        let json_path = Self::settings_path(path);
        let text = std::fs::read_to_string(&json_path)
            .map_err(|source| NeuralSdfError::Io { path: json_path.clone(), source })?;
        let settings: Settings =
            serde_json::from_str(&text).map_err(|e| NeuralSdfError::BadFile {
                path: json_path.clone(),
                reason: format!("not a model settings file: {e}"),
            })?;
        let bad = |reason: String| NeuralSdfError::BadFile { path: path.to_path_buf(), reason };
        if settings.format != FORMAT || settings.version != 1 {
            return Err(NeuralSdfError::BadFile {
                path: json_path,
                reason: format!(
                    "format {} version {}, expected {FORMAT} version 1",
                    settings.format, settings.version
                ),
            });
        }
        let arch = settings.architecture.clone();
        arch.validate().map_err(|e| bad(format!("the settings' architecture: {e}")))?;
        let buf = std::fs::read(path)
            .map_err(|source| NeuralSdfError::Io { path: path.to_path_buf(), source })?;
        let (_, meta) = SafeTensors::read_metadata(&buf)
            .map_err(|e| bad(format!("truncated or not a safetensors file ({e})")))?;
        let st = SafeTensors::deserialize(&buf)
            .map_err(|e| bad(format!("truncated or not a safetensors file ({e})")))?;
        let stored_arch = meta
            .metadata()
            .as_ref()
            .and_then(|m| m.get("architecture"))
            .and_then(|a| serde_json::from_str::<Architecture>(a).ok());
        if stored_arch.as_ref() != Some(&arch) {
            return Err(bad(format!(
                "its architecture {stored_arch:?} is not the one of {} ({arch:?}): the two files \
                 are of different models",
                json_path.display()
            )));
        }
        let layout = arch.layout();
        let mut params = vec![0.0f32; arch.n_params()];
        let read = |name: &str, shape: &[usize], out: &mut [f32]| -> Result<()> {
            let t = st.tensor(name).map_err(|_| bad(format!("tensor {name} is missing")))?;
            if t.dtype() != Dtype::F32 || t.shape() != shape {
                return Err(bad(format!(
                    "tensor {name} is {:?} {:?}, the architecture wants F32 {shape:?}: the file is \
                     of another architecture",
                    t.dtype(),
                    t.shape()
                )));
            }
            for (o, b) in out.iter_mut().zip(t.data().chunks_exact(4)) {
                *o = f32::from_le_bytes([b[0], b[1], b[2], b[3]]);
            }
            Ok(())
        };
        for (l, s) in layout.iter().enumerate() {
            read(&format!("l{l}.weight"), &[s.outputs, s.inputs], &mut params[s.weight.clone()])?;
            read(&format!("l{l}.bias"), &[s.outputs], &mut params[s.bias.clone()])?;
            if let Some(g) = &s.scale {
                read(&format!("l{l}.weight_g"), &[s.outputs], &mut params[g.clone()])?;
            }
        }
        let n_shapes = settings.shapes.len();
        let mut latents = vec![0.0f32; n_shapes * arch.latent_dim];
        read("latents", &[n_shapes, arch.latent_dim], &mut latents)?;
        if n_shapes == 0 {
            return Err(bad("the model has no shapes".into()));
        }
        let expected = layout.len() * 2 + layout.iter().filter(|s| s.scale.is_some()).count() + 1;
        if st.len() != expected {
            return Err(bad(format!(
                "{} tensors, the architecture has {expected}: the file is of another architecture",
                st.len()
            )));
        }
        let decoder = Decoder::from_params(&arch, params)?;
        Ok(Self { decoder, latents, shapes: settings.shapes.clone(), settings })
    }
}

fn to_json<T: Serialize>(v: &T) -> Result<String> {
    serde_json::to_string_pretty(v)
        .map_err(|e| NeuralSdfError::InvalidArgument(format!("cannot serialise settings: {e}")))
}

fn write(path: &Path, bytes: &[u8]) -> Result<()> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)
            .map_err(|source| NeuralSdfError::Io { path: dir.to_path_buf(), source })?;
    }
    std::fs::write(path, bytes)
        .map_err(|source| NeuralSdfError::Io { path: path.to_path_buf(), source })
}

#[cfg(test)]
#[path = "model_tests.rs"]
mod tests;
