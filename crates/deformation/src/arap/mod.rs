//! As-rigid-as-possible deformation (Sorkine & Alexa 2007) by local-global iterations, with
//! Anderson acceleration (Peng et al. 2018) on by default.
//!
//! [`ArapSolver::new`] factors the global system `(−L) u = rhs` (the cotangent Laplacian's free
//! block for the handles) once; each iteration of [`ArapSolver::deform`] is one local step (the
//! best rotation of every vertex or face from its 3 × 3 covariance, reflections removed, in
//! parallel) and one back-substitution. The iteration stops when the energy's relative change
//! falls to the tolerance, or at the iteration cap, and returns the energy of every iteration.
//!
//! Plain iterations match libigl's `arap_solve` step for step (same energies, same start: the
//! initial guess with the handles on their targets, [`ArapParams::snap_handles`]). Anderson acceleration treats
//! one local-global iteration as a fixed-point map `G` on the positions and extrapolates from
//! the last [`Acceleration::Anderson`] window of iterates, over-relaxed (mixing 2, see
//! `MIXING`); the safeguard keeps the plain image whenever the extrapolated point would not lower
//! the energy, so the energy never rises. [`Acceleration::Lbfgs`] is the alternative: L-BFGS on
//! the energy with the global system as the initial Hessian (`lbfgs.rs`), also one solve per
//! iteration.

mod anderson;
mod lbfgs;
mod terms;

use faer::Mat;
use meridian_mesh_core::TriMesh;
use meridian_mesh_core::nalgebra::{Matrix3, Point3};
use meridian_operators::laplacian::{Degenerate, corner_cotangents, cotan_laplacian_from_corners};
use meridian_operators::solver::FixedSystem;

use crate::error::{DeformError, Result};
use crate::handles::{FixedSet, Unhandled};
use anderson::Anderson;
use meridian_operators::solver::negated;
use terms::Terms;

/// Which ARAP energy: which edges each rotation sees.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ArapEnergy {
    /// One rotation per vertex, over the edges at the vertex (Sorkine & Alexa 2007).
    Spokes,
    /// One rotation per vertex, over every edge of the faces at the vertex (Chao et al. 2010;
    /// libigl's default for triangle meshes in 3D).
    #[default]
    SpokesAndRims,
    /// One rotation per face (libigl's default for planar and tetrahedral meshes).
    Elements,
}

/// Acceleration of the local-global iteration.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Acceleration {
    /// Plain local-global iterations (libigl's `arap_solve`).
    None,
    /// Anderson acceleration with this many previous iterates (Peng et al. use 5 to 10).
    Anderson(usize),
    /// L-BFGS on the energy with this many curvature pairs, the global system (scaled by ½)
    /// as the initial Hessian and a backtracking (Armijo) line search (Liu, Bouaziz & Kavan
    /// 2017); the safeguard is the same plain image. One back-substitution per iteration, as
    /// the other modes. Fewer iterations than Anderson with the spokes and spokes-and-rims
    /// energies (the energy of 50 plain iterations in 11-13 instead of 13-16 on
    /// `testing::anderson_cases`); with the elements energy it can stall (the bar: 46).
    Lbfgs(usize),
}

impl Default for Acceleration {
    fn default() -> Self {
        Acceleration::Anderson(DEFAULT_WINDOW)
    }
}

/// The default Anderson window.
pub const DEFAULT_WINDOW: usize = 6;

/// The Anderson mixing `β` of the accelerated point `x̄ + β f̄` (see `anderson.rs`).
///
/// Over-relaxed because the local-global step is short: its global system `mult · (−L)` majorises
/// the energy's Hessian (the rotations' response to a displacement, which the step ignores, only
/// lowers the curvature), most of all along the soft bending modes that ARAP is slow on. On the
/// Anderson cases (`testing::anderson_cases`) `β = 2` reaches the energy of 50 plain iterations
/// 1-3 iterations sooner than `β = 1` (camel head 15 → 14, armadillo 18 → 15); 1.3, 1.6, 1.8,
/// 2.2 and 2.5 were measured too, and 2 is the best or tied on all but one case. The safeguard
/// catches the steps that overshoot.
pub(crate) const MIXING: f64 = 2.0;

