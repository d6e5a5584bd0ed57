//! Meridian's Python bindings: the extension module `meridian`.
//!
//! NumPy arrays in and out, libigl's and potpourri3d's function names, Rust errors as Python
//! exceptions, the GIL released during every computation. Built with maturin
//! (`crates/python/pyproject.toml`); the Python-facing documentation, with the table mapping
//! libigl / potpourri3d / trimesh calls to these functions, is `docs/python.md` and the
//! module docstring. The bindings are tested from Python (`crates/python/tests`).

mod convert;
mod errors;
mod mesh_io;
mod operators;

use pyo3::prelude::*;

/// The module `meridian`: registers every function and class.
#[pymodule]
fn meridian(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_function(wrap_pyfunction!(mesh_io::read_triangle_mesh, m)?)?;
    m.add_function(wrap_pyfunction!(mesh_io::write_triangle_mesh, m)?)?;
    m.add_function(wrap_pyfunction!(mesh_io::topology, m)?)?;
    m.add_function(wrap_pyfunction!(operators::cotmatrix, m)?)?;
    m.add_function(wrap_pyfunction!(operators::massmatrix, m)?)?;
    m.add_function(wrap_pyfunction!(operators::grad, m)?)?;
    m.add_function(wrap_pyfunction!(operators::gaussian_curvature, m)?)?;
    m.add_function(wrap_pyfunction!(operators::principal_curvature, m)?)?;
    Ok(())
}
