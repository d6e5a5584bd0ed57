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

use faer::{Mat, MatMut};
use meridian_mesh_core::TriMesh;
use meridian_operators::SparseMatrix;
use meridian_operators::laplacian::{
    CotanParams, Degenerate, cotan_laplacian_with, uniform_laplacian,
};
use meridian_operators::mass::{MassKind, diagonal, vertex_areas};
use meridian_operators::solver::{FixedSystem, add_scaled};
use nalgebra::Vector3;

use crate::descent::{Boundary, mean_edge_length};
use crate::energy::{Laplacian, coords};
use crate::error::{FairingError, Result};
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
            return Ok(t);
        }
        // Name the number the user gave, not this enum.
        Err(FairingError::InvalidParameter {
            name: "lambda",
            reason: match *self {
                Self::Absolute(a) => format!("the time step must be positive and finite, got {a}"),
                Self::EdgeScaled(f) if f > 0.0 && f.is_finite() => format!(
                    "the time step {f} × (mean edge length)² is {t:e}, not a positive finite \
                     number; rescale the mesh or give a time step in absolute units"
                ),
                Self::EdgeScaled(f) => format!(
                    "the time step (in units of the squared mean edge length) must be positive \
                     and finite, got {f}"
                ),
            },
        })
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

/// `L` and the diagonal `M` of `mesh` at its own positions, from `meridian-operators`.
///
/// Degenerate (zero-area) triangles contribute nothing to the cotangent Laplacian
/// ([`Degenerate::Skip`]) rather than failing, so that a mesh with a few slivers can still be
/// faired; their vertices keep the weights of their other triangles.
pub(crate) fn operators(
    mesh: &TriMesh,
    laplacian: Laplacian,
    mass: Mass,
) -> Result<(SparseMatrix, Vec<f64>)> {
    Ok(match laplacian {
        Laplacian::Cotangent => {
            let kind = match mass {
                Mass::Barycentric => MassKind::Barycentric,
                Mass::Voronoi => MassKind::Voronoi,
            };
            let params = CotanParams { degenerate: Degenerate::Skip };
            (cotan_laplacian_with(mesh, &params)?, vertex_areas(mesh, kind))
        }
        Laplacian::Uniform => {
            let mut d = vec![0.0; mesh.n_vertices()];
            for &[a, b] in mesh.edges().vertices() {
                d[a as usize] += 1.0;
                d[b as usize] += 1.0;
            }
            (uniform_laplacian(mesh)?, d)
        }
    })
}

/// A factored `A = M − λL` with the fixed vertices' values moved to the right-hand side
/// ([`FixedSystem`]), solving for many right-hand sides.
///
/// The free block keeps one sparsity pattern for a given connectivity and fixed set, so a
/// re-assembled operator is refactored numerically on the first analysis
/// ([`FixedSystem::refactor`]).
pub(crate) struct System {
    system: FixedSystem,
    /// Whether each vertex is free.
    free: Vec<bool>,
    mass: Vec<f64>,
}

impl System {
    /// `moving[v]` says which vertices are unknowns; vertices without mass are always fixed.
    pub(crate) fn new(
        l: &SparseMatrix,
        mass: Vec<f64>,
        lambda: f64,
        moving: &[bool],
    ) -> Result<Self> {
        let free: Vec<bool> = (0..mass.len()).map(|v| moving[v] && mass[v] > 0.0).collect();
        if !free.contains(&true) {
            return Err(FairingError::Empty { what: "every vertex is fixed".into() });
        }
        let fixed: Vec<u32> = (0..mass.len() as u32).filter(|&v| !free[v as usize]).collect();
        let system = FixedSystem::new(&add_scaled(&diagonal(&mass), l, -lambda)?, &fixed)?;
        Ok(Self { system, free, mass })
    }

    /// Re-assembles with new `L` and `M` on the same connectivity: a numeric refactorisation.
    pub(crate) fn update(&mut self, l: &SparseMatrix, mass: Vec<f64>, lambda: f64) -> Result<()> {
        if mass.iter().zip(&self.free).any(|(m, &f)| f && !(m.is_finite() && *m > 0.0)) {
            return Err(FairingError::Degenerate {
                what: "a free vertex lost all its area during the flow".into(),
            });
        }
        self.system.refactor(&add_scaled(&diagonal(&mass), l, -lambda)?)?;
        self.mass = mass;
        Ok(())
    }

    /// Solves `A x′ = M b` on the free vertices, the others keeping `b`; `b` is `n × k` and is
    /// overwritten.
    pub(crate) fn solve(&self, mut b: MatMut<'_, f64>) -> Result<()> {
        let k = b.ncols();
        let rhs = Mat::<f64>::from_fn(b.nrows(), k, |v, c| self.mass[v] * b[(v, c)]);
        let known = self.system.known();
        let y = Mat::<f64>::from_fn(known.len(), k, |p, c| b[(known[p] as usize, c)]);
        let x = self.system.solve(rhs.as_ref(), y.as_ref())?;
        b.copy_from(&x);
        Ok(())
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
/// let params = ImplicitParams { volume: VolumeRescale::AlongNormals, ..Default::default() };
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
/// [`FairingError::InvalidParameter`] for a bad time step, [`FairingError::NotEdgeManifold`],
/// [`FairingError::Empty`] when every vertex is fixed, [`FairingError::Operators`] when the system is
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
    let mut b = Mat::<f64>::zeros(n, 3);
    let mut system: Option<System> = None;
    for _ in 0..params.iterations {
        match system.as_mut() {
            None => {
                let (l, m) = operators(mesh, params.laplacian, params.mass)?;
                system = Some(System::new(&l, m, lambda, &moving)?);
            }
            Some(sys) if params.update == OperatorUpdate::Reassembled => {
                let current = to_mesh(mesh, x.clone())?;
                let (l, m) = operators(&current, params.laplacian, params.mass)?;
                sys.update(&l, m, lambda)?;
            }
            Some(_) => {}
        }
        let Some(sys) = system.as_ref() else { break };
        for (v, p) in x.iter().enumerate() {
            for c in 0..3 {
                b[(v, c)] = p[c];
            }
        }
        sys.solve(b.as_mut())?;
        for (v, p) in x.iter_mut().enumerate() {
            *p = Vector3::new(b[(v, 0)], b[(v, 1)], b[(v, 2)]);
        }
        rescale_positions(mesh, &mut x, v0, params.volume)?;
    }
    to_mesh(mesh, x)
}
