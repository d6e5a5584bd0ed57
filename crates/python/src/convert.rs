//! NumPy arrays in and out.
//!
//! Inputs are read once: a C-ordered `float64` (vertices) or `int32`/`int64` (faces) array is
//! read in place through its buffer; any other dtype or memory order goes through one
//! `numpy.asarray` conversion first. Outputs hand their `Vec` to NumPy without a copy.

use meridian_mesh_core::TriMesh;
use meridian_mesh_core::nalgebra::{Point3, Vector3};
use meridian_operators::SparseMatrix;
use numpy::{
    Element, PyArray1, PyArray2, PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods, dtype,
};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyTuple;

/// Reads `obj` as a 2-D array of `T` with `cols` columns (`cols == 0`: any), converting it
/// with `numpy.asarray(obj, dtype=T)` when it is not one already. Returns the rows, flattened
/// in C order.
fn read_rows<'py, T: Element + Copy>(
    obj: &Bound<'py, PyAny>,
    what: &str,
    cols: usize,
) -> PyResult<(Vec<T>, usize)> {
    let converted;
    let arr = match obj.cast::<PyArray2<T>>() {
        Ok(a) => a,
        Err(_) => {
            let np = obj.py().import("numpy")?;
            let target = dtype::<T>(obj.py());
            converted = np.call_method1("asarray", (obj, &target)).map_err(|e| {
                PyValueError::new_err(format!(
                    "{what}: cannot be read as an array of {target}: {e}"
                ))
            })?;
            converted.cast::<PyArray2<T>>().map_err(|_| {
                let nd = converted.cast::<PyArrayDyn<T>>().map(|a| a.ndim()).unwrap_or(0);
                PyValueError::new_err(format!("{what}: expected a 2-D array, got {nd} dimensions"))
            })?
        }
    };
    let shape = arr.shape();
    let (n, c) = (shape[0], shape[1]);
    if cols != 0 && c != cols {
        return Err(PyValueError::new_err(format!(
            "{what}: expected shape (n, {cols}), got ({n}, {c})"
        )));
    }
    Ok((c_order(arr)?, n))
}

