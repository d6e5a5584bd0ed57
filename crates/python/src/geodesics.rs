//! Geodesic distances: `HeatMethodDistanceSolver` (potpourri3d's `MeshHeatMethodDistanceSolver`,
//! also under that name) and `exact_geodesic` (libigl's).

use meridian_geodesics::{
    Boundary, ExactGeodesics, ExactParams, HeatParams, HeatSolver, LaplacianKind, SurfacePoint,
};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::convert;
use crate::errors::to_py;

/// HeatMethodDistanceSolver(V, F, t_coef=1.0, use_robust=False, boundary="average")
///
/// The heat method (Crane et al. 2013), factored once: `compute_distance(v)` then costs two
/// back-substitutions. `v` is one vertex index or a sequence of them (several sources: the
/// distance to the nearest). `t_coef` scales the time step `t = t_coef · h²` (`h` the mean edge
/// length); `use_robust=True` uses the intrinsic Delaunay Laplacian (as potpourri3d's
/// default); `boundary` is `"neumann"`, `"dirichlet"` or `"average"` (Crane et al. §3.4).
/// The mass is barycentric, as geometry-central's. Safe to call from several threads at once:
/// each solve releases the GIL.
///
/// >>> solver = meridian.HeatMethodDistanceSolver(V, F)
/// >>> d = solver.compute_distance(0)          # (n,) float64
/// >>> d2 = solver.compute_distance([0, 17])   # distance to the nearer of two sources
#[pyclass(frozen, module = "meridian")]
pub struct HeatMethodDistanceSolver {
    solver: HeatSolver,
    n: usize,
}

fn vertex_sources(v: &Bound<'_, PyAny>, n: usize) -> PyResult<Vec<SurfacePoint>> {
    let idx = convert::indices(v, "v", Some(n))?;
    if idx.is_empty() {
        return Err(PyValueError::new_err("v: give at least one source vertex"));
    }
    Ok(idx.into_iter().map(SurfacePoint::Vertex).collect())
}

#[pymethods]
impl HeatMethodDistanceSolver {
    #[new]
    #[pyo3(signature = (v, f, t_coef = 1.0, use_robust = false, boundary = "average"))]
    fn new(
        py: Python<'_>,
        v: &Bound<'_, PyAny>,
        f: &Bound<'_, PyAny>,
        t_coef: f64,
        use_robust: bool,
        boundary: &str,
    ) -> PyResult<Self> {
        let boundary = match boundary {
            "average" => Boundary::Average,
            "neumann" => Boundary::Neumann,
            "dirichlet" => Boundary::Dirichlet,
            other => {
                return Err(PyValueError::new_err(format!(
                    "boundary: unknown {other:?}; use \"average\", \"neumann\" or \"dirichlet\""
                )));
            }
        };
        let laplacian =
            if use_robust { LaplacianKind::IntrinsicDelaunay } else { LaplacianKind::Cotan };
        let params = HeatParams { time_factor: t_coef, laplacian, boundary, ..Default::default() };
        let mesh = convert::mesh(v, f)?;
        let n = mesh.n_vertices();
        let solver = py.detach(|| HeatSolver::new(&mesh, &params)).map_err(to_py)?;
        Ok(Self { solver, n })
    }

    /// compute_distance(v) -> (n,) float64
    ///
    /// Distances from vertex `v` (an index, or a sequence of indices for several sources).
    fn compute_distance<'py>(
        &self,
        py: Python<'py>,
        v: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let sources = vertex_sources(v, self.n)?;
        let d = py.detach(|| self.solver.distance(&sources)).map_err(to_py)?;
        Ok(convert::vec_out(py, d))
    }

    /// compute_distance_multisource(v_list) -> (n,) float64
    ///
    /// potpourri3d's name for `compute_distance` with several sources.
    fn compute_distance_multisource<'py>(
        &self,
        py: Python<'py>,
        v_list: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.compute_distance(py, v_list)
    }

    /// The time step `t` the solver factored.
    #[getter]
    fn time_step(&self) -> f64 {
        self.solver.time_step()
    }
}

/// exact_geodesic(V, F, VS, FS=None, VT=None, FT=None) -> float64 array
///
/// Exact polyhedral geodesic distances (Mitchell, Mount & Papadimitriou; Surazhsky et al.'s
/// window propagation) from the source vertices `VS`, as libigl's `exact_geodesic`. Without
/// `VT`, the distance at every vertex `(n,)`; with `VT`, at those vertices. Face sources and
/// targets (`FS`, `FT`) are not supported: pass `None` or empty arrays (anything else raises
/// `ValueError`).
///
/// >>> d = meridian.exact_geodesic(V, F, np.array([0]))
#[pyfunction]
#[pyo3(signature = (v, f, vs, fs = None, vt = None, ft = None))]
pub fn exact_geodesic<'py>(
    py: Python<'py>,
    v: &Bound<'py, PyAny>,
    f: &Bound<'py, PyAny>,
    vs: &Bound<'py, PyAny>,
    fs: Option<&Bound<'py, PyAny>>,
    vt: Option<&Bound<'py, PyAny>>,
    ft: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    for (name, a) in [("FS", fs), ("FT", ft)] {
        if let Some(a) = a
            && !a.is_none()
            && !convert::indices(a, name, None)?.is_empty()
        {
            return Err(PyValueError::new_err(format!(
                "{name}: face sources and targets are not supported; use vertex indices"
            )));
        }
    }
    let mesh = convert::mesh(v, f)?;
    let n = mesh.n_vertices();
    let sources = vertex_sources(vs, n)?;
    let targets = match vt {
        Some(t) if !t.is_none() => Some(convert::indices(t, "VT", Some(n))?),
        _ => None,
    };
    let d = py
        .detach(|| -> meridian_geodesics::Result<Vec<f64>> {
            let field = ExactGeodesics::new(&mesh)?
                .propagate(&sources, &ExactParams { max_distance: None, distances_only: true })?;
            let all = field.distances();
            Ok(match &targets {
                Some(t) => t.iter().map(|&i| all[i as usize]).collect(),
                None => all.to_vec(),
            })
        })
        .map_err(to_py)?;
    Ok(convert::vec_out(py, d))
}