/// Options of [`ArapSolver`].
#[derive(Clone, Copy, Debug)]
pub struct ArapParams {
    /// The energy.
    pub energy: ArapEnergy,
    /// Most local-global iterations (global solves).
    pub max_iterations: usize,
    /// Stop when the energy changes by at most this fraction between iterations (0: run
    /// `max_iterations`).
    pub tolerance: f64,
    /// Anderson acceleration (default) or plain iterations.
    pub acceleration: Acceleration,
    /// What happens to components without a handle.
    pub unhandled: Unhandled,
    /// Put the handles on their targets in the initial guess before the first local step, as
    /// libigl's `arap_solve` does (the default). `false` fits the first rotations to the
    /// initial guess as given: from the rest shape they are the identity and the first iterate
    /// is the Laplacian-editing solution. Neither start wins everywhere: on the bent sheet and
    /// torus of the tests `false` ends 10 iterations lower, on the capsule with the elements
    /// energy 50% higher after 20.
    pub snap_handles: bool,
}

impl Default for ArapParams {
    fn default() -> Self {
        Self {
            energy: ArapEnergy::default(),
            max_iterations: 100,
            tolerance: 1e-6,
            acceleration: Acceleration::default(),
            unhandled: Unhandled::Stay,
            snap_handles: true,
        }
    }
}

impl ArapParams {
    /// Plain iterations, exactly `n` of them: libigl's `arap_solve` with `max_iter = n`.
    pub fn plain(n: usize) -> Self {
        Self {
            max_iterations: n,
            tolerance: 0.0,
            acceleration: Acceleration::None,
            snap_handles: true,
            ..Self::default()
        }
    }
}

/// The outcome of [`ArapSolver::deform`].
#[derive(Clone, Debug)]
pub struct ArapResult {
    /// Deformed positions, the handles at their targets.
    pub positions: Vec<Point3<f64>>,
    /// Energy after each iteration (with the best rotations for those positions): one entry per
    /// global solve, non-increasing after the first.
    pub energies: Vec<f64>,
    /// True when the relative energy change reached the tolerance before the iteration cap.
    pub converged: bool,
    /// Iterations whose accelerated point was accepted.
    pub accelerated: usize,
    /// Iterations where the safeguard rejected the accelerated point and kept the plain one.
    pub rejected: usize,
}

impl ArapResult {
    /// Iterations run (global solves).
    pub fn iterations(&self) -> usize {
        self.energies.len()
    }

    /// The final energy.
    pub fn energy(&self) -> f64 {
        self.energies.last().copied().unwrap_or(0.0)
    }
}

/// A factored ARAP deformation for one set of handle vertices.
///
/// ```
/// use meridian_deformation::{ArapParams, ArapSolver};
/// use meridian_mesh_core::nalgebra::Vector3;
/// let bar = meridian_mesh_core::shapes::cylinder(0.2, 2.0, 12, 20)?;
/// let handles: Vec<u32> = (0..bar.n_vertices() as u32)
///     .filter(|&v| bar.positions()[v as usize].z.abs() > 0.99)
///     .collect();
/// let solver = ArapSolver::new(&bar, &handles, &ArapParams::default())?;
/// let targets: Vec<_> = handles
///     .iter()
///     .map(|&v| {
///         let p = bar.positions()[v as usize];
///         if p.z > 0.0 { p + Vector3::new(0.6, 0.0, -0.2) } else { p }
///     })
///     .collect();
/// let out = solver.deform(&targets)?;
/// assert!(out.energies.windows(2).all(|w| w[1] <= w[0] * (1.0 + 1e-12)));
/// assert!(out.converged);
/// # Ok::<(), meridian_deformation::DeformError>(())
/// ```
pub struct ArapSolver {
    params: ArapParams,
    rest: Vec<Point3<f64>>,
    fixed: FixedSet,
    terms: Terms,
    solver: FixedSystem,
    /// `−L`, for the energy's gradient (L-BFGS).
    laplacian: meridian_operators::SparseMatrix,
}

