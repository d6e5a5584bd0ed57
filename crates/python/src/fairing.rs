//! Fairing and smoothing: `fair` (every method of `meridian fair`) and `smooth` (trimesh's
//! `smoothing.filter_laplacian`).

use meridian_fairing::descent::EnergyFairingParams;
use meridian_fairing::implicit::ImplicitParams;
use meridian_fairing::method::{Method, fair as fair_mesh};
use meridian_fairing::smoothing::{LaplacianSmoothingParams, TaubinParams};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::convert;
use crate::errors::to_py;

/// fair(V, F, method="taubin", iterations=None) -> (n, 3) float64
///
/// Denoises the mesh and returns the new positions (the faces are unchanged). `method`:
/// `"taubin"` (λ|μ smoothing, volume kept within a fraction of a percent; the CLI's default),
/// `"energy"` (the three-term energy by gradient descent), `"implicit"` (backward Euler on the
/// cotangent Laplacian, Desbrun et al. 1999) or `"laplacian"` (explicit umbrella steps).
/// `iterations` overrides the method's default count (Taubin 10 pairs, energy 100 steps at
/// most, implicit 1 step, Laplacian 10 steps).
///
/// >>> V2 = meridian.fair(V, F, method="implicit")
#[pyfunction]
#[pyo3(signature = (v, f, method = "taubin", iterations = None))]
pub fn fair<'py>(
    py: Python<'py>,
    v: &Bound<'py, PyAny>,
    f: &Bound<'py, PyAny>,
    method: &str,
    iterations: Option<usize>,
) -> PyResult<Bound<'py, PyAny>> {
    let method = match method {
        "taubin" => {
            let mut p = TaubinParams::default();
            p.iterations = iterations.unwrap_or(p.iterations);
            Method::Taubin(p)
        }
        "laplacian" => {
            let mut p = LaplacianSmoothingParams::default();
            p.iterations = iterations.unwrap_or(p.iterations);
            Method::Laplacian(p)
        }
        "implicit" => {
            let mut p = ImplicitParams::default();
            p.iterations = iterations.unwrap_or(p.iterations);
            Method::Implicit(p)
        }
        "energy" => {
            let mut p = EnergyFairingParams::default();
            p.stop.max_iterations = iterations.unwrap_or(p.stop.max_iterations);
            Method::Energy(p)
        }
        other => {
            return Err(PyValueError::new_err(format!(
                "method: unknown {other:?}; use \"taubin\", \"energy\", \"implicit\" or \"laplacian\""
            )));
        }
    };
    let mesh = convert::mesh(v, f)?;
    let out = py.detach(|| fair_mesh(&mesh, &method)).map_err(to_py)?;
    convert::rows_out(py, out.mesh.positions())
}

/// smooth(V, F, lamb=0.5, iterations=10, volume_constraint=True) -> (n, 3) float64
///
/// Explicit Laplacian (umbrella) smoothing, `x ← x + λ (mean of neighbours − x)`, as trimesh's
/// `smoothing.filter_laplacian`; with `volume_constraint` the result is rescaled about the
/// origin to the input's volume, as trimesh does. `lamb` must be in (0, 1].
///
/// >>> V2 = meridian.smooth(V, F, iterations=5)
#[pyfunction]
#[pyo3(signature = (v, f, lamb = 0.5, iterations = 10, volume_constraint = true))]
pub fn smooth<'py>(
    py: Python<'py>,
    v: &Bound<'py, PyAny>,
    f: &Bound<'py, PyAny>,
    lamb: f64,
    iterations: usize,
    volume_constraint: bool,
) -> PyResult<Bound<'py, PyAny>> {
    use meridian_fairing::smoothing::VolumeRescale;
    let params = LaplacianSmoothingParams {
        lambda: lamb,
        iterations,
        volume: if volume_constraint { VolumeRescale::AboutOrigin } else { VolumeRescale::Off },
        ..Default::default()
    };
    let mesh = convert::mesh(v, f)?;
    let out = py
        .detach(|| meridian_fairing::smoothing::laplacian_smoothing(&mesh, &params))
        .map_err(to_py)?;
    convert::rows_out(py, out.positions())
}
