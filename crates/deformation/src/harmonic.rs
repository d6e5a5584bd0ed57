//! k-harmonic deformation (libigl's `harmonic`): the displacement `d` of the free vertices
//! minimises `∫‖Δᵏ d‖²` given the displacements of the handles.
//!
//! With the cotangent Laplacian `L` (negative semi-definite) and the lumped mass `M`, the
//! discrete energy is `dᵀ Q d` with `Q = (−L)·(M⁻¹(−L))^{k−1}`, exactly the matrix libigl's
//! `harmonic_matrix` builds: `k = 1` is the Dirichlet energy (membrane), `k = 2` the
//! biharmonic one (thin plate: smooth, detail-preserving), `k = 3` the triharmonic one (smoother
//! still at the handles). [`KHarmonic::new`] builds and factors `Q` once for a set of handle
//! vertices; every pose is then one back-substitution ([`KHarmonic::deform`]).

use faer::{Mat, MatRef};
use meridian_mesh_core::TriMesh;
use meridian_mesh_core::nalgebra::Point3;
use meridian_operators::laplacian::cotan_laplacian;
use meridian_operators::mass::{MassKind, vertex_areas};
use meridian_operators::solver::{MinQuadWithFixed, negated, scale_rows, sparse_product};

use crate::error::{DeformError, Result};
use crate::handles::{FixedSet, Unhandled, displaced};

/// Largest supported order: each order widens the stencil by one ring and the factor grows fast.
pub const MAX_K: u32 = 3;

/// Options of [`KHarmonic`].
#[derive(Clone, Copy, Debug)]
pub struct KHarmonicParams {
    /// The order `k` (1 harmonic, 2 biharmonic, 3 triharmonic).
    pub k: u32,
    /// Lumped mass of `M⁻¹` (libigl's default: Voronoi).
    pub mass: MassKind,
    /// What happens to components without a handle.
    pub unhandled: Unhandled,
}

impl Default for KHarmonicParams {
    fn default() -> Self {
        Self { k: 2, mass: MassKind::Voronoi, unhandled: Unhandled::Stay }
    }
}

impl KHarmonicParams {
    /// The defaults with order `k`.
    pub fn with_k(k: u32) -> Self {
        Self { k, ..Self::default() }
    }
}

/// A factored k-harmonic deformation for one set of handle vertices.
///
/// ```
/// use meridian_deformation::{KHarmonic, KHarmonicParams};
/// use meridian_mesh_core::nalgebra::Vector3;
/// let bar = meridian_mesh_core::shapes::cylinder(0.2, 2.0, 12, 20)?;
/// // Handles: the two end rings (z = ∓1); lift the top ring.
/// let handles: Vec<u32> = (0..bar.n_vertices() as u32)
///     .filter(|&v| bar.positions()[v as usize].z.abs() > 0.99)
///     .collect();
/// let solver = KHarmonic::new(&bar, &handles, &KHarmonicParams::with_k(2))?;
/// let targets: Vec<_> = handles
///     .iter()
///     .map(|&v| {
///         let p = bar.positions()[v as usize];
///         if p.z > 0.0 { p + Vector3::new(0.5, 0.0, 0.0) } else { p }
///     })
///     .collect();
/// let moved = solver.deform(&targets)?;
/// // The middle of the bar moves part of the way.
/// let mid = (0..bar.n_vertices()).find(|&v| bar.positions()[v].z.abs() < 0.06).unwrap();
/// let dx = moved[mid].x - bar.positions()[mid].x;
/// assert!(dx > 0.1 && dx < 0.4, "{dx}");
/// # Ok::<(), meridian_deformation::DeformError>(())
/// ```
pub struct KHarmonic {
    k: u32,
    rest: Vec<Point3<f64>>,
    fixed: FixedSet,
    solver: MinQuadWithFixed,
}

impl std::fmt::Debug for KHarmonic {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("KHarmonic")
            .field("k", &self.k)
            .field("n_vertices", &self.rest.len())
            .field("n_handles", &self.fixed.n_handles)
            .finish()
    }
}

