//! Skeletons and skinning: `read_tgf`, `boundary_conditions` and `bbw` (bounded biharmonic
//! weights, Jacobson et al. 2011), `lbs_matrix` and `skin` (linear blend and dual quaternion
//! skinning), named as libigl's, on `meridian_deformation::skinning`.

use std::path::PathBuf;

use faer::Mat;
use meridian_deformation::skinning::{
    ActiveSetParams, BbwParams, BoneTransform, LIBIGL_BONE_TOLERANCE, Skeleton, bone_conditions,
    bounded_biharmonic_weights, dual_quaternion_skinning, linear_blend_skinning, normalize_rows,
};
use meridian_mesh_core::nalgebra::Point3;
use pyo3::exceptions::{PyOSError, PyValueError};
use pyo3::prelude::*;

use crate::convert;
use crate::errors::to_py;

/// A skeleton from joint positions `C` and bone edges `BE`.
fn skeleton(c: &Bound<'_, PyAny>, be: &Bound<'_, PyAny>) -> PyResult<Skeleton> {
    let joints = convert::points(c, "C")?;
    let bones = convert::index_rows::<2>(be, "BE", Some(joints.len()))?;
    Skeleton::new(joints, bones).map_err(to_py)
}

/// A weight matrix with one row per vertex.
fn weights(w: &Bound<'_, PyAny>, n: usize) -> PyResult<Mat<f64>> {
    let w = convert::matrix(w, "W", None)?;
    if w.nrows() != n {
        return Err(PyValueError::new_err(format!(
            "W: expected {n} rows (one per vertex), got {}",
            w.nrows()
        )));
    }
    Ok(w)
}

/// read_tgf(path) -> (C, BE)
///
/// The joints `C` `(j, 3)` and bone edges `BE` `(b, 2)` of a skeleton in libigl's `.tgf`
/// format (libigl's `readTGF`; point handles and cage edges are not read).
///
/// >>> C, BE = meridian.read_tgf("hand.tgf")
#[pyfunction]
pub fn read_tgf(py: Python<'_>, path: PathBuf) -> PyResult<(Bound<'_, PyAny>, Bound<'_, PyAny>)> {
    let text = std::fs::read_to_string(&path)
        .map_err(|e| PyOSError::new_err(format!("{}: {e}", path.display())))?;
    let s = Skeleton::from_tgf(&text)
        .map_err(|e| PyValueError::new_err(format!("{}: {e}", path.display())))?;
    let bones: Vec<[i64; 2]> =
        s.bones().iter().map(|b| [i64::from(b[0]), i64::from(b[1])]).collect();
    Ok((convert::rows_out(py, s.joints())?, convert::rows_out(py, &bones)?))
}

/// boundary_conditions(V, F, C, BE, tolerance=3.16e-4) -> (b, bc)
///
/// The handle vertices `b` and their values `bc` `(len(b), len(BE))` for skinning weights,
/// as libigl's `boundary_conditions(V, Ele, C, BE=BE)`: the vertices within `tolerance` of each
/// bone get 1 in its column (shared equally at joints). Bones must pass through vertices; a
/// bone with no vertex near it raises `ValueError` naming it. Point handles and cage edges are
/// not supported here: give their vertices directly as `b`.
///
/// >>> b, bc = meridian.boundary_conditions(V, F, C, BE)
#[pyfunction]
#[pyo3(signature = (v, f, c, be, tolerance = LIBIGL_BONE_TOLERANCE))]
pub fn boundary_conditions<'py>(
    py: Python<'py>,
    v: &Bound<'py, PyAny>,
    f: &Bound<'py, PyAny>,
    c: &Bound<'py, PyAny>,
    be: &Bound<'py, PyAny>,
    tolerance: f64,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    let mesh = convert::mesh(v, f)?;
    let s = skeleton(c, be)?;
    let bc = py.detach(|| bone_conditions(&mesh, &s, tolerance)).map_err(to_py)?;
    let b = bc.vertices.iter().map(|&i| i64::from(i)).collect();
    Ok((convert::ints_out(py, b), convert::mat_out(py, &bc.values)?))
}

