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
//! use meridian_registration::{register, IcpOptions, Method, Sampling, Source, Target};
//! use meridian_registration::synthetic::{lumpy, motion};
//! use meridian_mesh_core::{geometry::transform_isometry, nalgebra::{Point3, Vector3}};
//!
//! let shape = lumpy(3)?;
//! let g = motion(&Vector3::z(), 20.0, &Point3::origin(), &Vector3::new(0.1, 0.0, 0.0));
//! let scan = transform_isometry(&shape, &g)?;
//! let source = Source::mesh(&scan, 2000, Sampling::Fixed, 7)?;
//! let target = Target::mesh(&shape)?;
//! let opts = IcpOptions { method: Method::PointToPlane, ..IcpOptions::default() };
//! let r = register(&source, &target, &opts)?;
//! assert!(r.converged && !r.degenerate());
//! // The result undoes the motion.
//! assert!(r.transform.rotation.angle_to(&g.inverse().rotation) < 1e-6);
//! # Ok::<(), meridian_registration::RegistrationError>(())
//! ```

pub mod anderson;
mod check;
pub mod demo;
pub mod error;
pub mod icp;
pub mod multistart;
pub mod options;
mod order;
pub mod reduce;
pub mod rigid;
pub mod source;
pub mod synthetic;
pub mod target;

pub use error::{RegistrationError, Result, Role};
pub use icp::{Registration, register};
/// How estimated target normals are signed (mesh-core's, re-exported for [`IcpOptions`]).
pub use meridian_mesh_core::point_cloud::NormalOrientation;
pub use multistart::{MultiStart, register_multistart};
pub use options::{Acceleration, IcpOptions, Kernel, Method};
pub use rigid::Degeneracy;
pub use source::{Sampling, Source};
pub use target::Target;
