//! DeepSDF on the CPU: `sdf_samples` (training data of one mesh) and the `SdfModel` class
//! (train, save, load, evaluate, extract), on the crate `meridian-neural-sdf`.

use std::path::PathBuf;

use meridian_mesh_core::MeshError;
use meridian_mesh_core::TriMesh;
use meridian_neural_sdf::NeuralSdfError;
use meridian_neural_sdf::data::{self, DataParams};
use meridian_neural_sdf::extract::{Extraction, extract};
use meridian_neural_sdf::interpolate::{MeshTopology, interpolate};
use meridian_neural_sdf::model::Model;
use meridian_neural_sdf::network::Architecture;
use meridian_neural_sdf::path::{PathParams, keep_genus_path};
use meridian_neural_sdf::train::{TrainParams, train};
use numpy::{PyArray1, PyArrayMethods};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::convert;
use crate::errors::to_py;

/// At most this many training samples per call (about 16 bytes each), unless raised.
const MAX_SAMPLES: usize = 50_000_000;

/// A step's topology as a dict with the keys of `meridian sdf interpolate`'s table (`genus` is
/// `None` for a non-manifold or empty level set).
fn topology_dict<'py>(py: Python<'py>, t: &MeshTopology) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("chi", t.chi)?;
    d.set_item("genus", t.genus)?;
    d.set_item("components", t.components)?;
    d.set_item("boundary_loops", t.boundary_loops)?;
    d.set_item("faces", t.faces)?;
    Ok(d)
}

/// The mesh as `(V, F)`, or `None`.
fn mesh_tuple<'py>(py: Python<'py>, m: Option<&TriMesh>) -> PyResult<Bound<'py, PyAny>> {
    match m {
        None => Ok(py.None().into_bound(py)),
        Some(m) => Ok(pyo3::types::PyTuple::new(
            py,
            [convert::rows_out(py, m.positions())?, convert::faces_out(py, m.faces())?],
        )?
        .into_any()),
    }
}

/// sdf_samples(V, F, radius=0.02, copies=5, sigma=0.02, uniform_ratio=1.0, seed=0,
/// max_samples=50_000_000) -> (points, sdf)
///
/// DeepSDF's training samples of one mesh, in the normalised cube `[−1, 1]³` the network sees
/// (the mesh centred and scaled to fit 0.9 of it): blue-noise surface samples of separation
/// `radius`, `copies` Gaussian-jittered copies of each (σ = `sigma`), and `uniform_ratio` times
/// as many uniform points in the cube, shuffled. The signed distances are negative inside:
/// pseudo-normal sign on closed meshes, winding-number sign on open ones. Returns float32
/// `(n, 3)` and `(n,)`. A count beyond `max_samples` is refused before allocating.
///
/// >>> P, S = meridian.sdf_samples(V, F, radius=0.05)
#[pyfunction]
#[pyo3(signature = (v, f, radius = 0.02, copies = 5, sigma = 0.02, uniform_ratio = 1.0, seed = 0, max_samples = MAX_SAMPLES))]
#[allow(clippy::too_many_arguments)]
pub fn sdf_samples<'py>(
    py: Python<'py>,
    v: &Bound<'py, PyAny>,
    f: &Bound<'py, PyAny>,
    radius: f64,
    copies: usize,
    sigma: f64,
    uniform_ratio: f64,
    seed: u64,
    max_samples: usize,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    let mesh = convert::mesh(v, f)?;
    let params = DataParams { radius, copies, sigma, uniform_ratio, seed, ..Default::default() };
    let d = py
        .detach(|| data::build(&[mesh], &["mesh".to_string()], &params, max_samples))
        .map_err(to_py)?;
    Ok((convert::rows_out(py, &d.points)?, PyArray1::from_vec(py, d.sdf).into_any()))
}