/// bbw(V, F, b, bc, partition_unity=False, max_iter=100, inactive_threshold=1e-14,
/// solution_diff_threshold=1e-14) -> W
///
/// Bounded biharmonic weights `W` `(n, bc.shape[1])`: per handle column, the biharmonic
/// energy minimised subject to `0 ≤ w ≤ 1` and `w[b] = bc`, by libigl's active-set
/// iterations with its defaults, as `igl.bbw(V, F, b, bc)`. Unnormalised like libigl's
/// unless `partition_unity` (rows scaled to sum to one). Components of the mesh without a
/// handle get zero weights.
///
/// >>> W = meridian.bbw(V, F, b, bc)
#[pyfunction]
#[pyo3(signature = (v, f, b, bc, partition_unity = false, max_iter = 100, inactive_threshold = 1e-14, solution_diff_threshold = 1e-14))]
#[allow(clippy::too_many_arguments)]
pub fn bbw<'py>(
    py: Python<'py>,
    v: &Bound<'py, PyAny>,
    f: &Bound<'py, PyAny>,
    b: &Bound<'py, PyAny>,
    bc: &Bound<'py, PyAny>,
    partition_unity: bool,
    max_iter: usize,
    inactive_threshold: f64,
    solution_diff_threshold: f64,
) -> PyResult<Bound<'py, PyAny>> {
    let mesh = convert::mesh(v, f)?;
    let handles = convert::indices(b, "b", Some(mesh.n_vertices()))?;
    let values = convert::matrix(bc, "bc", Some(handles.len()))?;
    let params = BbwParams {
        active_set: ActiveSetParams {
            max_iterations: max_iter,
            inactive_threshold,
            solution_diff_threshold,
        },
        ..Default::default()
    };
    let mut w = py
        .detach(|| bounded_biharmonic_weights(&mesh, &handles, values.as_ref(), &params))
        .map_err(to_py)?
        .weights;
    if partition_unity {
        normalize_rows(w.as_mut());
    }
    convert::mat_out(py, &w)
}

/// lbs_matrix(V, W) -> M `(n, 4 m)`
///
/// libigl's linear blend skinning matrix: column `4 i + j` holds `W[:, i] * V[:, j]` (`j < 3`)
/// and column `4 i + 3` holds `W[:, i]`, so `M @ T` with `T` the bones' `[A | t]` stacked as
/// `(4 m, 3)` rows (row `4 i + j` = column `j` of bone `i`'s `[A | t]`) is the skinned mesh.
///
/// >>> M = meridian.lbs_matrix(V, W)
#[pyfunction]
pub fn lbs_matrix<'py>(
    py: Python<'py>,
    v: &Bound<'py, PyAny>,
    w: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let rest = convert::points(v, "V")?;
    let w = weights(w, rest.len())?;
    let m = Mat::from_fn(rest.len(), 4 * w.ncols(), |r, c| {
        let (bone, j) = (c / 4, c % 4);
        w[(r, bone)] * if j < 3 { rest[r][j] } else { 1.0 }
    });
    convert::mat_out(py, &m)
}

/// The bone transforms of `T`: `(m, 4, 4)` or `(m, 3, 4)` matrices `[A | t]`, or `(m, 7)` rows
/// of a unit quaternion `w x y z` and a translation `x y z` (the rows of `meridian skin`'s
/// pose files).
fn transforms(t: &Bound<'_, PyAny>) -> PyResult<Vec<BoneTransform>> {
    let np = t.py().import("numpy")?;
    let arr = np.call_method1("asarray", (t, "float64"))?;
    let shape: Vec<usize> = arr.getattr("shape")?.extract()?;
    let m = *shape.first().unwrap_or(&0);
    let per = match shape.as_slice() {
        [_, 4, 4] => 16,
        [_, 3, 4] => 12,
        [_, 7] => 7,
        _ => {
            return Err(PyValueError::new_err(format!(
                "T: expected shape (m, 4, 4), (m, 3, 4) or (m, 7) (quaternion w x y z and \
                 translation), got {shape:?}"
            )));
        }
    };
    let flat = convert::matrix(&arr.call_method1("reshape", (m, per))?, "T", None)?;
    (0..m)
        .map(|b| {
            let mut row: Vec<f64> = (0..per).map(|j| flat[(b, j)]).collect();
            if per == 12 {
                row.extend([0.0, 0.0, 0.0, 1.0]);
            }
            BoneTransform::from_row(&row).map_err(|e| PyValueError::new_err(format!("T[{b}]: {e}")))
        })
        .collect()
}

/// skin(V, W, T, dqs=False) -> U
///
/// The rest vertices `V` skinned by the weights `W` `(n, m)` (rows summing to one, or zero
/// for a vertex that stays) and the bones' transforms `T`: `(m, 4, 4)` or `(m, 3, 4)`
/// matrices, or `(m, 7)` rows of a unit quaternion `w x y z` and a translation. Linear blend
/// skinning by default (`lbs_matrix(V, W) @ T` in libigl's terms); with `dqs`, dual quaternion
/// skinning (Kavan et al. 2008, libigl's `dqs`), which needs rigid transforms and raises
/// `ValueError` naming the first that is not. As `meridian skin [--dqs]`.
///
/// >>> U = meridian.skin(V, W, T)
#[pyfunction]
#[pyo3(signature = (v, w, t, dqs = false))]
pub fn skin<'py>(
    py: Python<'py>,
    v: &Bound<'py, PyAny>,
    w: &Bound<'py, PyAny>,
    t: &Bound<'py, PyAny>,
    dqs: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let rest: Vec<Point3<f64>> = convert::points(v, "V")?;
    let w = weights(w, rest.len())?;
    let t = transforms(t)?;
    let u = py
        .detach(|| {
            if dqs {
                dual_quaternion_skinning(&rest, w.as_ref(), &t)
            } else {
                linear_blend_skinning(&rest, w.as_ref(), &t)
            }
        })
        .map_err(to_py)?;
    convert::rows_out(py, &u)
}
