//! Implicit fairing (Desbrun, Meyer, Schröder and Barr 1999): backward-Euler steps of the
//! diffusion `∂x/∂t = Δx`, i.e. with our negative semi-definite `L` and diagonal mass `M`,
//!
//! ```text
//! (M − λ L) x′ = M x,
//! ```
//!
//! unconditionally stable for any `λ > 0` (the matrix is symmetric positive definite). With
//! [`OperatorUpdate::Frozen`] `L` and `M` come from the input and the matrix is factored once for
//! every step; with [`OperatorUpdate::Reassembled`] they are rebuilt from the current positions at
//! each step (curvature flow proper, a factorisation per step). Fixed vertices keep their
//! positions: the free block is solved with the fixed values moved to the right-hand side.
//!
//! With [`Laplacian::Uniform`] the system is `(D − λ (W − D)) x′ = D x` with `W` the adjacency and
//! `D` the degrees, i.e. `(I + λ (I − D⁻¹W)) x′ = x`, trimesh's implicit `filter_laplacian`
//! (the mass choice is then ignored).

use meridian_mesh_core::TriMesh;
use nalgebra::Vector3;

use crate::descent::{Boundary, mean_edge_length};
use crate::energy::{Laplacian, coords};
use crate::error::{FairingError, Result};
use crate::ops_local::{self, Sparse, SpdSolver};
use crate::smoothing::{VolumeRescale, rescale_positions, to_mesh};
use crate::topology::{Corners, require_manifold};

/// Diagonal mass matrix of the cotangent systems.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Mass {
    /// A third of the incident triangle areas.
    #[default]
    Barycentric,
    /// Mixed Voronoi areas (Meyer et al. 2003; libigl's default).
    Voronoi,
}

/// Whether the operator follows the surface.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum OperatorUpdate {
    /// `L` and `M` of the input for every step: one factorisation.
    #[default]
    Frozen,
    /// `L` and `M` rebuilt (and refactored) from the current positions at each step.
    Reassembled,
}

/// The time step `λ`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TimeStep {
    /// `λ` as given (units of length², like the heat method's `t`).
    Absolute(f64),
    /// `λ = factor · h²` with `h` the mean edge length of the input (scale-free).
    EdgeScaled(f64),
}

impl TimeStep {
    pub(crate) fn resolve(&self, mesh: &TriMesh) -> Result<f64> {
        let t = match *self {
            Self::Absolute(t) => t,
            Self::EdgeScaled(f) => f * mean_edge_length(mesh).powi(2),
        };
        if t > 0.0 && t.is_finite() {
            Ok(t)
        } else {
            Err(FairingError::InvalidParameter(format!(
                "the time step must be positive, got {self:?}"
            )))
        }
    }
}

/// Parameters of [`implicit_fairing`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImplicitParams {
    /// Time step per iteration.
    pub time: TimeStep,
    /// Number of backward-Euler steps.
    pub iterations: usize,
    /// Cotangent (curvature flow) or uniform (umbrella) Laplacian.
    pub laplacian: Laplacian,
    /// Mass matrix (cotangent Laplacian only).
    pub mass: Mass,
    /// Frozen or reassembled operator.
    pub update: OperatorUpdate,
    /// Volume restoration after each step.
    pub volume: VolumeRescale,
    /// Whether boundary vertices move.
    pub boundary: Boundary,
}

impl Default for ImplicitParams {
    fn default() -> Self {
        Self {
            time: TimeStep::EdgeScaled(1.0),
            iterations: 1,
            laplacian: Laplacian::Cotangent,
            mass: Mass::Barycentric,
            update: OperatorUpdate::Frozen,
            volume: VolumeRescale::Off,
            boundary: Boundary::Fixed,
        }
    }
}

/// `L` and the diagonal `M` at positions `x`.
pub(crate) fn operators(
    mesh: &TriMesh,
    x: &[Vector3<f64>],
    laplacian: Laplacian,
    mass: Mass,
) -> Result<(Sparse, Vec<f64>)> {
    Ok(match laplacian {
        Laplacian::Cotangent => {
            let m = match mass {
                Mass::Barycentric => ops_local::barycentric_mass(mesh, x),
                Mass::Voronoi => ops_local::voronoi_mass(mesh, x),
            };
            (ops_local::cotan_laplacian(mesh, x)?, m)
        }
        Laplacian::Uniform => {
            let l = ops_local::uniform_laplacian(mesh)?;
            let mut d = vec![0.0; mesh.n_vertices()];
            for &[a, b] in mesh.edges().vertices() {
                d[a as usize] += 1.0;
                d[b as usize] += 1.0;
            }
            (l, d)
        }
    })
}

/// A factored `A = M − λL` restricted to the free vertices, solving for many right-hand sides.
pub(crate) struct System {
    a: Sparse,
    mass: Vec<f64>,
    free: Vec<usize>,
    solver: SpdSolver,
}