/// `(n, 3)` vertex positions, any real dtype and order.
pub fn points(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<Point3<f64>>> {
    let (flat, _) = read_rows::<f64>(obj, what, 3)?;
    Ok(flat.chunks_exact(3).map(|c| Point3::new(c[0], c[1], c[2])).collect())
}

/// A 1-D array of `T` (a scalar counts as one element).
fn vector<T: Element + Copy>(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<T>> {
    let converted;
    let arr = match obj.cast::<PyArray1<T>>() {
        Ok(a) => a,
        Err(_) => {
            let np = obj.py().import("numpy")?;
            let target = dtype::<T>(obj.py());
            converted = np.call_method1(
                "ravel",
                (np.call_method1("asarray", (obj, &target)).map_err(|e| {
                    PyValueError::new_err(format!("{what}: cannot be read as {target}: {e}"))
                })?,),
            )?;
            converted.cast::<PyArray1<T>>().map_err(|e| PyValueError::new_err(e.to_string()))?
        }
    };
    c_order(arr)
}

/// Integer indices (any integer dtype, 1-D or scalar), checked to fit `u32` and be below
/// `bound` when given.
pub fn indices(obj: &Bound<'_, PyAny>, what: &str, bound: Option<usize>) -> PyResult<Vec<u32>> {
    let raw = int_values(obj, what)?;
    let mut out = Vec::with_capacity(raw.len());
    for (k, &i) in raw.iter().enumerate() {
        let ok = i >= 0 && bound.is_none_or(|b| (i as u64) < b as u64) && i <= u32::MAX as i64;
        if !ok {
            let range = bound.map_or_else(|| "0..2^32".to_string(), |b| format!("0..{b}"));
            return Err(PyValueError::new_err(format!(
                "{what}[{k}] = {i} is out of range {range}"
            )));
        }
        out.push(i as u32);
    }
    Ok(out)
}

/// The values of an integer array as `i64` (int32 and int64 read in place; other integer
/// dtypes converted once; floats refused: an index is never rounded silently).
fn int_values(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<i64>> {
    if let Ok(a) = obj.cast::<PyArrayDyn<i64>>() {
        return read_dyn(a);
    }
    if let Ok(a) = obj.cast::<PyArrayDyn<i32>>() {
        return Ok(read_dyn(a)?.into_iter().map(i64::from).collect());
    }
    let np = obj.py().import("numpy")?;
    let arr = np.call_method1("asarray", (obj,))?;
    let kind: String = arr.getattr("dtype")?.getattr("kind")?.extract()?;
    if !matches!(kind.as_str(), "i" | "u" | "b") {
        let name = arr.getattr("dtype")?.str()?.to_string();
        return Err(PyValueError::new_err(format!(
            "{what}: expected integer indices, got dtype {name}"
        )));
    }
    let arr = arr.call_method1("astype", ("int64",))?;
    read_dyn(arr.cast::<PyArrayDyn<i64>>().map_err(|e| PyValueError::new_err(e.to_string()))?)
}

fn read_dyn<T: Element + Copy>(a: &Bound<'_, PyArrayDyn<T>>) -> PyResult<Vec<T>> {
    c_order(a)
}

/// The elements of `a` in logical (row-major) order: one `memcpy` from a C-contiguous buffer,
/// a strided walk otherwise. (`as_slice` alone is not enough: NumPy calls a Fortran-ordered
/// array contiguous too, and its buffer is in column order.)
fn c_order<T: Element + Copy, D: numpy::ndarray::Dimension>(
    a: &Bound<'_, numpy::PyArray<T, D>>,
) -> PyResult<Vec<T>> {
    let ro = a.try_readonly()?;
    if a.is_c_contiguous()
        && let Ok(s) = ro.as_slice()
    {
        return Ok(s.to_vec());
    }
    Ok(ro.as_array().iter().copied().collect())
}

/// `(m, 3)` triangle indices, any integer dtype and order.
pub fn faces(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<[u32; 3]>> {
    let shape: Vec<usize> = obj.py().import("numpy")?.call_method1("shape", (obj,))?.extract()?;
    if shape.len() != 2 || shape[1] != 3 {
        return Err(PyValueError::new_err(format!(
            "{what}: expected shape (m, 3) of triangle indices, got {shape:?}"
        )));
    }
    let flat = indices(obj, what, None)?;
    Ok(flat.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect())
}

/// A validated mesh from `V` and `F`.
pub fn mesh(v: &Bound<'_, PyAny>, f: &Bound<'_, PyAny>) -> PyResult<TriMesh> {
    let positions = points(v, "V")?;
    let tris = faces(f, "F")?;
    TriMesh::new(positions, tris).map_err(crate::errors::to_py)
}

/// `(n, 3)` float64 array from points, one copy into a flat buffer NumPy then owns.
pub fn points_out<'py>(py: Python<'py>, p: &[Point3<f64>]) -> PyResult<Bound<'py, PyAny>> {
    let flat: Vec<f64> = p.iter().flat_map(|x| [x.x, x.y, x.z]).collect();
    Ok(PyArray1::from_vec(py, flat).reshape([p.len(), 3])?.into_any())
}

/// `(n, 3)` float64 array from vectors.
pub fn vectors_out<'py>(py: Python<'py>, p: &[Vector3<f64>]) -> PyResult<Bound<'py, PyAny>> {
    let flat: Vec<f64> = p.iter().flat_map(|x| [x.x, x.y, x.z]).collect();
    Ok(PyArray1::from_vec(py, flat).reshape([p.len(), 3])?.into_any())
}

/// `(n, k)` array from fixed-size rows.
pub fn rows_out<'py, const K: usize>(
    py: Python<'py>,
    rows: &[[f64; K]],
) -> PyResult<Bound<'py, PyAny>> {
    let flat: Vec<f64> = rows.iter().flatten().copied().collect();
    Ok(PyArray1::from_vec(py, flat).reshape([rows.len(), K])?.into_any())
}

/// `(m, 3)` int64 faces (libigl's and trimesh's default index dtype).
pub fn faces_out<'py>(py: Python<'py>, f: &[[u32; 3]]) -> PyResult<Bound<'py, PyAny>> {
    let flat: Vec<i64> = f.iter().flatten().map(|&i| i64::from(i)).collect();
    Ok(PyArray1::from_vec(py, flat).reshape([f.len(), 3])?.into_any())
}

