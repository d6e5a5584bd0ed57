//! Meridian's Python bindings: the extension module `meridian`.
//!
//! NumPy arrays in and out, libigl's and potpourri3d's function names, Rust errors as Python
//! exceptions, the GIL released during every computation. Built with maturin
//! (`crates/python/pyproject.toml`); the Python-facing documentation, with the table mapping
//! libigl / potpourri3d / trimesh calls to these functions, is `docs/python.md` and the
//! module docstring. The bindings are tested from Python (`crates/python/tests`).

mod cage;
mod convert;
mod deformation;
mod errors;
mod fairing;
mod geodesics;
mod memory;
mod mesh_io;
mod neural_sdf;
mod operators;
mod parameterization;
mod reconstruction;
mod registration;
mod remeshing;
mod skinning;
mod spatial;

use pyo3::prelude::*;

// The Python module's docstring is the bindings' README (install, arrays, errors, threads, the
// table from libigl/potpourri3d/trimesh names to Meridian's), so `help(meridian)` shows it.
#[doc = include_str!("../README.md")]
#[pymodule]
fn meridian(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    // Memory refusals name this module's way of raising the limit, not the CLI's option.
    meridian_mesh_core::memory::set_limit_knob(memory::KNOB);
    m.add_function(wrap_pyfunction!(memory::set_max_memory, m)?)?;
    m.add_function(wrap_pyfunction!(memory::max_memory, m)?)?;
    m.add_function(wrap_pyfunction!(mesh_io::read_triangle_mesh, m)?)?;
    m.add_function(wrap_pyfunction!(mesh_io::write_triangle_mesh, m)?)?;
    m.add_function(wrap_pyfunction!(mesh_io::topology, m)?)?;
    m.add_function(wrap_pyfunction!(operators::cotmatrix, m)?)?;
    m.add_function(wrap_pyfunction!(operators::massmatrix, m)?)?;
    m.add_function(wrap_pyfunction!(operators::grad, m)?)?;
    m.add_function(wrap_pyfunction!(operators::gaussian_curvature, m)?)?;
    m.add_function(wrap_pyfunction!(operators::principal_curvature, m)?)?;
    m.add_class::<geodesics::HeatMethodDistanceSolver>()?;
    // potpourri3d's name for the same class, so switching is a rename of the module only.
    m.add("MeshHeatMethodDistanceSolver", m.getattr("HeatMethodDistanceSolver")?)?;
    m.add_function(wrap_pyfunction!(geodesics::exact_geodesic, m)?)?;
    m.add_function(wrap_pyfunction!(spatial::signed_distance, m)?)?;
    m.add_function(wrap_pyfunction!(spatial::winding_number, m)?)?;
    m.add_function(wrap_pyfunction!(spatial::fast_winding_number, m)?)?;
    m.add_function(wrap_pyfunction!(spatial::sample_surface, m)?)?;
    m.add_function(wrap_pyfunction!(registration::icp, m)?)?;
    m.add_function(wrap_pyfunction!(parameterization::harmonic, m)?)?;
    m.add_function(wrap_pyfunction!(parameterization::lscm, m)?)?;
    m.add_function(wrap_pyfunction!(parameterization::tutte, m)?)?;
    m.add_function(wrap_pyfunction!(parameterization::spectral_conformal, m)?)?;
    m.add_function(wrap_pyfunction!(fairing::fair, m)?)?;
    m.add_function(wrap_pyfunction!(fairing::smooth, m)?)?;
    m.add_class::<deformation::Arap>()?;
    m.add_class::<deformation::KHarmonicSolver>()?;
    m.add_function(wrap_pyfunction!(deformation::biharmonic_coordinates, m)?)?;
    m.add_function(wrap_pyfunction!(cage::mean_value_coordinates, m)?)?;
    m.add_function(wrap_pyfunction!(cage::harmonic_coordinates, m)?)?;
    m.add_function(wrap_pyfunction!(cage::cage_deform, m)?)?;
    m.add_function(wrap_pyfunction!(skinning::read_tgf, m)?)?;
    m.add_function(wrap_pyfunction!(skinning::boundary_conditions, m)?)?;
    m.add_function(wrap_pyfunction!(skinning::bbw, m)?)?;
    m.add_function(wrap_pyfunction!(skinning::lbs_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(skinning::skin, m)?)?;
    m.add_function(wrap_pyfunction!(reconstruction::estimate_normals, m)?)?;
    m.add_function(wrap_pyfunction!(reconstruction::orient_normals, m)?)?;
    m.add_function(wrap_pyfunction!(reconstruction::poisson_reconstruction, m)?)?;
    m.add_function(wrap_pyfunction!(reconstruction::trim_by_density, m)?)?;
    m.add_function(wrap_pyfunction!(remeshing::decimate, m)?)?;
    m.add_function(wrap_pyfunction!(remeshing::remesh, m)?)?;
    m.add_function(wrap_pyfunction!(remeshing::fill_holes, m)?)?;
    m.add_class::<remeshing::Progressive>()?;
    m.add_function(wrap_pyfunction!(neural_sdf::sdf_samples, m)?)?;
    m.add_class::<neural_sdf::SdfModel>()?;
    Ok(())
}
