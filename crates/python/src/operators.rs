//! Discrete operators and curvature: `cotmatrix`, `massmatrix`, `grad`,
//! `gaussian_curvature`, `principal_curvature` (libigl's names, signs and layouts).

use meridian_operators::curvature::{PrincipalParams, angle_defect, principal_curvatures};
use meridian_operators::gradient::gradient_matrix;
use meridian_operators::laplacian::cotan_laplacian;
use meridian_operators::mass::{MassKind, full_mass_matrix, mass_matrix};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::convert;
use crate::errors::to_py;

/// cotmatrix(V, F) -> scipy.sparse.csc_matrix
///
/// The `(n, n)` cotangent Laplacian with libigl's sign: `L_ij = ½(cot α + cot β)`,
/// `L_ii = −Σ_j L_ij` (negative semi-definite). Raises `ValueError` on zero-area faces.
///
/// >>> L = meridian.cotmatrix(V, F)
#[pyfunction]
#[pyo3(signature = (v, f))]
pub fn cotmatrix<'py>(
    py: Python<'py>,
    v: &Bound<'py, PyAny>,
    f: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let mesh = convert::mesh(v, f)?;
    let l = py.detach(|| cotan_laplacian(&mesh)).map_err(to_py)?;
    convert::csc_out(py, l)
}

/// The mass-matrix kind from a string (`"voronoi"`, `"barycentric"`, `"full"`, `"default"`)
/// or a libigl `MassMatrixType` (read by its name).
fn mass_kind(t: Option<&Bound<'_, PyAny>>) -> PyResult<Option<MassKind>> {
    let Some(t) = t else { return Ok(Some(MassKind::Voronoi)) };
    let name: String = match t.extract::<String>() {
        Ok(s) => s,
        Err(_) => t.getattr("name").and_then(|n| n.extract()).map_err(|_| {
            PyValueError::new_err("massmatrix: type must be a string such as \"voronoi\"")
        })?,
    };
    let name = name.to_ascii_lowercase();
    match name.trim_start_matches("massmatrix_type_") {
        "voronoi" | "default" => Ok(Some(MassKind::Voronoi)),
        "barycentric" => Ok(Some(MassKind::Barycentric)),
        "full" => Ok(None),
        other => Err(PyValueError::new_err(format!(
            "massmatrix: unknown type {other:?}; use \"voronoi\" (default), \"barycentric\" or \"full\""
        ))),
    }
}

/// massmatrix(V, F, type="voronoi") -> scipy.sparse.csc_matrix
///
/// The `(n, n)` mass matrix: lumped mixed-Voronoi areas (libigl's default), lumped
/// barycentric areas (`type="barycentric"`) or the full linear-FEM matrix (`type="full"`).
/// libigl's `MassMatrixType` values are accepted too.
///
/// >>> M = meridian.massmatrix(V, F, type="barycentric")
#[pyfunction]
#[pyo3(signature = (v, f, r#type = None))]
pub fn massmatrix<'py>(
    py: Python<'py>,
    v: &Bound<'py, PyAny>,
    f: &Bound<'py, PyAny>,
    r#type: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let kind = mass_kind(r#type)?;
    let mesh = convert::mesh(v, f)?;
    let m = py
        .detach(|| match kind {
            Some(k) => mass_matrix(&mesh, k),
            None => full_mass_matrix(&mesh),
        })
        .map_err(to_py)?;
    convert::csc_out(py, m)
}

/// grad(V, F) -> scipy.sparse.csc_matrix
///
/// The `(3m, n)` gradient of piecewise-linear functions, rows blocked by coordinate as
/// libigl's `grad` (all x components, then y, then z): `(G @ u).reshape(3, m).T` is the
/// per-face gradient. Raises `ValueError` on zero-area faces.
///
/// >>> G = meridian.grad(V, F)
#[pyfunction]
#[pyo3(signature = (v, f))]
pub fn grad<'py>(
    py: Python<'py>,
    v: &Bound<'py, PyAny>,
    f: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let mesh = convert::mesh(v, f)?;
    let g = py.detach(|| gradient_matrix(&mesh)).map_err(to_py)?;
    convert::csc_out(py, g)
}

/// gaussian_curvature(V, F) -> (n,) float64
///
/// The angle defect `2π − Σθ` at every vertex (libigl's `gaussian_curvature`: integrated,
/// not divided by area; boundary vertices get `π` plus their geodesic-curvature defect).
///
/// >>> K = meridian.gaussian_curvature(V, F)
#[pyfunction]
#[pyo3(signature = (v, f))]
pub fn gaussian_curvature<'py>(
    py: Python<'py>,
    v: &Bound<'py, PyAny>,
    f: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let mesh = convert::mesh(v, f)?;
    let k = py.detach(|| angle_defect(&mesh));
    Ok(convert::vec_out(py, k))
}

/// principal_curvature(V, F, radius=5, use_k_ring=True) -> (PD1, PD2, PV1, PV2)
///
/// Principal directions `PD1`, `PD2` `(n, 3)` and curvatures `PV1 ≥ PV2` `(n,)` by quadric
/// fitting over a `radius`-ring neighbourhood (libigl's `principal_curvature`; only the
/// k-ring neighbourhood is implemented, so `use_k_ring=False` raises `ValueError`).
///
/// >>> PD1, PD2, PV1, PV2 = meridian.principal_curvature(V, F)
#[pyfunction]
#[pyo3(signature = (v, f, radius = 5, use_k_ring = true))]
#[allow(clippy::type_complexity)]
pub fn principal_curvature<'py>(
    py: Python<'py>,
    v: &Bound<'py, PyAny>,
    f: &Bound<'py, PyAny>,
    radius: u32,
    use_k_ring: bool,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>, Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    if !use_k_ring {
        return Err(PyValueError::new_err(
            "principal_curvature: only the k-ring neighbourhood is implemented; pass use_k_ring=True",
        ));
    }
    let mesh = convert::mesh(v, f)?;
    let pc = py
        .detach(|| principal_curvatures(&mesh, &PrincipalParams { rings: radius }))
        .map_err(to_py)?;
    Ok((
        convert::rows_out(py, &pc.d1)?,
        convert::rows_out(py, &pc.d2)?,
        convert::vec_out(py, pc.k1),
        convert::vec_out(py, pc.k2),
    ))
}
