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
/// with `numpy.asarray(obj, dtype=T)` when it is not one already, and hands its elements in C
/// order (with the row count) to `build`: straight from NumPy's buffer when it is C-ordered,
/// so the caller's own layout is the only copy.
fn read_rows_with<'py, T: Element + Copy, R>(
    obj: &Bound<'py, PyAny>,
    what: &str,
    cols: usize,
    build: impl FnOnce(&[T], usize) -> R,
) -> PyResult<R> {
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
    with_c_order(arr, |flat| build(flat, n))
}

/// [`read_rows_with`] collecting the elements.
fn read_rows<T: Element + Copy>(
    obj: &Bound<'_, PyAny>,
    what: &str,
    cols: usize,
) -> PyResult<(Vec<T>, usize)> {
    read_rows_with(obj, what, cols, |flat, n| (flat.to_vec(), n))
}

/// `(n, 3)` vertex positions, any real dtype and order.
pub fn points(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<Point3<f64>>> {
    read_rows_with::<f64, _>(obj, what, 3, |flat, _| {
        flat.chunks_exact(3).map(|c| Point3::new(c[0], c[1], c[2])).collect()
    })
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
    // int32 and int64 are read in place; other integer dtypes converted once; floats refused:
    // an index is never rounded silently.
    if let Ok(a) = obj.cast::<PyArrayDyn<i64>>() {
        return with_c_order(a, |raw| checked_indices(raw, what, bound))?;
    }
    if let Ok(a) = obj.cast::<PyArrayDyn<i32>>() {
        return with_c_order(a, |raw| checked_indices(raw, what, bound))?;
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
    let a = arr.cast::<PyArrayDyn<i64>>().map_err(|e| PyValueError::new_err(e.to_string()))?;
    with_c_order(a, |raw| checked_indices(raw, what, bound))?
}

/// The indices as `u32`, each checked against `0..bound` (or `0..2^32`).
fn checked_indices<T: Copy + Into<i64>>(
    raw: &[T],
    what: &str,
    bound: Option<usize>,
) -> PyResult<Vec<u32>> {
    let limit = bound.map_or(u64::from(u32::MAX) + 1, |b| b as u64);
    let mut out = Vec::with_capacity(raw.len());
    for (k, &i) in raw.iter().enumerate() {
        let i: i64 = i.into();
        if i < 0 || i as u64 >= limit {
            let range = bound.map_or_else(|| "0..2^32".to_string(), |b| format!("0..{b}"));
            return Err(PyValueError::new_err(format!(
                "{what}[{k}] = {i} is out of range {range}"
            )));
        }
        out.push(i as u32);
    }
    Ok(out)
}

/// Hands the elements of `a` in logical (row-major) order to `f`: NumPy's buffer itself when
/// it is C-contiguous, a strided walk collected once otherwise. (`as_slice` alone is not
/// enough: NumPy calls a Fortran-ordered array contiguous too, and its buffer is in column
/// order.)
fn with_c_order<T: Element + Copy, D: numpy::ndarray::Dimension, R>(
    a: &Bound<'_, numpy::PyArray<T, D>>,
    f: impl FnOnce(&[T]) -> R,
) -> PyResult<R> {
    let ro = a.try_readonly()?;
    if a.is_c_contiguous()
        && let Ok(s) = ro.as_slice()
    {
        return Ok(f(s));
    }
    let owned: Vec<T> = ro.as_array().iter().copied().collect();
    Ok(f(&owned))
}

/// The elements of `a` in logical (row-major) order, collected.
fn c_order<T: Element + Copy, D: numpy::ndarray::Dimension>(
    a: &Bound<'_, numpy::PyArray<T, D>>,
) -> PyResult<Vec<T>> {
    with_c_order(a, <[T]>::to_vec)
}

/// `(m, K)` index rows (triangles, edges), any integer dtype and order.
pub fn index_rows<const K: usize>(
    obj: &Bound<'_, PyAny>,
    what: &str,
    bound: Option<usize>,
) -> PyResult<Vec<[u32; K]>> {
    let shape: Vec<usize> = obj.py().import("numpy")?.call_method1("shape", (obj,))?.extract()?;
    if shape.len() != 2 || shape[1] != K {
        return Err(PyValueError::new_err(format!(
            "{what}: expected shape (m, {K}) of indices, got {shape:?}"
        )));
    }
    let flat = indices(obj, what, bound)?;
    Ok(flat.chunks_exact(K).map(|c| std::array::from_fn(|i| c[i])).collect())
}

/// `(m, 3)` triangle indices, any integer dtype and order.
pub fn faces(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<[u32; 3]>> {
    index_rows::<3>(obj, what, None)
}

/// A validated mesh from `V` and `F`.
pub fn mesh(v: &Bound<'_, PyAny>, f: &Bound<'_, PyAny>) -> PyResult<TriMesh> {
    let positions = points(v, "V")?;
    let tris = faces(f, "F")?;
    TriMesh::new(positions, tris).map_err(crate::errors::to_py)
}

/// A fixed-width row of an output array: points, vectors and plain arrays all go out through
/// [`rows_out`].
pub trait Row {
    /// The NumPy element type.
    type Elem: Element + Copy;
    /// The number of columns.
    const WIDTH: usize;
    /// Appends the row's values to `out`.
    fn extend_into(&self, out: &mut Vec<Self::Elem>);
}

impl Row for Point3<f64> {
    type Elem = f64;
    const WIDTH: usize = 3;
    fn extend_into(&self, out: &mut Vec<f64>) {
        out.extend_from_slice(self.coords.as_slice());
    }
}

impl Row for Vector3<f64> {
    type Elem = f64;
    const WIDTH: usize = 3;
    fn extend_into(&self, out: &mut Vec<f64>) {
        out.extend_from_slice(self.as_slice());
    }
}

impl<T: Element + Copy, const K: usize> Row for [T; K] {
    type Elem = T;
    const WIDTH: usize = K;
    fn extend_into(&self, out: &mut Vec<T>) {
        out.extend_from_slice(self);
    }
}

/// An `(n, width)` array from rows: one copy into a flat buffer NumPy then owns.
pub fn rows_out<'py, R: Row>(py: Python<'py>, rows: &[R]) -> PyResult<Bound<'py, PyAny>> {
    let mut flat = Vec::with_capacity(rows.len() * R::WIDTH);
    for r in rows {
        r.extend_into(&mut flat);
    }
    Ok(PyArray1::from_vec(py, flat).reshape([rows.len(), R::WIDTH])?.into_any())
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
