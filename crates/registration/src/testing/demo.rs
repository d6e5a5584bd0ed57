//! The registration step of `meridian demo`: a built-in shape moved by a known motion and
//! registered back.

use meridian_mesh_core::TriMesh;
use meridian_mesh_core::geometry::transform_isometry;
use meridian_mesh_core::nalgebra::{Isometry3, Vector3};

use crate::error::Result;
use crate::icp::{Registration, register};
use crate::params::{IcpParams, Method};
use crate::source::{Sampling, Source};
use crate::target::Target;
use crate::testing::synthetic::{extent, lumpy, motion, motion_error};

/// What the demo measured.
#[derive(Clone, Debug)]
pub struct DemoResult {
    /// The method.
    pub method: Method,
    /// The registration report.
    pub registration: Registration,
    /// Angle between the recovered and the true rotation, degrees.
    pub rotation_error_degrees: f64,
    /// Distance between where the recovered and the true motion put the shape's centre, as a
    /// fraction of its bounding-box diagonal.
    pub translation_error: f64,
}

/// The demo's case: a lumpy ellipsoid and the known motion applied to it (25° about a skew axis
/// through its centre, then a shift of 10% of its diagonal); the demo registers the moved shape
/// back onto it (also drawn, before and after, in the demo's report).
///
/// # Errors
/// Not expected (the shape is built in).
pub fn known_motion_case() -> Result<(TriMesh, Isometry3<f64>)> {
    let shape = lumpy(4)?;
    let (diag, centre) = extent(&shape);
    let g = motion(
        &Vector3::new(1.0, 2.0, 0.5),
        25.0,
        &centre,
        &(Vector3::new(0.06, -0.05, 0.04) * diag),
    );
    Ok((shape, g))
}

/// Moves a lumpy ellipsoid by 25° about a skew axis and 10% of its diagonal, samples 5000
/// points of the moved surface from `seed`, and registers them back onto the original with
/// `method`. The recovered transform should be the inverse of the motion.
///
/// ```
/// use meridian_registration::{testing::demo::known_motion, Method};
/// let d = known_motion(Method::PointToPlane, 1)?;
/// assert!(d.registration.converged && d.rotation_error_degrees < 0.01);
/// # Ok::<(), meridian_registration::RegistrationError>(())
/// ```
///
/// # Errors
/// Not expected (the inputs are built in).
pub fn known_motion(method: Method, seed: u64) -> Result<DemoResult> {
    known_motion_with(&IcpParams { method, seed, ..IcpParams::default() })
}

/// [`known_motion`] with any options (`options.seed` also draws the samples), e.g. to compare
/// ICP variants on the demo's case.
///
/// # Errors
/// Invalid `options`, as for [`register`].
pub fn known_motion_with(options: &IcpParams) -> Result<DemoResult> {
    let (method, seed) = (options.method, options.seed);
    let (shape, g) = known_motion_case()?;
    let (diag, centre) = extent(&shape);
    let moved = transform_isometry(&shape, &g)?;
    let source = Source::mesh(&moved, 5000, Sampling::Fixed, seed)?;
    let target = Target::mesh(&shape)?;
    let registration = register(&source, &target, options)?;
    let truth = g.inverse();
    let (rot, tr) = motion_error(&registration.transform, &truth, &(g * centre));
    Ok(DemoResult {
        method,
        registration,
        rotation_error_degrees: rot,
        translation_error: tr / diag,
    })
}
