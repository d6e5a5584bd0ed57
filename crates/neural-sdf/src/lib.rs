//! # meridian-neural-sdf
//!
//! DeepSDF on the CPU: one auto-decoder network learns the signed distance of several shapes at
//! once, each with its own latent code; codes are interpolated, every step is extracted with
//! marching cubes and its topology measured exactly (χ, genus, components, boundary loops), and
//! paths between two codes that keep the genus at every sampled step are searched for.
//!
//! - [`data`]: shapes normalised together, blue-noise surface samples, jittered and uniform
//!   samples with the spatial layer's signed distance, shuffled, stored as `.npy`;
//! - [`network`]: the decoder (the original project's 8 × 124 ReLU network with a skip, or any
//!   size), forward and backward by hand over faer's dense products;
//! - [`train`]: clamped L1 + latent regulariser, Adam with two learning rates, deterministic for
//!   any thread count; [`infer`]: a new shape's code with the network frozen;
//! - [`model`]: safetensors files plus a JSON of the settings;
//! - [`extract`]: grid evaluation (coarse to fine), marching cubes, Chamfer distance;
//! - [`interpolate`] and [`path`]: topology along straight interpolations, genus-keeping paths.
//!
//! The short run of `meridian demo` (a torus and a cup-like solid) is a test fixture in the
//! `testing` module behind the `testing` feature, not part of the library API.
//!
//! ```
//! use meridian_mesh_core::shapes;
//! use meridian_neural_sdf::{data, model::Model, network::Architecture, train};
//! let meshes = [shapes::icosphere(2)?, shapes::torus(1.0, 0.4, 24, 12)?];
//! let names = ["sphere".to_string(), "torus".to_string()];
//! let dp = data::DataParams { radius: 0.15, ..Default::default() };
//! let samples = data::build(&meshes, &names, &dp, 1 << 20)?;
//! let arch = Architecture { latent_dim: 4, hidden: 24, layers: 4, skip: Some(2), ..Default::default() };
//! let tp = train::TrainParams { epochs: 5, batch_size: 2048, ..Default::default() };
//! let mut model = Model::new(&arch, samples.shapes.clone(), &tp, &dp)?;
//! let losses = train::train(&mut model, &samples, &tp, |_| {})?;
//! assert!(losses[4] < losses[0]);
//! let sdf = model.evaluate(model.latent(0)?, &[[0.0, 0.0, 0.0]])?;
//! assert_eq!(sdf.len(), 1);
//! # Ok::<(), meridian_neural_sdf::NeuralSdfError>(())
//! ```

pub mod data;
pub mod error;
pub mod extract;
pub mod infer;
pub mod interpolate;
pub mod model;
pub mod network;
pub mod path;
#[cfg(any(test, feature = "testing"))]
pub mod testing;
pub mod train;

pub use error::{NeuralSdfError, Result};
