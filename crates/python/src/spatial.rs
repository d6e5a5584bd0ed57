//! Queries in space: `signed_distance`, `winding_number`, `fast_winding_number` (libigl's) and
//! `sample_surface` (trimesh's).

use meridian_inside_outside::{FastParams, FastWindingNumber, InsideOutside};
use meridian_mesh_core::sampling::{BlueNoiseTarget, sample_blue_noise, sample_uniform};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::convert;
use crate::errors::to_py;

/// signed_distance(P, V, F) -> (S, I, C)
///
/// Signed distances `S` `(k,)` from the query points `P` `(k, 3)` to the mesh (negative
/// inside), the closest face `I` `(k,)` and closest point `C` `(k, 3)`, as libigl's
/// `signed_distance`. The sign is the pseudo-normal's on a closed, consistently oriented mesh
/// and the generalized winding number's (inside where `w > ½`) on any other, as libigl's
/// default sign type does for open meshes.
///
/// >>> S, I, C = meridian.signed_distance(P, V, F)
#[pyfunction]
#[pyo3(signature = (p, v, f))]
pub fn signed_distance<'py>(
    py: Python<'py>,
    p: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
    f: &Bound<'py, PyAny>,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    let queries = convert::points(p, "P")?;
    let mesh = convert::mesh(v, f)?;
    let (rows, _) =
        py.detach(|| meridian_inside_outside::signed_distances(&mesh, &queries)).map_err(to_py)?;
    let s = rows.iter().map(|r| r.distance).collect();
    let i = rows.iter().map(|r| i64::from(r.closest.face)).collect();
    let c: Vec<[f64; 3]> = rows.iter().map(|r| r.closest.point.coords.into()).collect();
    Ok((convert::vec_out(py, s), convert::ints_out(py, i), convert::rows_out(py, &c)?))
}

/// winding_number(V, F, O) -> (k,) float64
///
/// The generalized winding number (Jacobson et al. 2013) of the mesh at the query points `O`
/// `(k, 3)`, exact (hierarchical, every triangle's solid angle accounted for), as libigl's
/// `winding_number`: 1 inside a closed outward mesh, 0 outside, fractional near holes.
///
/// >>> w = meridian.winding_number(V, F, O)
#[pyfunction]
#[pyo3(signature = (v, f, o))]
pub fn winding_number<'py>(
    py: Python<'py>,
    v: &Bound<'py, PyAny>,
    f: &Bound<'py, PyAny>,
    o: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let queries = convert::points(o, "O")?;
    let mesh = convert::mesh(v, f)?;
    let w =
        py.detach(|| meridian_inside_outside::winding_number(&mesh, &queries)).map_err(to_py)?;
    Ok(convert::vec_out(py, w))
}

/// fast_winding_number(V, F, Q, expansion_order=2, beta=2.0) -> (k,) float64
///
/// The fast winding number (Barill et al. 2018): far clusters of triangles by their multipole
/// expansion (order 0, 1 or 2) once they are `beta` times their radius away, as libigl's
/// `fast_winding_number`. Within about 1e-3 of the exact value away from the surface.
///
/// >>> w = meridian.fast_winding_number(V, F, Q)
#[pyfunction]
#[pyo3(signature = (v, f, q, expansion_order = 2, beta = 2.0))]
pub fn fast_winding_number<'py>(
    py: Python<'py>,
    v: &Bound<'py, PyAny>,
    f: &Bound<'py, PyAny>,
    q: &Bound<'py, PyAny>,
    expansion_order: u32,
    beta: f64,
) -> PyResult<Bound<'py, PyAny>> {
    use meridian_inside_outside::ExpansionOrder;
    let order = match expansion_order {
        0 => ExpansionOrder::Zeroth,
        1 => ExpansionOrder::First,
        2 => ExpansionOrder::Second,
        k => {
            return Err(PyValueError::new_err(format!("expansion_order: {k} is not 0, 1 or 2")));
        }
    };
    let queries = convert::points(q, "Q")?;
    let mesh = convert::mesh(v, f)?;
    let params = FastParams { beta, order, ..Default::default() };
    let w =
        py.detach(|| FastWindingNumber::new(&mesh, &params)?.values(&queries)).map_err(to_py)?;
    Ok(convert::vec_out(py, w))
}

/// sample_surface(V, F, count, seed=0, blue_noise=False) -> (points, face_index)
///
/// `count` points on the surface, area-weighted uniform (trimesh's `sample_surface`) or, with
/// `blue_noise=True`, evenly spread by sample elimination (Yuksel 2015; trimesh's
/// `sample_surface_even` and libigl's `blue_noise` give the same kind). Returns the points
/// `(count, 3)` and the face of each `(count,)`. Deterministic for a seed.
///
/// >>> P, FI = meridian.sample_surface(V, F, 10000)
#[pyfunction]
#[pyo3(signature = (v, f, count, seed = 0, blue_noise = false))]
pub fn sample_surface<'py>(
    py: Python<'py>,
    v: &Bound<'py, PyAny>,
    f: &Bound<'py, PyAny>,
    count: usize,
    seed: u64,
    blue_noise: bool,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    let mesh = convert::mesh(v, f)?;
    let samples = py
        .detach(|| {
            if blue_noise {
                sample_blue_noise(&mesh, BlueNoiseTarget::Count(count), seed)
            } else {
                sample_uniform(&mesh, count, seed)
            }
        })
        .map_err(to_py)?;
    let points: Vec<_> = samples.iter().map(|s| s.point).collect();
    let faces = samples.iter().map(|s| i64::from(s.face)).collect();
    Ok((convert::rows_out(py, &points)?, convert::ints_out(py, faces)))
}
