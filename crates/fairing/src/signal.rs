//! Smoothing of per-vertex signals, the variational form of the heat step: the smoothed `f`
//! minimises `‖f − f̄‖²_M + λ fᵀ(−L)f`, i.e. solves `(M − λ L) f = M f̄` (our `L` is negative
//! semi-definite). The system is factored once in [`SignalSmoother::new`] and reused for any
//! number of signals, scalar or vector.

use meridian_mesh_core::TriMesh;

use crate::descent::Boundary;
use crate::energy::Laplacian;
use crate::error::{FairingError, Result};
use crate::implicit::{Mass, System, TimeStep, operators};
use crate::topology::require_manifold;

/// Parameters of [`SignalSmoother`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SignalParams {
    /// Smoothing time `λ`.
    pub time: TimeStep,
    /// Laplacian weights.
    pub laplacian: Laplacian,
    /// Mass matrix.
    pub mass: Mass,
    /// [`Boundary::Fixed`] keeps the signal's values on the boundary (Dirichlet); `Free` is the
    /// natural (Neumann) condition.
    pub boundary: Boundary,
}

impl Default for SignalParams {
    fn default() -> Self {
        Self {
            time: TimeStep::EdgeScaled(1.0),
            laplacian: Laplacian::Cotangent,
            mass: Mass::Barycentric,
            boundary: Boundary::Free,
        }
    }
}

/// A factored `(M − λL)` for smoothing signals on one mesh.
pub struct SignalSmoother {
    system: System,
    n: usize,
}

impl std::fmt::Debug for SignalSmoother {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SignalSmoother").field("n_vertices", &self.n).finish_non_exhaustive()
    }
}

impl SignalSmoother {
    /// Assembles and factors the system.
    ///
    /// # Errors
    /// [`FairingError::NotEdgeManifold`], [`FairingError::InvalidParameter`] for a bad time,
    /// [`FairingError::Operators`] when the system is singular.
    pub fn new(mesh: &TriMesh, params: &SignalParams) -> Result<Self> {
        require_manifold(mesh, "signal smoothing")?;
        let lambda = params.time.resolve(mesh)?;
        let (l, m) = operators(mesh, params.laplacian, params.mass)?;
        let corners = crate::topology::Corners::new(mesh);
        let moving: Vec<bool> = (0..mesh.n_vertices())
            .map(|v| !(params.boundary == Boundary::Fixed && corners.boundary[v]))
            .collect();
        Ok(Self { system: System::new(&l, m, lambda, &moving)?, n: mesh.n_vertices() })
    }

    /// Smooths a scalar signal (one value per vertex).
    ///
    /// ```
    /// use meridian_fairing::signal::{SignalSmoother, SignalParams};
    /// let s = meridian_mesh_core::shapes::icosphere(3)?;
    /// let noisy: Vec<f64> = (0..s.n_vertices()).map(|i| if i % 2 == 0 { 1.0 } else { -1.0 }).collect();
    /// let smooth = SignalSmoother::new(&s, &SignalParams::default())?.smooth(&noisy)?;
    /// let spread = |f: &[f64]| f.iter().map(|v| v * v).sum::<f64>();
    /// assert!(spread(&smooth) < 0.5 * spread(&noisy));
    /// # Ok::<(), meridian_fairing::FairingError>(())
    /// ```
    ///
    /// # Errors
    /// [`FairingError::LengthMismatch`] for a wrong length, [`FairingError::NonFiniteSignal`] for NaN or
    /// infinite values.
    pub fn smooth(&self, signal: &[f64]) -> Result<Vec<f64>> {
        self.check(signal.len(), signal.iter().position(|v| !v.is_finite()))?;
        let mut b = faer::Mat::<f64>::from_fn(self.n, 1, |v, _| signal[v]);
        self.system.solve(b.as_mut())?;
        Ok(b.col(0).iter().copied().collect())
    }

    /// Smooths a vector signal of `K` components per vertex.
    ///
    /// # Errors
    /// As [`SignalSmoother::smooth`].
    pub fn smooth_vectors<const K: usize>(&self, signal: &[[f64; K]]) -> Result<Vec<[f64; K]>> {
        self.check(signal.len(), signal.iter().position(|v| !v.iter().all(|c| c.is_finite())))?;
        let mut b = faer::Mat::<f64>::from_fn(self.n, K, |v, c| signal[v][c]);
        self.system.solve(b.as_mut())?;
        Ok((0..self.n).map(|v| std::array::from_fn(|c| b[(v, c)])).collect())
    }

    fn check(&self, len: usize, bad: Option<usize>) -> Result<()> {
        if len != self.n {
            return Err(FairingError::LengthMismatch {
                what: "the signal",
                expected: self.n,
                got: len,
            });
        }
        match bad {
            Some(vertex) => Err(FairingError::NonFiniteSignal { vertex }),
            None => Ok(()),
        }
    }
}

/// One-off [`SignalSmoother::smooth`].
///
/// # Errors
/// As [`SignalSmoother::new`] and [`SignalSmoother::smooth`].
pub fn smooth_signal(mesh: &TriMesh, signal: &[f64], params: &SignalParams) -> Result<Vec<f64>> {
    SignalSmoother::new(mesh, params)?.smooth(signal)
}

#[cfg(test)]
mod tests {
    use super::*;
    use meridian_mesh_core::shapes;

    #[test]
    fn constants_are_preserved_and_mass_is_conserved() {
        let s = shapes::torus(1.0, 0.3, 24, 12).unwrap();
        let sm = SignalSmoother::new(&s, &SignalParams::default()).unwrap();
        let c = sm.smooth(&vec![2.5; s.n_vertices()]).unwrap();
        assert!(c.iter().all(|v| (v - 2.5).abs() < 1e-12));
        // 1ᵀ M f = 1ᵀ M f̄ because L has zero row sums.
        let f: Vec<f64> = s.positions().iter().map(|p| p.x * p.y + p.z).collect();
        let g = sm.smooth(&f).unwrap();
        let m = meridian_operators::mass::vertex_areas(
            &s,
            meridian_operators::mass::MassKind::Barycentric,
        );
        let (a, b): (f64, f64) = (
            m.iter().zip(&f).map(|(m, f)| m * f).sum(),
            m.iter().zip(&g).map(|(m, g)| m * g).sum(),
        );
        assert!((a - b).abs() < 1e-12 * (1.0 + a.abs()));
        let v = sm
            .smooth_vectors(&s.positions().iter().map(|p| [p.x, p.y]).collect::<Vec<_>>())
            .unwrap();
        assert_eq!(v.len(), s.n_vertices());
    }

    #[test]
    fn bad_signals_are_typed_errors() {
        let s = shapes::icosphere(1).unwrap();
        let sm = SignalSmoother::new(&s, &SignalParams::default()).unwrap();
        let mut f = vec![0.0; s.n_vertices()];
        f[3] = f64::NAN;
        assert!(matches!(sm.smooth(&f), Err(FairingError::NonFiniteSignal { vertex: 3 })));
        assert!(matches!(sm.smooth(&[1.0]), Err(FairingError::LengthMismatch { .. })));
        assert!(matches!(
            SignalSmoother::new(
                &s,
                &SignalParams { time: TimeStep::Absolute(-1.0), ..Default::default() }
            ),
            Err(FairingError::InvalidParameter { .. })
        ));
    }
}
