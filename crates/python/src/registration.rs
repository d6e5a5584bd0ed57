//! Rigid registration: `icp` (trimesh's `registration.icp` layout: matrix, moved points, cost).

use meridian_mesh_core::nalgebra::{
    Isometry3, Matrix3, Matrix4, Rotation3, Translation3, UnitQuaternion,
};
use meridian_registration::{IcpParams, Method, Source, Target, register};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::convert;
use crate::errors::to_py;

/// A rigid 4×4 transform read from Python, refused unless its upper-left block is a rotation.
fn isometry(obj: &Bound<'_, PyAny>) -> PyResult<Isometry3<f64>> {
    let m = convert::matrix(obj, "initial", Some(4))?;
    if m.ncols() != 4 {
        return Err(PyValueError::new_err("initial: expected a 4×4 homogeneous matrix"));
    }
    let h = Matrix4::from_fn(|i, j| m[(i, j)]);
    let r: Matrix3<f64> = h.fixed_view::<3, 3>(0, 0).into_owned();
    let off = (r.transpose() * r - Matrix3::identity()).abs().max();
    if off > 1e-6
        || r.determinant() < 0.0
        || (h.row(3) - Matrix4::identity().row(3)).abs().max() > 1e-12
    {
        return Err(PyValueError::new_err(format!(
            "initial: not a rigid motion (RᵀR differs from I by {off:.1e}, det R = {:.3}, or the last row is not 0 0 0 1)",
            r.determinant()
        )));
    }
    let rot = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(r));
    Ok(Isometry3::from_parts(Translation3::new(h[(0, 3)], h[(1, 3)], h[(2, 3)]), rot))
}

/// icp(a, b, initial=None, method="point", max_iterations=100, max_distance=inf, b_faces=None)
/// -> (matrix, transformed, cost)
///
/// Iterative closest point from the points `a` `(n, 3)` to `b`: points `(m, 3)`, or a mesh
/// when `b_faces` `(k, 3)` is given (then closest points on its triangles). `method` is
/// `"point"` (point-to-point, Besl & McKay) or `"plane"` (point-to-plane, Chen & Medioni; a
/// cloud target gets PCA normals). Anderson-accelerated; stops when the motion is below 1e-7.
/// Returns the `(4, 4)` transform taking `a` onto `b`, the moved `a`, and the RMS distance of
/// the matched pairs, as trimesh's `registration.icp`.
///
/// >>> T, moved, rmse = meridian.icp(scan_a, scan_b, method="plane")
#[pyfunction]
#[pyo3(signature = (a, b, initial = None, method = "point", max_iterations = 100, max_distance = f64::INFINITY, b_faces = None))]
#[allow(clippy::too_many_arguments, clippy::type_complexity)]
pub fn icp<'py>(
    py: Python<'py>,
    a: &Bound<'py, PyAny>,
    b: &Bound<'py, PyAny>,
    initial: Option<&Bound<'py, PyAny>>,
    method: &str,
    max_iterations: usize,
    max_distance: f64,
    b_faces: Option<&Bound<'py, PyAny>>,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>, f64)> {
    let method = match method {
        "point" | "point_to_point" => Method::PointToPoint,
        "plane" | "point_to_plane" => Method::PointToPlane,
        other => {
            return Err(PyValueError::new_err(format!(
                "method: unknown {other:?}; use \"point\" or \"plane\""
            )));
        }
    };
    let mut params = IcpParams {
        method,
        max_iterations,
        max_correspondence_distance: max_distance,
        ..Default::default()
    };
    if let Some(t) = initial
        && !t.is_none()
    {
        params.initial = isometry(t)?;
    }
    let source_points = convert::points(a, "a")?;
    let target = match b_faces {
        Some(f) if !f.is_none() => Target::mesh(&convert::mesh(b, f)?),
        _ => Target::cloud(convert::points(b, "b")?, None),
    }
    .map_err(to_py)?;
    let (reg, moved) = py
        .detach(|| -> meridian_registration::Result<_> {
            let source = Source::cloud(source_points.clone())?;
            let reg = register(&source, &target, &params)?;
            let moved: Vec<_> = source_points.iter().map(|p| reg.transform * p).collect();
            Ok((reg, moved))
        })
        .map_err(to_py)?;
    let h = reg.transform.to_homogeneous();
    let rows: Vec<[f64; 4]> =
        (0..4).map(|i| [h[(i, 0)], h[(i, 1)], h[(i, 2)], h[(i, 3)]]).collect();
    Ok((convert::rows_out(py, &rows)?, convert::rows_out(py, &moved)?, reg.rmse))
}
