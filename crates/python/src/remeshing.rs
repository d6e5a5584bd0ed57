//! Remeshing: `decimate` (libigl's `decimate` / Open3D's `simplify_quadric_decimation`),
//! `remesh` (isotropic, PyMeshLab's `meshing_isotropic_explicit_remeshing`) and `fill_holes`
//! (trimesh's `fill_holes`, PyMeshLab's `meshing_close_holes`), and `ProgressiveMesh`.

use std::path::PathBuf;

use meridian_remeshing::progressive;
use meridian_remeshing::{
    DecimateParams, FillParams, IsotropicParams, ProgressiveMesh, Target, decimate as qem,
    fill_holes as fill, isotropic_remesh,
};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::convert;
use crate::errors::to_py;

/// decimate(V, F, max_m) -> (U, G)
///
/// Quadric error metric decimation (Garland & Heckbert 1997) to at most `max_m` faces, with
/// optimal placement, boundaries kept and guards against flipped, non-manifold and degenerate
/// results; as libigl's `decimate(V, F, max_m)`, which returns the same two arrays first.
///
/// >>> U, G = meridian.decimate(V, F, 1000)
#[pyfunction]
#[pyo3(signature = (v, f, max_m))]
pub fn decimate<'py>(
    py: Python<'py>,
    v: &Bound<'py, PyAny>,
    f: &Bound<'py, PyAny>,
    max_m: usize,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    let mesh = convert::mesh(v, f)?;
    let params = DecimateParams { target_faces: max_m, measure: false, ..Default::default() };
    let out = py.detach(|| qem(&mesh, &params)).map_err(to_py)?;
    Ok((convert::rows_out(py, out.mesh.positions())?, convert::faces_out(py, out.mesh.faces())?))
}

/// remesh(V, F, edge_length=None, faces=None, features=30.0, iterations=10) -> (U, G)
///
/// Isotropic remeshing (Botsch & Kobbelt 2004): split, collapse, flip and tangential smoothing
/// with projection onto the input, to the target `edge_length` or to about `faces` triangles
/// (give one). Edges sharper than `features` degrees (None: no feature edges) and boundaries
/// are kept.
///
/// >>> U, G = meridian.remesh(V, F, faces=20000)
#[pyfunction]
#[pyo3(signature = (v, f, edge_length = None, faces = None, features = Some(30.0), iterations = 10))]
pub fn remesh<'py>(
    py: Python<'py>,
    v: &Bound<'py, PyAny>,
    f: &Bound<'py, PyAny>,
    edge_length: Option<f64>,
    faces: Option<usize>,
    features: Option<f64>,
    iterations: usize,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    let target = match (edge_length, faces) {
        (Some(l), None) => Target::EdgeLength(l),
        (None, Some(n)) => Target::Faces(n),
        _ => {
            return Err(PyValueError::new_err("remesh: give exactly one of edge_length and faces"));
        }
    };
    let mut params = IsotropicParams::new(target);
    params.iterations = iterations;
    params.feature_angle = features;
    params.measure = false;
    let mesh = convert::mesh(v, f)?;
    let out = py.detach(|| isotropic_remesh(&mesh, &params)).map_err(to_py)?;
    Ok((convert::rows_out(py, out.mesh.positions())?, convert::faces_out(py, out.mesh.faces())?))
}

/// fill_holes(V, F, max_edges=1000) -> (U, G, filled)
///
/// Closes every boundary loop of at most `max_edges` edges (Liepa 2003: minimum-weight
/// triangulation, refined to the surrounding density and faired); longer loops (the real
/// boundaries of open surfaces) stay. Returns the mesh and the number of holes filled.
///
/// >>> U, G, n = meridian.fill_holes(V, F)
#[pyfunction]
#[pyo3(signature = (v, f, max_edges = 1000))]
#[allow(clippy::type_complexity)]
pub fn fill_holes<'py>(
    py: Python<'py>,
    v: &Bound<'py, PyAny>,
    f: &Bound<'py, PyAny>,
    max_edges: usize,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>, usize)> {
    let mesh = convert::mesh(v, f)?;
    let params = FillParams { max_edges, ..Default::default() };
    let out = py.detach(|| fill(&mesh, &params)).map_err(to_py)?;
    Ok((
        convert::rows_out(py, out.mesh.positions())?,
        convert::faces_out(py, out.mesh.faces())?,
        out.filled(),
    ))
}

/// ProgressiveMesh(V, F, base_faces)
///
/// A progressive mesh (Hoppe 1996): the quadric decimation of `V`, `F` down to `base_faces`
/// recorded as a base mesh plus the vertex splits that undo it, so any level between the base
/// and the full mesh is one replay away. `mesh_at(faces)` gives the finest mesh with at most
/// that many faces; `save` / `load` use the `.pm` file of `meridian decimate --progressive`.
///
/// >>> pm = meridian.ProgressiveMesh(V, F, base_faces=500)
/// >>> U, G = pm.mesh_at(5000)
#[pyclass(frozen, module = "meridian", name = "ProgressiveMesh")]
pub struct Progressive {
    pm: ProgressiveMesh,
}

#[pymethods]
impl Progressive {
    #[new]
    #[pyo3(signature = (v, f, base_faces))]
    fn new(
        py: Python<'_>,
        v: &Bound<'_, PyAny>,
        f: &Bound<'_, PyAny>,
        base_faces: usize,
    ) -> PyResult<Self> {
        let mesh = convert::mesh(v, f)?;
        let params =
            DecimateParams { target_faces: base_faces, measure: false, ..Default::default() };
        let (pm, _) = py.detach(|| ProgressiveMesh::build(&mesh, &params)).map_err(to_py)?;
        Ok(Self { pm })
    }

    /// ProgressiveMesh.load(path) -> ProgressiveMesh
    ///
    /// Reads a `.pm` file (`save`'s, or `meridian decimate --progressive`'s); a truncated or
    /// foreign file raises `ValueError` naming the first bad record.
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        let pm = py.detach(|| progressive::read(&path)).map_err(to_py)?;
        Ok(Self { pm })
    }

    /// save(path) -> None
    fn save(&self, py: Python<'_>, path: PathBuf) -> PyResult<()> {
        py.detach(|| progressive::write(&path, &self.pm)).map_err(to_py)
    }

    /// mesh_at(faces) -> (V, F): the finest level with at most `faces` faces (between
    /// `n_base_faces` and `n_full_faces`).
    fn mesh_at<'py>(
        &self,
        py: Python<'py>,
        faces: usize,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let m = py.detach(|| self.pm.mesh_at(faces)).map_err(to_py)?;
        Ok((convert::rows_out(py, m.positions())?, convert::faces_out(py, m.faces())?))
    }

    /// Faces of the base (coarsest) mesh.
    #[getter]
    fn n_base_faces(&self) -> usize {
        self.pm.n_base_faces()
    }

    /// Faces of the full mesh.
    #[getter]
    fn n_full_faces(&self) -> usize {
        self.pm.n_full_faces()
    }

    /// Vertex splits from the base to the full mesh.
    #[getter]
    fn n_splits(&self) -> usize {
        self.pm.splits().len()
    }
}