impl std::fmt::Debug for ArapSolver {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ArapSolver")
            .field("params", &self.params)
            .field("n_vertices", &self.rest.len())
            .field("n_handles", &self.fixed.n_handles)
            .finish()
    }
}

impl ArapSolver {
    /// Precomputes the energy's terms and factors the global system for `handles` (distinct).
    ///
    /// # Errors
    /// [`DeformError::NoHandles`], [`DeformError::HandleOutOfRange`],
    /// [`DeformError::DuplicateHandle`], [`DeformError::UnhandledComponent`],
    /// [`DeformError::InvalidParameter`] (a zero window, a negative or non-finite tolerance),
    /// [`DeformError::Operators`] for degenerate faces or a failed factorisation.
    pub fn new(mesh: &TriMesh, handles: &[u32], params: &ArapParams) -> Result<Self> {
        if !(params.tolerance >= 0.0 && params.tolerance.is_finite()) {
            return Err(DeformError::InvalidParameter {
                name: "tolerance",
                reason: format!(
                    "the ARAP tolerance must be finite and >= 0, got {}",
                    params.tolerance
                ),
            });
        }
        if matches!(params.acceleration, Acceleration::Anderson(0) | Acceleration::Lbfgs(0)) {
            return Err(DeformError::InvalidParameter {
                name: "acceleration",
                reason: "the Anderson window must be at least 1 (or turn acceleration off)".into(),
            });
        }
        let fixed = FixedSet::new(mesh, handles, params.unhandled)?;
        let cot = corner_cotangents(mesh, Degenerate::Error)?;
        // The terms do not need the factorisation: build them while it runs.
        let (terms, solver) = rayon::join(
            || Terms::new(mesh, params.energy, &cot),
            || -> Result<(FixedSystem, meridian_operators::SparseMatrix)> {
                let l = negated(&cotan_laplacian_from_corners(mesh, &cot)?);
                Ok((FixedSystem::new(&l, &fixed.known)?, l))
            },
        );
        let (solver, laplacian) = solver?;
        Ok(Self {
            params: *params,
            rest: mesh.positions().to_vec(),
            fixed,
            terms,
            solver,
            laplacian,
        })
    }

    /// The handle vertices, in the order targets are given.
    pub fn handles(&self) -> &[u32] {
        &self.fixed.known[..self.fixed.n_handles]
    }

    /// The parameters the solver was built with.
    pub fn params(&self) -> &ArapParams {
        &self.params
    }

    /// The ARAP energy of `positions` (one per vertex) with their best rotations.
    ///
    /// # Errors
    /// [`DeformError::TargetCount`] for a wrong length, [`DeformError::Operators`] for
    /// non-finite positions.
    pub fn energy(&self, positions: &[Point3<f64>]) -> Result<f64> {
        if positions.len() != self.rest.len() {
            return Err(DeformError::TargetCount {
                expected: self.rest.len(),
                got: positions.len(),
            });
        }
        self.terms.energy(positions)
    }

    /// Deforms from the rest shape towards handle `targets` (one per handle, in the order of
    /// [`ArapSolver::handles`]).
    ///
    /// # Errors
    /// [`DeformError::TargetCount`], [`DeformError::NonFiniteTarget`],
    /// [`DeformError::NonFinite`] if an iterate became non-finite.
    pub fn deform(&self, targets: &[Point3<f64>]) -> Result<ArapResult> {
        self.deform_from(targets, &self.rest)
    }