/// SdfModel: a DeepSDF auto-decoder with one latent code per shape.
///
/// Make one with `SdfModel.train([(V, F), ...])` or `SdfModel.load(path)` (a model written by
/// `save` or by `meridian sdf train`); a file of another architecture or a truncated one is
/// refused with `ValueError`.
///
/// >>> model = meridian.SdfModel.train([(V1, F1), (V2, F2)], epochs=100)
/// >>> d = model.evaluate(np.zeros((1, 3)), shape=0)
/// >>> V, F = model.extract(shape=1, resolution=128)
#[pyclass(frozen, module = "meridian")]
pub struct SdfModel {
    model: Model,
}

impl SdfModel {
    /// An interpolation endpoint: a shape index, or a code array (`default` when None).
    fn endpoint(
        &self,
        x: Option<&Bound<'_, PyAny>>,
        default: usize,
        what: &str,
    ) -> PyResult<Vec<f32>> {
        let Some(x) = x.filter(|x| !x.is_none()) else {
            return self.code(Some(default), None);
        };
        if let Ok(i) = x.extract::<usize>() {
            return self.code(Some(i), None);
        }
        self.code(None, Some(x)).map_err(|e| {
            PyValueError::new_err(format!("{what}: a shape index or a latent code: {e}"))
        })
    }

    /// The code of `shape`, or `z` when given (length checked).
    fn code(&self, shape: Option<usize>, z: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<f32>> {
        match (shape, z) {
            (Some(_), Some(z)) if !z.is_none() => {
                Err(PyValueError::new_err("give either shape or z, not both"))
            }
            (_, Some(z)) if !z.is_none() => {
                let m = convert::matrix(z, "z", None)?;
                let code: Vec<f32> = (0..m.nrows()).map(|i| m[(i, 0)] as f32).collect();
                if m.ncols() != 1 || code.len() != self.model.latent_dim() {
                    return Err(PyValueError::new_err(format!(
                        "z: expected {} values (the latent size), got shape ({}, {})",
                        self.model.latent_dim(),
                        m.nrows(),
                        m.ncols()
                    )));
                }
                Ok(code)
            }
            (s, _) => Ok(self.model.latent(s.unwrap_or(0)).map_err(to_py)?.to_vec()),
        }
    }
}

#[pymethods]
impl SdfModel {
    /// SdfModel.train(meshes, epochs=500, latent=16, hidden=124, layers=8, batch_size=16384,
    /// radius=0.02, seed=0) -> SdfModel
    ///
    /// Samples every `(V, F)` of `meshes` (as `sdf_samples`), then trains the network and the
    /// codes together with the original project's loss and Adam settings. Deterministic for a
    /// seed, for any thread count.
    #[staticmethod]
    #[pyo3(name = "train", signature = (meshes, epochs = 500, latent = 16, hidden = 124, layers = 8, batch_size = 16384, radius = 0.02, seed = 0))]
    #[allow(clippy::too_many_arguments)]
    fn train_new(
        py: Python<'_>,
        meshes: Vec<(Bound<'_, PyAny>, Bound<'_, PyAny>)>,
        epochs: usize,
        latent: usize,
        hidden: usize,
        layers: usize,
        batch_size: usize,
        radius: f64,
        seed: u64,
    ) -> PyResult<Self> {
        let meshes: Vec<TriMesh> =
            meshes.iter().map(|(v, f)| convert::mesh(v, f)).collect::<PyResult<_>>()?;
        let names: Vec<String> = (0..meshes.len()).map(|i| format!("shape{i}")).collect();
        let arch = Architecture {
            latent_dim: latent,
            hidden,
            layers,
            skip: (layers >= 2).then_some(layers / 2),
            ..Default::default()
        };
        let tp = TrainParams { epochs, batch_size, seed, ..Default::default() };
        let dp = DataParams { radius, seed, ..Default::default() };
        let model = py
            .detach(|| -> meridian_neural_sdf::Result<Model> {
                let samples = data::build(&meshes, &names, &dp, MAX_SAMPLES)?;
                let mut model = Model::new(&arch, samples.shapes.clone(), &tp, &dp)?;
                let losses = train(&mut model, &samples, &tp, |_| {})?;
                model.settings.losses = losses;
                Ok(model)
            })
            .map_err(to_py)?;
        Ok(Self { model })
    }

