//! Shape deformation: the `ARAP` solver (libigl's `ARAP` / `arap_precomputation` +
//! `arap_solve`), the prefactored `KHarmonic` solver, and `biharmonic_coordinates`. The
//! one-shot k-harmonic deformation is also [`crate::parameterization::harmonic`] with
//! displacements as the handle values, as in libigl. Cages and skeletons are
//! [`crate::cage`] and [`crate::skinning`].

use meridian_deformation::{
    Acceleration, ArapEnergy, ArapParams, ArapSolver, BiharmonicCoordinates, KHarmonic,
    KHarmonicParams, Unhandled,
};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::convert;
use crate::errors::to_py;

/// ARAP(V, F, b, energy="spokes_and_rims", max_iter=100, tolerance=1e-6, acceleration=True)
///
/// As-rigid-as-possible deformation (Sorkine & Alexa 2007) with the handle vertices `b`,
/// factored once: each `solve(bc)` moves the handles to `bc` `(len(b), 3)` and iterates local
/// (best rotations) and global (one back-substitution) steps from the rest shape, or from
/// `initial_guess`. `energy`: `"spokes"`, `"spokes_and_rims"` (libigl's default for surfaces)
/// or `"elements"` (per face). Iterations stop when the relative energy change is below
/// `tolerance` or after `max_iter`. `acceleration`: `True` or `"anderson"` (default: Anderson
/// mixing, Peng et al. 2018), `"lbfgs"` (L-BFGS preconditioned by the global system, Liu et
/// al. 2017: fewer iterations with the spokes energies, may stall with `"elements"`) or
/// `False` (plain iterations); the accelerated modes fall back to the plain step whenever the
/// energy would rise. For libigl's exact behaviour (10 plain iterations) pass
/// `max_iter=10, tolerance=0, acceleration=False`.
///
/// >>> arap = meridian.ARAP(V, F, b)
/// >>> U = arap.solve(bc)
/// >>> U, energies = arap.solve(bc, return_energies=True)
#[pyclass(frozen, module = "meridian", name = "ARAP")]
pub struct Arap {
    solver: ArapSolver,
    n: usize,
}

/// `True`/`"anderson"`/None (the default), `"lbfgs"`, or `False`/`"none"`.
fn acceleration_mode(a: Option<&Bound<'_, PyAny>>) -> PyResult<Acceleration> {
    let Some(a) = a.filter(|a| !a.is_none()) else {
        return Ok(Acceleration::default());
    };
    if let Ok(b) = a.extract::<bool>() {
        return Ok(if b { Acceleration::default() } else { Acceleration::None });
    }
    match a.extract::<String>().as_deref() {
        Ok("anderson") => Ok(Acceleration::default()),
        Ok("lbfgs") => Ok(Acceleration::Lbfgs(meridian_deformation::arap::DEFAULT_WINDOW)),
        Ok("none") => Ok(Acceleration::None),
        _ => Err(PyValueError::new_err(format!(
            "acceleration: expected True, False, \"anderson\" or \"lbfgs\", got {}",
            a.repr()?
        ))),
    }
}

#[pymethods]
impl Arap {
    #[new]
    #[pyo3(signature = (v, f, b, energy = "spokes_and_rims", max_iter = 100, tolerance = 1e-6, acceleration = None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        v: &Bound<'_, PyAny>,
        f: &Bound<'_, PyAny>,
        b: &Bound<'_, PyAny>,
        energy: &str,
        max_iter: usize,
        tolerance: f64,
        acceleration: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let energy = match energy {
            "spokes" => ArapEnergy::Spokes,
            "spokes_and_rims" => ArapEnergy::SpokesAndRims,
            "elements" => ArapEnergy::Elements,
            other => {
                return Err(PyValueError::new_err(format!(
                    "energy: unknown {other:?}; use \"spokes\", \"spokes_and_rims\" or \"elements\""
                )));
            }
        };
        let params = ArapParams {
            energy,
            max_iterations: max_iter,
            tolerance,
            acceleration: acceleration_mode(acceleration)?,
            ..Default::default()
        };
        let mesh = convert::mesh(v, f)?;
        let handles = convert::indices(b, "b", Some(mesh.n_vertices()))?;
        let n = mesh.n_vertices();
        let solver = py.detach(|| ArapSolver::new(&mesh, &handles, &params)).map_err(to_py)?;
        Ok(Self { solver, n })
    }

    /// solve(bc, initial_guess=None, return_energies=False) -> U or (U, energies)
    ///
    /// The deformed positions `U` `(n, 3)` with the handles at `bc` `(len(b), 3)`; with
    /// `return_energies`, also the energy after every iteration `(iterations,)`.
    #[pyo3(signature = (bc, initial_guess = None, return_energies = false))]
    fn solve<'py>(
        &self,
        py: Python<'py>,
        bc: &Bound<'py, PyAny>,
        initial_guess: Option<&Bound<'py, PyAny>>,
        return_energies: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        let targets = convert::points(bc, "bc")?;
        let initial = match initial_guess {
            Some(g) if !g.is_none() => Some(convert::points(g, "initial_guess")?),
            _ => None,
        };
        if let Some(g) = &initial
            && g.len() != self.n
        {
            return Err(PyValueError::new_err(format!(
                "initial_guess: expected {} rows (one per vertex), got {}",
                self.n,
                g.len()
            )));
        }
        let out = py
            .detach(|| match &initial {
                Some(g) => self.solver.deform_from(&targets, g),
                None => self.solver.deform(&targets),
            })
            .map_err(to_py)?;
        let u = convert::rows_out(py, &out.positions)?;
        if return_energies {
            let e = convert::vec_out(py, out.energies);
            return Ok(pyo3::types::PyTuple::new(py, [u, e])?.into_any());
        }
        Ok(u)
    }
}