    /// Deforms from `initial` positions (a previous pose, for interactive dragging).
    ///
    /// # Errors
    /// As [`ArapSolver::deform`], and [`DeformError::TargetCount`] when `initial` does not have
    /// one position per vertex.
    pub fn deform_from(
        &self,
        targets: &[Point3<f64>],
        initial: &[Point3<f64>],
    ) -> Result<ArapResult> {
        let y = self.fixed.values(&self.rest, targets, false)?;
        if initial.len() != self.rest.len() {
            return Err(DeformError::TargetCount { expected: self.rest.len(), got: initial.len() });
        }
        if !initial.iter().all(|p| p.iter().all(|x| x.is_finite())) {
            return Err(DeformError::NonFinite { what: "an initial position", iteration: 0 });
        }
        let mut start = initial.to_vec();
        if self.params.snap_handles {
            for (&v, t) in self.handles().iter().zip(targets) {
                start[v as usize] = *t;
            }
        }
        let mut run = Run { solver: self, y, energies: Vec::new(), accelerated: 0, rejected: 0 };
        let (positions, converged) = match self.params.acceleration {
            Acceleration::None => run.plain(&start)?,
            Acceleration::Anderson(m) => run.anderson(&start, m)?,
            Acceleration::Lbfgs(m) => run.lbfgs(&start, m)?,
        };
        Ok(ArapResult {
            positions,
            energies: run.energies,
            converged,
            accelerated: run.accelerated,
            rejected: run.rejected,
        })
    }

    /// The global step: positions minimising the energy for fixed rotations, handles at `y`.
    fn global(
        &self,
        rot: &[Matrix3<f64>],
        y: &Mat<f64>,
        iteration: usize,
    ) -> Result<Vec<Point3<f64>>> {
        let rhs = self.terms.rhs(rot);
        let b = Mat::from_fn(rhs.len(), 3, |i, j| rhs[i][j]);
        let x = self.solver.solve(b.as_ref(), y.as_ref())?;
        let out: Vec<Point3<f64>> =
            (0..x.nrows()).map(|i| Point3::new(x[(i, 0)], x[(i, 1)], x[(i, 2)])).collect();
        if !out.iter().all(|p| p.iter().all(|v| v.is_finite())) {
            return Err(DeformError::NonFinite { what: "a position", iteration });
        }
        Ok(out)
    }
}

/// Positions as one vector `x0 y0 z0 x1 …` (the accelerations' vectors).
fn flat(p: &[Point3<f64>]) -> Vec<f64> {
    p.iter().flat_map(|q| [q.x, q.y, q.z]).collect()
}

/// The inverse of [`flat`].
fn unflat(x: &[f64]) -> Vec<Point3<f64>> {
    x.chunks_exact(3).map(|c| Point3::new(c[0], c[1], c[2])).collect()
}

/// One call of `deform`: the iteration state shared by the plain and accelerated loops.
struct Run<'a> {
    solver: &'a ArapSolver,
    y: Mat<f64>,
    energies: Vec<f64>,
    accelerated: usize,
    rejected: usize,
}