/// A 1-D int64 array owning `v` (face indices, labels).
pub fn ints_out(py: Python<'_>, v: Vec<i64>) -> Bound<'_, PyAny> {
    PyArray1::from_vec(py, v).into_any()
}

/// A `(rows, cols)` float64 array from a faer matrix (column-major there, C order here).
pub fn mat_out<'py>(py: Python<'py>, m: &faer::Mat<f64>) -> PyResult<Bound<'py, PyAny>> {
    let (r, c) = (m.nrows(), m.ncols());
    let mut flat = Vec::with_capacity(r * c);
    for i in 0..r {
        flat.extend((0..c).map(|j| m[(i, j)]));
    }
    Ok(PyArray1::from_vec(py, flat).reshape([r, c])?.into_any())
}

/// A 2-D float array of any width as a faer matrix, with its number of rows and columns
/// checked against `rows` when given.
pub fn matrix(obj: &Bound<'_, PyAny>, what: &str, rows: Option<usize>) -> PyResult<faer::Mat<f64>> {
    let nd: usize = obj.py().import("numpy")?.call_method1("ndim", (obj,))?.extract()?;
    let (flat, n, c) = if nd == 1 {
        let v = vector::<f64>(obj, what)?;
        let n = v.len();
        (v, n, 1)
    } else {
        let (flat, n) = read_rows::<f64>(obj, what, 0)?;
        let c = flat.len().checked_div(n).unwrap_or(0);
        (flat, n, c)
    };
    if let Some(r) = rows
        && r != n
    {
        return Err(PyValueError::new_err(format!(
            "{what}: expected {r} rows (one per handle), got {n}"
        )));
    }
    if let Some(bad) = flat.iter().position(|x| !x.is_finite()) {
        return Err(PyValueError::new_err(format!(
            "{what}: value {} at row {} is not finite",
            flat[bad],
            bad / c.max(1)
        )));
    }
    Ok(faer::Mat::from_fn(n, c, |i, j| flat[i * c + j]))
}

/// A 1-D float64 array owning `v`.
pub fn vec_out<'py>(py: Python<'py>, v: Vec<f64>) -> Bound<'py, PyAny> {
    PyArray1::from_vec(py, v).into_any()
}

/// `scipy.sparse.csc_matrix` holding `m`'s buffers (scipy imported here, only when a sparse
/// result is asked).
pub fn csc_out<'py>(py: Python<'py>, m: SparseMatrix) -> PyResult<Bound<'py, PyAny>> {
    let (nrows, ncols) = (m.nrows(), m.ncols());
    let (symbolic, values) = m.into_parts();
    let (_, _, col_ptr, col_nnz, row_idx) = symbolic.into_parts();
    let (data, indices, indptr) = match col_nnz {
        None => (values, row_idx, col_ptr),
        // Non-compact storage (never produced by the operators today): compact it.
        Some(nnz) => {
            let (mut d, mut r, mut p) = (Vec::new(), Vec::new(), vec![0u32]);
            for j in 0..ncols {
                let s = col_ptr[j] as usize;
                let e = s + nnz[j] as usize;
                d.extend_from_slice(&values[s..e]);
                r.extend_from_slice(&row_idx[s..e]);
                p.push(r.len() as u32);
            }
            (d, r, p)
        }
    };
    // scipy wants signed indices: below 2^31 the u32 buffer is viewed as int32 in place (no
    // copy); larger ones are widened to int64.
    let as_index = |v: Vec<u32>| -> PyResult<Bound<'py, PyAny>> {
        if v.iter().all(|&x| x <= i32::MAX as u32) {
            PyArray1::from_vec(py, v).call_method1("view", ("int32",))
        } else {
            Ok(PyArray1::from_vec(py, v.into_iter().map(i64::from).collect::<Vec<i64>>())
                .into_any())
        }
    };
    let sparse = py.import("scipy.sparse")?;
    let parts = PyTuple::new(
        py,
        [PyArray1::from_vec(py, data).into_any(), as_index(indices)?, as_index(indptr)?],
    )?;
    sparse.call_method1("csc_matrix", (parts, (nrows, ncols)))
}
