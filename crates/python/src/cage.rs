//! Cage deformation: `mean_value_coordinates` (Ju, Schaefer & Warren 2005, robust near the
//! cage faces), `harmonic_coordinates` (Joshi et al. 2007, on a grid) and `cage_deform`, on
//! `meridian_deformation::cage`.

use meridian_deformation::cage::{Cage, HarmonicCage, Outside, cage_deform as mvc_deform};
use meridian_mesh_core::TriMesh;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::convert;
use crate::errors::to_py;

/// A checked closed, outward cage from `CV`, `CF`.
fn cage(cv: &Bound<'_, PyAny>, cf: &Bound<'_, PyAny>) -> PyResult<Cage> {
    let mesh =
        TriMesh::new(convert::points(cv, "CV")?, convert::faces(cf, "CF")?).map_err(to_py)?;
    Cage::new(mesh).map_err(to_py)
}

fn outside(allow: bool) -> Outside {
    if allow { Outside::Allow } else { Outside::Refuse }
}

/// mean_value_coordinates(P, CV, CF, allow_outside=False) -> (k, #CV) float64
///
/// The 3-D mean value coordinates of the points `P` `(k, 3)` with respect to the closed
/// triangle cage `CV`, `CF` (outward faces): each row sums to one and reproduces linear
/// functions of the cage exactly. A point outside the cage raises `ValueError` naming it
/// unless `allow_outside` (the coordinates extend outside, but the user should know). libigl's
/// `mvc` is the 2-D polygon version.
///
/// >>> W = meridian.mean_value_coordinates(V, CV, CF)
/// >>> U = W @ CV_moved
#[pyfunction]
#[pyo3(signature = (p, cv, cf, allow_outside = false))]
pub fn mean_value_coordinates<'py>(
    py: Python<'py>,
    p: &Bound<'py, PyAny>,
    cv: &Bound<'py, PyAny>,
    cf: &Bound<'py, PyAny>,
    allow_outside: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let points = convert::points(p, "P")?;
    let cage = cage(cv, cf)?;
    let w = py
        .detach(|| {
            meridian_deformation::cage::mean_value_coordinates(
                &cage,
                &points,
                outside(allow_outside),
            )
        })
        .map_err(to_py)?;
    convert::mat_out(py, &w)
}

/// harmonic_coordinates(P, CV, CF, resolution=64, allow_outside=False) -> (k, #CV) float64
///
/// Harmonic coordinates of the points `P` with respect to the cage: one Laplace solve per cage
/// vertex on a `resolution`³ grid over the cage (4..=256), interpolated trilinearly. Smoother
/// than mean value coordinates inside concave cages; rows sum to one.
///
/// >>> W = meridian.harmonic_coordinates(V, CV, CF, resolution=64)
#[pyfunction]
#[pyo3(signature = (p, cv, cf, resolution = 64, allow_outside = false))]
pub fn harmonic_coordinates<'py>(
    py: Python<'py>,
    p: &Bound<'py, PyAny>,
    cv: &Bound<'py, PyAny>,
    cf: &Bound<'py, PyAny>,
    resolution: usize,
    allow_outside: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let points = convert::points(p, "P")?;
    let cage = cage(cv, cf)?;
    let w = py
        .detach(|| {
            HarmonicCage::new(&cage, resolution)?.coordinates(&points, outside(allow_outside))
        })
        .map_err(to_py)?;
    convert::mat_out(py, &w)
}

/// cage_deform(P, CV, CF, CV_deformed, method="mvc", resolution=64, allow_outside=False) -> U
///
/// Moves the points `P` `(k, 3)` (a mesh's vertices) with the cage: `CV` moved to
/// `CV_deformed` (one row per cage vertex). `method`: `"mvc"` (mean value coordinates,
/// evaluated per point without a dense matrix) or `"harmonic"` (on a `resolution`³ grid). As
/// `meridian deform MESH --cage CAGE --cage-to CAGE2`.
///
/// >>> U = meridian.cage_deform(V, CV, CF, CV2)
#[pyfunction]
#[pyo3(signature = (p, cv, cf, cv_deformed, method = "mvc", resolution = 64, allow_outside = false))]
#[allow(clippy::too_many_arguments)]
pub fn cage_deform<'py>(
    py: Python<'py>,
    p: &Bound<'py, PyAny>,
    cv: &Bound<'py, PyAny>,
    cf: &Bound<'py, PyAny>,
    cv_deformed: &Bound<'py, PyAny>,
    method: &str,
    resolution: usize,
    allow_outside: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let points = convert::points(p, "P")?;
    let cage = cage(cv, cf)?;
    let moved = convert::points(cv_deformed, "CV_deformed")?;
    let out = outside(allow_outside);
    let u = match method {
        "mvc" => py.detach(|| mvc_deform(&cage, &moved, &points, out)),
        "harmonic" => {
            py.detach(|| HarmonicCage::new(&cage, resolution)?.deform(&moved, &points, out))
        }
        other => {
            return Err(PyValueError::new_err(format!(
                "method: unknown {other:?}; use \"mvc\" or \"harmonic\""
            )));
        }
    }
    .map_err(to_py)?;
    convert::rows_out(py, &u)
}
