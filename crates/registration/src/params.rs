//! Settings of a registration ([`IcpParams`]: method, iterations, tolerances, kernels, sampling).

use meridian_mesh_core::nalgebra::Isometry3;

use crate::error::{RegistrationError, Result};
use meridian_mesh_core::point_cloud::NormalOrientation;

/// The error ICP minimises.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// Point-to-point (Besl and McKay 1992): `Σ w |T x − q|²`, closed-form Kabsch step.
    #[default]
    PointToPoint,
    /// Point-to-plane (Chen and Medioni 1992): `Σ w ((T x − q)·n)²`, linearised 6×6 step.
    PointToPlane,
}

/// Robust kernel on residuals (iteratively reweighted least squares). Scales are lengths in the
/// units of the input.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Kernel {
    /// Plain least squares.
    #[default]
    L2,
    /// Huber: weight 1 up to `k`, `k/|r|` beyond.
    Huber(f64),
    /// Tukey's biweight: weight `(1 − (r/c)²)²` below `c`, 0 beyond.
    Tukey(f64),
}

impl Kernel {
    /// IRLS weight of residual magnitude `r`.
    #[inline]
    pub fn weight(self, r: f64) -> f64 {
        match self {
            Kernel::L2 => 1.0,
            Kernel::Huber(k) => {
                if r <= k {
                    1.0
                } else {
                    k / r
                }
            }
            Kernel::Tukey(c) => {
                if r < c {
                    let u = 1.0 - (r / c) * (r / c);
                    u * u
                } else {
                    0.0
                }
            }
        }
    }
}

/// How the ICP iteration is sped up.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Acceleration {
    /// Plain ICP.
    None,
    /// Anderson acceleration of the motion with an energy safeguard ([`crate::anderson`]): a
    /// proposal that does not lower the truncated least-squares energy (`Σ min(r², d_max²)`,
    /// `r` the point or plane residual) is replaced by the plain step, so the energy still
    /// decreases monotonically. The default; applied to point-to-point ICP only, which it
    /// makes converge in several times fewer iterations (point-to-plane steps are already
    /// near-Newton).
    #[default]
    Anderson,
}

/// Settings of [`crate::register`]. `Default` gives point-to-point, 100 iterations, no distance
/// limit, no trimming, plain least squares.
#[derive(Clone, Debug, PartialEq)]
pub struct IcpParams {
    /// Point-to-point or point-to-plane.
    pub method: Method,
    /// Iteration cap.
    pub max_iterations: usize,
    /// Pairs farther apart than this are ignored (`f64::INFINITY`: none).
    pub max_correspondence_distance: f64,
    /// Fraction of the remaining pairs with the largest distances rejected every iteration
    /// (trimmed ICP, Chetverikov et al. 2002), in `[0, 1)`.
    pub trim_fraction: f64,
    /// Robust kernel on the residuals.
    pub kernel: Kernel,
    /// Converged when an iteration rotates by less than this (radians) ...
    pub rotation_tolerance: f64,
    /// ... and translates by less than this fraction of the target's diagonal.
    pub translation_tolerance: f64,
    /// Also converged when, between two consecutive iterations, the fitness changes by less
    /// than this ...
    pub fitness_change_tolerance: f64,
    /// ... and the RMSE by less than this (a length, in the units of the input). These two are
    /// Open3D's `relative_fitness` / `relative_rmse` criteria (which Open3D applies as absolute
    /// differences, as here); `0` (the default) disables them.
    pub rmse_change_tolerance: f64,
    /// Acceleration of the iteration.
    pub acceleration: Acceleration,
    /// Seed of the source samples (mesh sources).
    pub seed: u64,
    /// Estimate normals of a cloud target that has none.
    pub estimate_normals: bool,
    /// Neighbours used to estimate a normal.
    pub normal_neighbours: usize,
    /// How estimated normals are signed.
    pub orientation: NormalOrientation,
    /// `λ_min/λ_max` below which the result is flagged degenerate.
    pub degeneracy_threshold: f64,
    /// The initial guess of the motion mapping source onto target.
    pub initial: Isometry3<f64>,
}

impl Default for IcpParams {
    fn default() -> Self {
        Self {
            method: Method::PointToPoint,
            max_iterations: 100,
            max_correspondence_distance: f64::INFINITY,
            trim_fraction: 0.0,
            kernel: Kernel::L2,
            rotation_tolerance: 1e-7,
            translation_tolerance: 1e-7,
            fitness_change_tolerance: 0.0,
            rmse_change_tolerance: 0.0,
            acceleration: Acceleration::Anderson,
            seed: 0,
            estimate_normals: true,
            normal_neighbours: 12,
            orientation: NormalOrientation::AwayFromCentroid,
            degeneracy_threshold: 1e-4,
            initial: Isometry3::identity(),
        }
    }
}

impl IcpParams {
    /// Checks the ranges.
    ///
    /// # Errors
    /// [`RegistrationError::InvalidParameter`] naming the parameter.
    pub fn validate(&self) -> Result<()> {
        let bad = |name, reason: String| Err(RegistrationError::InvalidParameter { name, reason });
        if !crate::check::positive(self.max_correspondence_distance) {
            return bad(
                "max_correspondence_distance",
                format!("must be > 0, got {}", self.max_correspondence_distance),
            );
        }
        if !(0.0..1.0).contains(&self.trim_fraction) {
            return bad("trim_fraction", format!("must be in [0, 1), got {}", self.trim_fraction));
        }
        match self.kernel {
            Kernel::Huber(k) | Kernel::Tukey(k) if !(k > 0.0 && k.is_finite()) => {
                return bad("kernel", format!("the scale must be positive and finite, got {k}"));
            }
            _ => {}
        }
        if !(self.rotation_tolerance >= 0.0
            && self.translation_tolerance >= 0.0
            && self.fitness_change_tolerance >= 0.0
            && self.rmse_change_tolerance >= 0.0)
        {
            return bad("tolerance", "the convergence tolerances must be >= 0".into());
        }
        if !self.initial.to_homogeneous().iter().all(|x| x.is_finite()) {
            return bad("initial", "the initial transform is not finite".into());
        }
        Ok(())
    }
}