    /// SdfModel.load(path) -> SdfModel
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        let model = py.detach(|| Model::load(&path)).map_err(to_py)?;
        Ok(Self { model })
    }

    /// save(path): the tensors (safetensors) and a JSON of the settings beside them.
    fn save(&self, py: Python<'_>, path: PathBuf) -> PyResult<()> {
        py.detach(|| self.model.save(&path)).map_err(to_py)
    }

    /// Number of shapes (latent codes).
    #[getter]
    fn n_shapes(&self) -> usize {
        self.model.n_shapes()
    }

    /// Latent size.
    #[getter]
    fn latent_dim(&self) -> usize {
        self.model.latent_dim()
    }

    /// The training loss of every epoch (empty for a model never trained).
    #[getter]
    fn losses(&self) -> Vec<f64> {
        self.model.settings.losses.clone()
    }

    /// latent(i) -> (latent_dim,) float32: the code of shape `i`.
    fn latent<'py>(&self, py: Python<'py>, i: usize) -> PyResult<Bound<'py, PyAny>> {
        let z = self.model.latent(i).map_err(to_py)?.to_vec();
        Ok(PyArray1::from_vec(py, z).into_any())
    }

    /// evaluate(points, shape=None, z=None) -> (n,) float32
    ///
    /// The network's signed distance at `points` `(n, 3)` (in the normalised cube) for the code
    /// of `shape` (default 0) or the code `z`.
    #[pyo3(signature = (points, shape = None, z = None))]
    fn evaluate<'py>(
        &self,
        py: Python<'py>,
        points: &Bound<'py, PyAny>,
        shape: Option<usize>,
        z: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let code = self.code(shape, z)?;
        let p: Vec<[f32; 3]> = convert::points(points, "points")?
            .iter()
            .map(|q| [q.x as f32, q.y as f32, q.z as f32])
            .collect();
        let d = py.detach(|| self.model.evaluate(&code, &p)).map_err(to_py)?;
        Ok(PyArray1::from_vec(py, d).into_any())
    }

    /// extract(shape=None, z=None, resolution=128) -> (V, F)
    ///
    /// The zero level set of the code of `shape` (default 0) or of `z`, by marching cubes on a
    /// `resolution`³ grid of `[−1, 1]³` (coarse to fine: only blocks near the surface are
    /// evaluated densely). Raises `RuntimeError` when the level set misses the grid (an
    /// untrained network, or a code far from every shape).
    #[pyo3(signature = (shape = None, z = None, resolution = 128))]
    fn extract<'py>(
        &self,
        py: Python<'py>,
        shape: Option<usize>,
        z: Option<&Bound<'py, PyAny>>,
        resolution: usize,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let code = self.code(shape, z)?;
        let params = Extraction { resolution, ..Default::default() };
        let mesh = py.detach(|| extract(&self.model, &code, &params)).map_err(|e| match e {
            // A valid code whose level set misses the grid (an untrained or far code): a
            // numerical outcome, not bad input.
            NeuralSdfError::Mesh(MeshError::Empty { what }) => PyRuntimeError::new_err(format!(
                "no surface to extract: {what} (the code's network is positive or negative \
                 everywhere in [-1, 1]^3; train longer or pick another code)"
            )),
            e => to_py(e),
        })?;
        Ok((convert::rows_out(py, mesh.positions())?, convert::faces_out(py, mesh.faces())?))
    }

    /// interpolate(a=0, b=1, steps=9, resolution=64) -> (table, meshes)
    ///
    /// The straight walk `z(t) = (1 − t) z_a + t z_b` between the codes of shapes `a` and `b`
    /// (or codes given as arrays), `t = i / (steps − 1)`: each step extracted on a
    /// `resolution`³ grid and measured exactly (marching cubes + topology, not predicted).
    /// `table` is a list of one dict per step with the keys `t`, `chi`, `genus` (None when
    /// the level set is not manifold or empty), `components`, `boundary_loops`, `faces` and
    /// `genus_changed` (the genus differs from the previous step's); `meshes` the `(V, F)` of
    /// each step, None for an empty level set. As `meridian sdf interpolate`.
    ///
    /// >>> table, meshes = model.interpolate(0, 1, steps=9)
    /// >>> [row["genus"] for row in table]
    #[pyo3(signature = (a = None, b = None, steps = 9, resolution = 64))]
    fn interpolate<'py>(
        &self,
        py: Python<'py>,
        a: Option<&Bound<'py, PyAny>>,
        b: Option<&Bound<'py, PyAny>>,
        steps: usize,
        resolution: usize,
    ) -> PyResult<(Bound<'py, PyList>, Bound<'py, PyList>)> {
        let (za, zb) = (self.endpoint(a, 0, "a")?, self.endpoint(b, 1, "b")?);
        let params = Extraction { resolution, ..Default::default() };
        let out =
            py.detach(|| interpolate(&self.model, &za, &zb, steps, &params)).map_err(to_py)?;
        let changes = out.genus_changes();
        let table = PyList::empty(py);
        for (i, step) in out.steps.iter().enumerate() {
            let d = topology_dict(py, &step.topology)?;
            d.set_item("t", step.t)?;
            d.set_item("genus_changed", changes.contains(&i))?;
            table.append(d)?;
        }
        let meshes = PyList::empty(py);
        for m in &out.meshes {
            meshes.append(mesh_tuple(py, m.as_ref())?)?;
        }
        Ok((table, meshes))
    }

    /// keep_genus_path(a=0, b=1, resolution=64, budget=400, seed=0) -> dict
    ///
    /// A path in latent space from the code of `a` to that of `b` (shape indices or code
    /// arrays of the same topology) along which every sampled step's extracted mesh keeps the
    /// endpoints' genus, components and boundary loops: failing segments are subdivided and
    /// bent away from the steps that break it, at most `budget` extractions. Returns a dict:
    /// `found` (bool), `reason` (why not, or None), `waypoints` `(k, latent)` float32,
    /// `steps` (one dict per sampled step: `segment`, `z`, and the topology keys of
    /// `interpolate`), `length` and `straight_length` (Euclidean, in latent space),
    /// `extractions` and `target` (the endpoints' topology). As `meridian sdf path
    /// --keep-genus`; when no path is found it says so rather than return a broken one.
    ///
    /// >>> path = model.keep_genus_path(0, 1)
    /// >>> path["found"], [s["genus"] for s in path["steps"]]
    #[pyo3(signature = (a = None, b = None, resolution = 64, budget = 400, seed = 0))]
    fn keep_genus_path<'py>(
        &self,
        py: Python<'py>,
        a: Option<&Bound<'py, PyAny>>,
        b: Option<&Bound<'py, PyAny>>,
        resolution: usize,
        budget: usize,
        seed: u64,
    ) -> PyResult<Bound<'py, PyDict>> {
        let (za, zb) = (self.endpoint(a, 0, "a")?, self.endpoint(b, 1, "b")?);
        let params = PathParams {
            budget,
            seed,
            extraction: Extraction { resolution, ..Default::default() },
            ..Default::default()
        };
        let path = py.detach(|| keep_genus_path(&self.model, &za, &zb, &params)).map_err(to_py)?;
        let d = PyDict::new(py);
        d.set_item("found", path.found)?;
        d.set_item("reason", path.reason.as_deref())?;
        let dim = self.model.latent_dim();
        let flat: Vec<f32> = path.waypoints.iter().flatten().copied().collect();
        let n = path.waypoints.len();
        d.set_item("waypoints", PyArray1::from_vec(py, flat).reshape([n, dim])?)?;
        let steps = PyList::empty(py);
        for s in &path.steps {
            let row = topology_dict(py, &s.topology)?;
            row.set_item("segment", s.segment)?;
            row.set_item("z", PyArray1::from_vec(py, s.z.clone()))?;
            steps.append(row)?;
        }
        d.set_item("steps", steps)?;
        d.set_item("length", path.length)?;
        d.set_item("straight_length", path.straight_length)?;
        d.set_item("extractions", path.extractions)?;
        d.set_item("target", topology_dict(py, &path.target)?)?;
        Ok(d)
    }
}