/// `Q = (−L)·(M⁻¹(−L))^{k−1}` (libigl's `harmonic_matrix`). Vertices without area (unreferenced)
/// get a zero inverse mass: their Laplacian rows are empty, so nothing is lost.
pub fn k_harmonic_matrix(
    mesh: &TriMesh,
    k: u32,
    mass: MassKind,
) -> Result<meridian_operators::SparseMatrix> {
    if !(1..=MAX_K).contains(&k) {
        return Err(DeformError::InvalidParameter {
            name: "k",
            reason: format!(
                "the order must be 1, 2 or 3 (harmonic, biharmonic, triharmonic), got {k}"
            ),
        });
    }
    let minus_l = negated(&cotan_laplacian(mesh)?);
    let mut q = minus_l.clone();
    if k > 1 {
        let inv: Vec<f64> =
            vertex_areas(mesh, mass).iter().map(|&a| if a > 0.0 { 1.0 / a } else { 0.0 }).collect();
        let step = scale_rows(&minus_l, &inv)?;
        for _ in 1..k {
            q = sparse_product(&q, &step)?;
        }
    }
    Ok(q)
}

impl KHarmonic {
    /// Builds `Q` and factors its free block for the handle vertices `handles` (distinct).
    ///
    /// # Errors
    /// [`DeformError::NoHandles`], [`DeformError::HandleOutOfRange`],
    /// [`DeformError::DuplicateHandle`], [`DeformError::UnhandledComponent`] (with
    /// [`Unhandled::Error`]), [`DeformError::InvalidParameter`] for `k` outside 1..=3,
    /// [`DeformError::Operators`] for degenerate faces or a failed factorisation.
    pub fn new(mesh: &TriMesh, handles: &[u32], params: &KHarmonicParams) -> Result<Self> {
        let fixed = FixedSet::new(mesh, handles, params.unhandled)?;
        let q = k_harmonic_matrix(mesh, params.k, params.mass)?;
        let solver = MinQuadWithFixed::new(&q, &fixed.known, None)?;
        Ok(Self { k: params.k, rest: mesh.positions().to_vec(), fixed, solver })
    }

    /// The order `k`.
    pub fn k(&self) -> u32 {
        self.k
    }

    /// The handle vertices, in the order targets are given.
    pub fn handles(&self) -> &[u32] {
        &self.fixed.known[..self.fixed.n_handles]
    }

    /// Interpolates arbitrary handle values (`|handles| × c`, one row per handle): the
    /// minimiser of `Σ_columns xᵀ Q x` with those values at the handles and zero at staying
    /// vertices, as `igl.harmonic(V, F, b, bc, k)` returns it (`n × c`).
    ///
    /// # Errors
    /// [`DeformError::TargetCount`] for a wrong row count, [`DeformError::NonFiniteTarget`],
    /// [`DeformError::Operators`] from the solve.
    pub fn interpolate(&self, values: MatRef<'_, f64>) -> Result<Mat<f64>> {
        let nh = self.fixed.n_handles;
        if values.nrows() != nh {
            return Err(DeformError::TargetCount { expected: nh, got: values.nrows() });
        }
        for i in 0..nh {
            if !(0..values.ncols()).all(|j| values[(i, j)].is_finite()) {
                return Err(DeformError::NonFiniteTarget { index: i, vertex: self.fixed.known[i] });
            }
        }
        let c = values.ncols();
        let y = Mat::from_fn(
            self.fixed.known.len(),
            c,
            |r, j| if r < nh { values[(r, j)] } else { 0.0 },
        );
        let b = Mat::<f64>::zeros(self.rest.len(), c);
        Ok(self.solver.solve(b.as_ref(), y.as_ref(), None)?)
    }

    /// The k-harmonic coordinates: `n × |handles|`, column `h` the k-harmonic interpolant of the
    /// indicator of handle `h` (each row sums to one on components with a handle). A pose is
    /// then `rest + W · (targets − rest_handles)`, a dense product for interactive use with few
    /// handles. These are point-handle coordinates; for libigl's `biharmonic_coordinates` (Wang et
    /// al. 2015, region handles with linear precision) see [`crate::BiharmonicCoordinates`].
    ///
    /// # Errors
    /// As [`KHarmonic::interpolate`].
    pub fn coordinates(&self) -> Result<Mat<f64>> {
        let nh = self.fixed.n_handles;
        self.interpolate(Mat::<f64>::identity(nh, nh).as_ref())
    }

