//! # meridian-registration
//!
//! Rigid registration by the iterative closest point algorithm: point-to-point (Besl and McKay
//! 1992, closed-form Kabsch step) and point-to-plane (Chen and Medioni 1992, linearised 6×6
//! step), onto meshes (closest points on triangles through a BVH) or point clouds (kd-tree,
//! normals estimated by PCA when missing), from meshes (area-weighted samples) or clouds.
//! Robustness: a maximum correspondence distance, trimming, Huber and Tukey kernels, and a
//! multi-start over the 24 cube rotations. The [`Registration`] report says whether it
//! converged, the final RMSE and fitness, and whether the problem is degenerate (sliding on a
//! plane, cylinder or sphere), from the eigenvalues of the 6×6 normal matrix.
//!
//! Deterministic: for a given input, options and seed the result is the same bits for any
//! thread count (samples per seeded block, correspondences in input order, sums in fixed chunks
//! combined in order).
//!
//! ```
//! use meridian_registration::{register, IcpParams, Method, Sampling, Source, Target};
//! use meridian_mesh_core::nalgebra::{Isometry3, Point3, Vector3};
//! use meridian_mesh_core::{geometry::transform_isometry, shapes};
//!
//! // An ellipsoid with three different semi-axes: no rotational symmetry near the start.
//! let sphere = shapes::icosphere(3)?;
//! let stretched = sphere.positions().iter().map(|p| Point3::new(p.x, 0.7 * p.y, 0.5 * p.z));
//! let shape = sphere.with_positions(stretched.collect())?;
//! let g = Isometry3::new(Vector3::new(0.1, 0.0, 0.0), Vector3::z() * 20f64.to_radians());
//! let scan = transform_isometry(&shape, &g)?;
//! let source = Source::mesh(&scan, 2000, Sampling::Fixed, 7)?;
//! let target = Target::mesh(&shape)?;
//! let opts = IcpParams { method: Method::PointToPlane, ..IcpParams::default() };
//! let r = register(&source, &target, &opts)?;
//! assert!(r.converged && !r.degenerate());
//! // The result undoes the motion.
//! assert!(r.transform.rotation.angle_to(&g.inverse().rotation) < 1e-6);
//! # Ok::<(), meridian_registration::RegistrationError>(())
//! ```

pub mod anderson;
mod check;
pub mod error;
pub mod icp;
pub mod multistart;
mod order;
pub mod params;
pub mod reduce;
pub mod rigid;
pub mod source;
pub mod target;
#[cfg(any(test, feature = "testing"))]
pub mod testing;

pub use error::{RegistrationError, Result, Role};
pub use icp::{Registration, register};
/// How estimated target normals are signed (mesh-core's, re-exported for [`IcpParams`]).
pub use meridian_mesh_core::point_cloud::NormalOrientation;
pub use multistart::{MultiStart, register_multistart};
pub use params::{Acceleration, IcpParams, Kernel, Method};
pub use rigid::Degeneracy;
pub use source::{Sampling, Source};
pub use target::Target;
