//! The memory limit every computation checks before allocating (mesh-core's `memory`):
//! `set_max_memory` / `max_memory`, the Python spelling of the CLI's `--max-memory`.

use meridian_mesh_core::memory;
use pyo3::prelude::*;

/// How refusals tell a Python user to raise the limit.
pub const KNOB: &str = "meridian.set_max_memory(bytes)";

/// set_max_memory(bytes) -> None
///
/// Sets the process-wide memory limit, in bytes, that every computation whose allocation
/// grows with a number you chose (a grid resolution, a sample count, an octree depth) checks
/// before allocating; a request beyond it raises `ValueError` naming what needed the memory and
/// the parameter to lower. `0` restores the default: the memory the operating system reports as
/// available. The CLI's `--max-memory`.
///
/// >>> meridian.set_max_memory(8 << 30)
#[pyfunction]
pub fn set_max_memory(bytes: u64) {
    memory::set_limit(bytes);
}

/// max_memory() -> (int, str)
///
/// The current limit in bytes and where it comes from: `"set"` (by `set_max_memory`),
/// `"available"` (the operating system's available memory) or `"fallback"` (4 GiB, when that
/// cannot be read).
///
/// >>> limit, source = meridian.max_memory()
#[pyfunction]
pub fn max_memory() -> (u64, &'static str) {
    let l = memory::limit();
    let source = match l.source {
        memory::LimitSource::Set => "set",
        memory::LimitSource::Available => "available",
        memory::LimitSource::Fallback => "fallback",
    };
    (l.bytes, source)
}