    /// The deformed positions for handle `targets` (one per handle, in the order of
    /// [`KHarmonic::handles`]): the rest positions plus the k-harmonic displacement.
    ///
    /// # Errors
    /// [`DeformError::TargetCount`], [`DeformError::NonFiniteTarget`],
    /// [`DeformError::NonFinite`] if the solve produced a non-finite position.
    pub fn deform(&self, targets: &[Point3<f64>]) -> Result<Vec<Point3<f64>>> {
        let y = self.fixed.values(&self.rest, targets, true)?;
        let b = Mat::<f64>::zeros(self.rest.len(), 3);
        let d = self.solver.solve(b.as_ref(), y.as_ref(), None)?;
        displaced(&self.rest, d.as_ref())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use meridian_mesh_core::nalgebra::Vector3;
    use meridian_mesh_core::shapes;

    /// `Q` is symmetric and annihilates constants for every k.
    #[test]
    fn matrix_is_symmetric_with_constant_kernel() {
        let m = shapes::add_noise(
            &shapes::icosphere(2).unwrap(),
            0.02,
            shapes::NoiseDirection::Isotropic,
            3,
        )
        .unwrap();
        for k in 1..=3 {
            let q = k_harmonic_matrix(&m, k, MassKind::Voronoi).unwrap();
            let ones = Mat::<f64>::from_fn(m.n_vertices(), 1, |_, _| 1.0);
            let q1 = &q * &ones;
            let scale = q.val().iter().fold(0.0f64, |a, v| a.max(v.abs()));
            assert!(q1.col(0).iter().all(|v| v.abs() < 1e-10 * scale), "k={k}");
            let qt = q.to_dense();
            let asym = (&qt - qt.transpose()).norm_max();
            assert!(asym < 1e-12 * scale, "k={k}: asymmetry {asym}");
        }
        assert!(k_harmonic_matrix(&m, 0, MassKind::Voronoi).is_err());
        assert!(k_harmonic_matrix(&m, 4, MassKind::Voronoi).is_err());
    }

    /// A rigid motion of the handles moves everything rigidly only for translations (Q's kernel
    /// is the constants); with every handle translated, every vertex translates.
    #[test]
    fn translation_is_reproduced() {
        let m = shapes::cylinder(0.3, 2.0, 12, 10).unwrap();
        let handles: Vec<u32> =
            (0..12).chain(m.n_vertices() as u32 - 12..m.n_vertices() as u32).collect();
        let t = Vector3::new(0.3, -1.0, 2.0);
        for k in 1..=3 {
            let s = KHarmonic::new(&m, &handles, &KHarmonicParams::with_k(k)).unwrap();
            let targets: Vec<_> = handles.iter().map(|&v| m.positions()[v as usize] + t).collect();
            let out = s.deform(&targets).unwrap();
            for (p, q) in out.iter().zip(m.positions()) {
                assert!((p - q - t).norm() < 1e-10, "k={k}");
            }
        }
    }

    /// The interpolant minimises the energy: perturbing a free vertex raises `xᵀQx`; the
    /// coordinates form a partition of unity.
    #[test]
    fn interpolant_is_the_minimiser() {
        let m = shapes::disk(1.0, 6, 24).unwrap();
        let handles = [0u32, 30, 80, 140];
        let s = KHarmonic::new(&m, &handles, &KHarmonicParams::with_k(2)).unwrap();
        let w = s.coordinates().unwrap();
        for v in 0..m.n_vertices() {
            let sum: f64 = (0..handles.len()).map(|h| w[(v, h)]).sum();
            assert!((sum - 1.0).abs() < 1e-10);
        }
        let q = k_harmonic_matrix(&m, 2, MassKind::Voronoi).unwrap();
        let x = w.col(1).to_owned();
        let energy = |x: &faer::Col<f64>| {
            let xm = Mat::from_fn(x.nrows(), 1, |i, _| x[i]);
            (xm.transpose() * (&q * &xm))[(0, 0)]
        };
        let e0 = energy(&x);
        for v in [5usize, 17, 50] {
            for eps in [1e-3, -1e-3] {
                let mut y = x.clone();
                y[v] += eps;
                assert!(energy(&y) > e0);
            }
        }
    }

    #[test]
    fn bad_order_and_counts() {
        let m = shapes::icosphere(1).unwrap();
        assert!(matches!(
            KHarmonic::new(&m, &[0], &KHarmonicParams::with_k(5)),
            Err(DeformError::InvalidParameter { .. })
        ));
        let s = KHarmonic::new(&m, &[0, 1], &KHarmonicParams::with_k(1)).unwrap();
        assert!(matches!(s.deform(&[Point3::origin()]), Err(DeformError::TargetCount { .. })));
        assert!(s.interpolate(Mat::<f64>::zeros(3, 1).as_ref()).is_err());
    }
}