impl System {
    /// `moving[v]` says which vertices are unknowns; vertices without mass are always fixed.
    pub(crate) fn new(l: &Sparse, mass: Vec<f64>, lambda: f64, moving: &[bool]) -> Result<Self> {
        let a = ops_local::diag_plus(&mass, -lambda, l)?;
        let mut index = vec![None; mass.len()];
        let mut free = Vec::new();
        for v in 0..mass.len() {
            if moving[v] && mass[v] > 0.0 {
                index[v] = Some(free.len());
                free.push(v);
            }
        }
        if free.is_empty() {
            return Err(FairingError::Empty { what: "every vertex is fixed".into() });
        }
        let solver = SpdSolver::new(&ops_local::restrict(&a, &index, free.len())?)?;
        Ok(Self { a, mass, free, solver })
    }

    /// Solves `A x′ = M b` on the free vertices, the others keeping `b`; `b` holds `k` columns
    /// of length `n`, column-major, and is overwritten.
    pub(crate) fn solve(&self, b: &mut [f64], k: usize) {
        let n = self.mass.len();
        // Right-hand side M b − A b_fixed, on the free rows.
        let mut fixed_part = b.to_vec();
        for c in 0..k {
            for &v in &self.free {
                fixed_part[c * n + v] = 0.0;
            }
        }
        let coupling = ops_local::matvec(&self.a, &fixed_part, k);
        let nf = self.free.len();
        let mut rhs = vec![0.0; nf * k];
        for c in 0..k {
            for (i, &v) in self.free.iter().enumerate() {
                rhs[c * nf + i] = self.mass[v] * b[c * n + v] - coupling[c * n + v];
            }
        }
        self.solver.solve(&mut rhs, k);
        for c in 0..k {
            for (i, &v) in self.free.iter().enumerate() {
                b[c * n + v] = rhs[c * nf + i];
            }
        }
    }
}

/// Implicit fairing of `mesh`.
///
/// ```
/// use meridian_fairing::implicit::{implicit_fairing, ImplicitParams};
/// use meridian_fairing::smoothing::VolumeRescale;
/// let clean = meridian_mesh_core::shapes::icosphere(3)?;
/// let noisy = meridian_fairing::noise::gaussian_noise(&clean, 0.005, 2)?;
/// // Curvature flow shrinks a sphere; restoring the volume keeps it on the clean surface.
/// let params = ImplicitParams { volume: VolumeRescale::AboutCentroid, ..Default::default() };
/// let out = implicit_fairing(&noisy, &params)?;
/// let sphere = meridian_fairing::quality::AnalyticSurface::Sphere { radius: 1.0 };
/// let (before, after) = (
///     meridian_fairing::quality::analytic_distances(&noisy, &sphere),
///     meridian_fairing::quality::analytic_distances(&out, &sphere),
/// );
/// assert!(after.rms < before.rms);
/// # Ok::<(), meridian_fairing::FairingError>(())
/// ```
///
/// # Errors
/// [`FairingError::InvalidParameter`] for a bad time step, [`FairingError::NonManifold`],
/// [`FairingError::Empty`] when every vertex is fixed, [`FairingError::Solver`] when the system is
/// singular (e.g. zero-area triangles everywhere), [`FairingError::Degenerate`] when volume
/// restoration meets a zero volume.
pub fn implicit_fairing(mesh: &TriMesh, params: &ImplicitParams) -> Result<TriMesh> {
    require_manifold(mesh, "implicit fairing")?;
    let lambda = params.time.resolve(mesh)?;
    let corners = Corners::new(mesh);
    let moving: Vec<bool> = (0..mesh.n_vertices())
        .map(|v| !(params.boundary == Boundary::Fixed && corners.boundary[v]))
        .collect();
    let n = mesh.n_vertices();
    let mut x = coords(mesh);
    let v0 = crate::quality::volume(mesh);
    let mut b = vec![0.0; 3 * n];
    let mut system = None;
    for _ in 0..params.iterations {
        if system.is_none() || params.update == OperatorUpdate::Reassembled {
            let (l, m) = operators(mesh, &x, params.laplacian, params.mass)?;
            system = Some(System::new(&l, m, lambda, &moving)?);
        }
        let Some(sys) = system.as_ref() else { break };
        for (v, p) in x.iter().enumerate() {
            for c in 0..3 {
                b[c * n + v] = p[c];
            }
        }
        sys.solve(&mut b, 3);
        for (v, p) in x.iter_mut().enumerate() {
            *p = Vector3::new(b[v], b[n + v], b[2 * n + v]);
        }
        rescale_positions(mesh, &mut x, v0, params.volume)?;
    }
    to_mesh(mesh, x)
}
