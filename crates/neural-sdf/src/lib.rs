//! # meridian-neural-sdf
//!
//! DeepSDF on the CPU: one auto-decoder network learns the signed distance of several shapes at
//! once, each with its own latent code; codes are interpolated, every step is extracted with
//! marching cubes and its topology measured exactly (χ, genus, components, boundary loops), and
//! paths between two codes that keep the genus at every sampled step are searched for.

pub mod data;
pub mod error;
pub mod model;
pub mod network;
pub mod train;

pub use error::{NeuralSdfError, Result};
