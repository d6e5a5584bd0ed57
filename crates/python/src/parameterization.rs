//! Flattening and harmonic interpolation: `harmonic` (libigl's, also the k-harmonic
//! deformation), `lscm`, `tutte`, `spectral_conformal`.

use meridian_deformation::{KHarmonic, KHarmonicParams};
use meridian_parameterization::{
    BoundaryShape, Weights, fixed_boundary, lscm_with_pins, spectral_conformal as spectral,
};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::convert;
use crate::errors::to_py;

/// harmonic(V, F, b, bc, k) -> W
///
/// The k-harmonic interpolation of the values `bc` `(len(b), d)` given at the vertices `b`:
/// `W` `(n, d)` minimises `∫‖Δᵏ W‖²` with `W[b] = bc`, with the cotangent Laplacian and the
/// Voronoi mass as libigl's `harmonic` builds them (`k` = 1 harmonic, 2 biharmonic, 3
/// triharmonic). With displacements as `bc` it is libigl's k-harmonic deformation; with the
/// identity as `bc` it gives harmonic coordinates. A 1-D `bc` gives a 1-D `W`.
///
/// >>> W = meridian.harmonic(V, F, b, bc, 2)
#[pyfunction]
#[pyo3(signature = (v, f, b, bc, k))]
pub fn harmonic<'py>(
    py: Python<'py>,
    v: &Bound<'py, PyAny>,
    f: &Bound<'py, PyAny>,
    b: &Bound<'py, PyAny>,
    bc: &Bound<'py, PyAny>,
    k: u32,
) -> PyResult<Bound<'py, PyAny>> {
    let mesh = convert::mesh(v, f)?;
    let handles = convert::indices(b, "b", Some(mesh.n_vertices()))?;
    let one_d: usize = py.import("numpy")?.call_method1("ndim", (bc,))?.extract()?;
    let values = convert::matrix(bc, "bc", Some(handles.len()))?;
    let w = py
        .detach(|| {
            KHarmonic::new(&mesh, &handles, &KHarmonicParams::with_k(k))?
                .interpolate(values.as_ref())
        })
        .map_err(to_py)?;
    if one_d == 1 {
        return Ok(convert::vec_out(py, (0..w.nrows()).map(|i| w[(i, 0)]).collect()));
    }
    convert::mat_out(py, &w)
}

/// lscm(V, F, b=None, bc=None) -> (n, 2) float64
///
/// Least-squares conformal map (Lévy et al. 2002) of a disk-like mesh, with the vertices `b`
/// pinned at `bc` `(len(b), 2)` (at least two). Without pins, two far-apart boundary vertices
/// are pinned. libigl's `lscm` returns the same map for the same pins.
///
/// >>> UV = meridian.lscm(V, F, np.array([0, 10]), np.array([[0., 0.], [1., 0.]]))
#[pyfunction]
#[pyo3(signature = (v, f, b = None, bc = None))]
pub fn lscm<'py>(
    py: Python<'py>,
    v: &Bound<'py, PyAny>,
    f: &Bound<'py, PyAny>,
    b: Option<&Bound<'py, PyAny>>,
    bc: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let mesh = convert::mesh(v, f)?;
    let pins = match (b, bc) {
        (Some(b), Some(bc)) if !b.is_none() && !bc.is_none() => {
            let idx = convert::indices(b, "b", Some(mesh.n_vertices()))?;
            let pos = convert::matrix(bc, "bc", Some(idx.len()))?;
            if pos.ncols() != 2 {
                return Err(PyValueError::new_err("bc: expected shape (len(b), 2)"));
            }
            Some(
                idx.iter()
                    .enumerate()
                    .map(|(r, &i)| (i, [pos[(r, 0)], pos[(r, 1)]]))
                    .collect::<Vec<_>>(),
            )
        }
        (None, None) => None,
        (Some(b), Some(bc)) if b.is_none() && bc.is_none() => None,
        _ => return Err(PyValueError::new_err("lscm: give both b and bc, or neither")),
    };
    let uv = py
        .detach(|| match &pins {
            Some(p) => lscm_with_pins(&mesh, p),
            None => meridian_parameterization::lscm(&mesh),
        })
        .map_err(to_py)?;
    convert::rows_out(py, &uv)
}

/// tutte(V, F, weights="uniform") -> (n, 2) float64
///
/// Tutte's embedding: the boundary on the unit circle (by arc length), every interior vertex
/// the weighted mean of its neighbours: `"uniform"` (Tutte's barycentric map, libigl's
/// `harmonic(F, b, bc, 1)`), `"cotangent"` (the discrete harmonic map) or `"mean_value"`
/// (Floater's, bijective). A mesh of several disks lays them side by side.
///
/// >>> UV = meridian.tutte(V, F)
#[pyfunction]
#[pyo3(signature = (v, f, weights = "uniform"))]
pub fn tutte<'py>(
    py: Python<'py>,
    v: &Bound<'py, PyAny>,
    f: &Bound<'py, PyAny>,
    weights: &str,
) -> PyResult<Bound<'py, PyAny>> {
    let weights = match weights {
        "uniform" => Weights::Uniform,
        "cotangent" => Weights::Cotangent,
        "mean_value" => Weights::MeanValue,
        other => {
            return Err(PyValueError::new_err(format!(
                "weights: unknown {other:?}; use \"uniform\", \"cotangent\" or \"mean_value\""
            )));
        }
    };
    let mesh = convert::mesh(v, f)?;
    let uv = py.detach(|| fixed_boundary(&mesh, weights, &BoundaryShape::Circle)).map_err(to_py)?;
    convert::rows_out(py, &uv)
}

/// spectral_conformal(V, F) -> (n, 2) float64
///
/// The spectral conformal map (Mullen et al. 2008): free boundary, no pins, the conformal
/// energy's smallest non-trivial generalised eigenvector.
///
/// >>> UV = meridian.spectral_conformal(V, F)
#[pyfunction]
#[pyo3(signature = (v, f))]
pub fn spectral_conformal<'py>(
    py: Python<'py>,
    v: &Bound<'py, PyAny>,
    f: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let mesh = convert::mesh(v, f)?;
    let uv = py.detach(|| spectral(&mesh)).map_err(to_py)?;
    convert::rows_out(py, &uv)
}
