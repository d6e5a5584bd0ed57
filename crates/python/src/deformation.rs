//! Shape deformation: the `ARAP` solver (libigl's `ARAP` / `arap_precomputation` +
//! `arap_solve`). The k-harmonic deformation is [`crate::parameterization::harmonic`] with
//! displacements as the handle values, as in libigl.

use meridian_deformation::{Acceleration, ArapEnergy, ArapParams, ArapSolver};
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
/// `tolerance` or after `max_iter`; with `acceleration` (default) Anderson mixing (Peng et al.
/// 2018) is used, falling back to the plain step whenever the energy would rise. For libigl's
/// exact behaviour (10 plain iterations) pass `max_iter=10, tolerance=0, acceleration=False`.
///
/// >>> arap = meridian.ARAP(V, F, b)
/// >>> U = arap.solve(bc)
/// >>> U, energies = arap.solve(bc, return_energies=True)
#[pyclass(frozen, module = "meridian", name = "ARAP")]
pub struct Arap {
    solver: ArapSolver,
    n: usize,
}

#[pymethods]
impl Arap {
    #[new]
    #[pyo3(signature = (v, f, b, energy = "spokes_and_rims", max_iter = 100, tolerance = 1e-6, acceleration = true))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        v: &Bound<'_, PyAny>,
        f: &Bound<'_, PyAny>,
        b: &Bound<'_, PyAny>,
        energy: &str,
        max_iter: usize,
        tolerance: f64,
        acceleration: bool,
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
            acceleration: if acceleration { Acceleration::default() } else { Acceleration::None },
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
        let u = convert::points_out(py, &out.positions)?;
        if return_energies {
            let e = convert::vec_out(py, out.energies);
            return Ok(pyo3::types::PyTuple::new(py, [u, e])?.into_any());
        }
        Ok(u)
    }
}