impl Run<'_> {
    fn params(&self) -> &ArapParams {
        &self.solver.params
    }

    /// Records the energy of the iterate just made; true when the iteration should stop.
    fn record(&mut self, energy: f64) -> Result<bool> {
        let it = self.energies.len() + 1;
        if !energy.is_finite() {
            return Err(DeformError::NonFinite { what: "the ARAP energy", iteration: it });
        }
        let prev = self.energies.last().copied();
        self.energies.push(energy);
        let tol = self.params().tolerance;
        Ok(match prev {
            Some(p) if tol > 0.0 => (p - energy).abs() <= tol * p.max(f64::MIN_POSITIVE),
            // The first iterate has no predecessor but may already be exact (a rigid pose).
            None if tol > 0.0 => energy <= f64::MIN_POSITIVE,
            _ => false,
        })
    }

    fn plain(&mut self, initial: &[Point3<f64>]) -> Result<(Vec<Point3<f64>>, bool)> {
        let mut u = initial.to_vec();
        let (mut rot, _) = self.solver.terms.local(&u)?;
        for it in 1..=self.params().max_iterations {
            u = self.solver.global(&rot, &self.y, it)?;
            let (r, e) = self.solver.terms.local(&u)?;
            rot = r;
            if self.record(e)? {
                return Ok((u, true));
            }
        }
        Ok((u, false))
    }

    fn anderson(
        &mut self,
        initial: &[Point3<f64>],
        window: usize,
    ) -> Result<(Vec<Point3<f64>>, bool)> {
        let terms = &self.solver.terms;
        let mut u = initial.to_vec();
        let (mut rot, _) = terms.local(&u)?;
        let mut energy = f64::INFINITY;
        let mut aa = Anderson::new(window, MIXING);
        for it in 1..=self.params().max_iterations {
            let g = self.solver.global(&rot, &self.y, it)?;
            // The first image moves the handles onto their targets: the history starts after
            // it, so that every residual is zero on the handles.
            let accelerated = if it == 1 { None } else { aa.step(&flat(&u), &flat(&g)) };
            let mut take_plain = accelerated.is_none();
            if let Some(x) = accelerated {
                let next: Vec<Point3<f64>> = unflat(&x);
                let (r, e) = terms.local(&next)?;
                if e.is_finite() && e < energy {
                    self.accelerated += 1;
                    (u, rot, energy) = (next, r, e);
                } else {
                    // Safeguard: the plain image never raises the energy.
                    self.rejected += 1;
                    take_plain = true;
                }
            }
            if take_plain {
                let (r, e) = terms.local(&g)?;
                (u, rot, energy) = (g, r, e);
            }
            if self.record(energy)? {
                return Ok((u, true));
            }
        }
        Ok((u, false))
    }
}

impl Run<'_> {
    fn lbfgs(
        &mut self,
        initial: &[Point3<f64>],
        window: usize,
    ) -> Result<(Vec<Point3<f64>>, bool)> {
        let solver = self.solver;
        let terms = &solver.terms;
        let scale = 2.0 * terms.multiplicity();
        let known = &solver.fixed.known;
        let y = self.y.clone();
        let on_targets = |u: &[Point3<f64>]| {
            known.iter().enumerate().all(|(r, &v)| (0..3).all(|c| u[v as usize][c] == y[(r, c)]))
        };
        let mut u = initial.to_vec();
        let (mut rot, mut energy) = terms.local(&u)?;
        let mut hist = lbfgs::Lbfgs::new(window);
        for it in 1..=self.params().max_iterations {
            let image = solver.global(&rot, &y, it)?;
            let mut next = None;
            // Off the targets (an unsnapped start) the plain step puts the handles on them.
            if on_targets(&u) {
                let x = flat(&u);
                let p: Vec<f64> = x.iter().zip(flat(&image)).map(|(a, b)| a - b).collect();
                let g = lbfgs::sym_product(&solver.laplacian, &p, scale, known);
                let d = hist.direction(&x, &g, &p);
                let slope: f64 = g.iter().zip(&d).map(|(a, b)| a * b).sum();
                let mut step = 1.0;
                for _ in 0..=BACKTRACKS {
                    if !(slope < 0.0) {
                        break;
                    }
                    let cand: Vec<Point3<f64>> =
                        unflat(&x.iter().zip(&d).map(|(a, b)| a + step * b).collect::<Vec<_>>());
                    let (r, e) = terms.local(&cand)?;
                    if e.is_finite() && e <= energy + ARMIJO * step * slope {
                        next = Some((cand, r, e));
                        break;
                    }
                    step *= 0.5;
                }
            }
            match next {
                Some(n) => {
                    self.accelerated += 1;
                    (u, rot, energy) = n;
                }
                None => {
                    if it > 1 {
                        self.rejected += 1;
                    }
                    let (r, e) = terms.local(&image)?;
                    (u, rot, energy) = (image, r, e);
                }
            }
            if self.record(energy)? {
                return Ok((u, true));
            }
        }
        Ok((u, false))
    }
}

/// The sufficient decrease of the L-BFGS line search.
const ARMIJO: f64 = 1e-4;

/// Halvings of the L-BFGS step before the plain image is taken instead (0 gives the same
/// counts on the Anderson cases but for the bar with the elements energy).
const BACKTRACKS: usize = 2;

#[cfg(test)]
mod tests;
