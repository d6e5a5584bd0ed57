//! Meridian's developer tasks as a library, so that each area adds its quantities and benchmark
//! cases with a few lines (see `docs/ARCHITECTURE.md`, "Validation and benchmarks").
#![allow(clippy::print_stdout)]

pub mod bench;
pub mod inputs;
pub mod layers;
pub mod npy;
pub mod python;
pub mod refs;
pub mod validate;
pub mod venv;

use std::path::PathBuf;

/// The workspace root (parent of `xtask/`).
pub fn workspace_root() -> PathBuf {
    let here = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    here.parent().map_or(here.clone(), PathBuf::from)
}