/// KHarmonic(V, F, b, k=2)
///
/// k-harmonic deformation (k = 1 harmonic, 2 biharmonic, 3 triharmonic: minimise
/// `∫‖Δᵏd‖²` of the displacement `d`, with libigl's `harmonic` Laplacian and Voronoi mass),
/// factored once for the handle vertices `b`: each `solve(bc)` is one back-substitution, so
/// dragging handles interactively costs milliseconds per pose. Components without a handle
/// stay where they are. `meridian.harmonic(V, F, b, bc - V[b], k) + V` gives the same result
/// without keeping the factor.
///
/// >>> kh = meridian.KHarmonic(V, F, b, k=2)
/// >>> U = kh.solve(bc)
#[pyclass(frozen, module = "meridian", name = "KHarmonic")]
pub struct KHarmonicSolver {
    solver: KHarmonic,
}

#[pymethods]
impl KHarmonicSolver {
    #[new]
    #[pyo3(signature = (v, f, b, k = 2))]
    fn new(
        py: Python<'_>,
        v: &Bound<'_, PyAny>,
        f: &Bound<'_, PyAny>,
        b: &Bound<'_, PyAny>,
        k: u32,
    ) -> PyResult<Self> {
        let mesh = convert::mesh(v, f)?;
        let handles = convert::indices(b, "b", Some(mesh.n_vertices()))?;
        let params = KHarmonicParams::with_k(k);
        let solver = py.detach(|| KHarmonic::new(&mesh, &handles, &params)).map_err(to_py)?;
        Ok(Self { solver })
    }

    /// solve(bc) -> U
    ///
    /// The deformed positions `U` `(n, 3)` with the handles moved to `bc` `(len(b), 3)`.
    fn solve<'py>(&self, py: Python<'py>, bc: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let targets = convert::points(bc, "bc")?;
        let u = py.detach(|| self.solver.deform(&targets)).map_err(to_py)?;
        convert::rows_out(py, &u)
    }

    /// The order k.
    #[getter]
    fn k(&self) -> u32 {
        self.solver.k()
    }
}

/// biharmonic_coordinates(V, F, S, k=2) -> W
///
/// Biharmonic coordinates (Wang et al. 2015, libigl's `biharmonic_coordinates(V, T, S, k)`):
/// `S` is a list of handles, each a list of vertex indices: one vertex is a point handle (one
/// column of `W`), several a region moving by one affine map (four columns: its `x, y, z, 1`).
/// The deformed mesh is `W @ dofs`, with a point handle's row its target and a region's four
/// rows `[Aᵀ; tᵀ]` of its map `x ↦ A x + t`. On a flat mesh this equals libigl's (whose region
/// columns are `x, y, 1` for 2-D input) to about 1e-13; k = 3 is supported (libigl's returns
/// nothing). Components without a handle raise `ValueError`.
///
/// >>> W = meridian.biharmonic_coordinates(V, F, [[0, 1, 2, 3], [100], [120]])
#[pyfunction]
#[pyo3(signature = (v, f, s, k = 2))]
pub fn biharmonic_coordinates<'py>(
    py: Python<'py>,
    v: &Bound<'py, PyAny>,
    f: &Bound<'py, PyAny>,
    s: Vec<Bound<'py, PyAny>>,
    k: u32,
) -> PyResult<Bound<'py, PyAny>> {
    let mesh = convert::mesh(v, f)?;
    let handles = s
        .iter()
        .enumerate()
        .map(|(i, h)| convert::indices(h, &format!("S[{i}]"), Some(mesh.n_vertices())))
        .collect::<PyResult<Vec<_>>>()?;
    let bc = py
        .detach(|| BiharmonicCoordinates::new(&mesh, &handles, k, Unhandled::Error))
        .map_err(to_py)?;
    convert::mat_out(py, &bc.weights().to_owned())
}
