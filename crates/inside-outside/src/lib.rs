//! # meridian-inside-outside
//!
//! Is this point inside the shape? Four answers, from the cheapest to the most robust:
//!
//! - the **generalized winding number** ([`WindingNumber`], Jacobson et al. 2013): the sum of the
//!   signed solid angles of all triangles over `4π`, exact, evaluated through a hierarchy of
//!   boundary caps; `1` inside and `0` outside a closed mesh, and a graceful, harmonic value on
//!   meshes with holes, overlaps or non-manifold parts;
//! - the **fast winding number** ([`FastWindingNumber`], Barill et al. 2018): the same field from
//!   multipole (dipole) expansions of order 0, 1 or 2 per hierarchy node, with a per-query error
//!   bound and accuracy parameter `β`; for triangle meshes and for oriented point clouds with
//!   per-point areas ([`OrientedPoints`]; mesh-core's
//!   [`point_areas`](meridian_mesh_core::point_cloud::point_areas) estimates them when there
//!   are none);
//! - **ray parity** and **multi-ray voting** ([`rays::RayTest`]) with the spatial layer's
//!   watertight ray–triangle test, cast through one 2D stabbing grid per fixed direction: exact
//!   on clean closed meshes, fooled by holes;
//! - [`segment`]: labels and fields for query batches and regular grids (voxelisation).
//!
//! All of them answer through one trait, [`InsideOutside`] ([`field`]): a value at a point
//! (inside when `≥ ½`), values for a batch in parallel, inside or not; a new method (a neural
//! occupancy field, say) implements its one required method and works with [`segment`].
//!
//! On dev meshes with 1/5/10% of the faces removed (`examples/robustness.rs`), the winding
//! number keeps 99.97–100% of the closed mesh's grid labels, multi-ray voting 99.7–100%, single
//! ray parity 92.5–99.5%.
//!
//! On the surface: the exact winding number (and the fast one, whose near field is exact) gives
//! the mean of the two one-sided limits (`½` on a closed mesh); ray parity gives either label.
//! Non-manifold and self-intersecting meshes keep a well-defined winding number (it counts
//! overlapping shells twice); point clouds need normals ([`InsideOutsideError::MissingNormals`]).
//!
//! Conventions: counter-clockwise faces seen from outside (outward normals), so the winding number
//! is positive inside. A query exactly on the surface gets the mean of the two one-sided limits
//! (`½` on a closed mesh) from the exact winding number. Every batch evaluation runs in parallel
//! over queries and gives the same bits for any thread count.
//!
//! Vector code: AVX2 and, for the fast winding number, AVX-512 where the CPU has them, chosen at
//! run time; `MERIDIAN_SIMD=avx2` (or `scalar`) caps the choice, to measure the paths of other
//! machines on one. Every path gives the same bits.
//!
//! ```
//! use meridian_inside_outside::{FastParams, FastWindingNumber, InsideOutside, WindingNumber};
//! use nalgebra::Point3;
//! let sphere = meridian_mesh_core::shapes::icosphere(3)?;
//! let queries = [Point3::new(0.0, 0.0, 0.5), Point3::new(0.0, 3.0, 0.0)];
//! let exact = WindingNumber::new(&sphere)?.values(&queries)?;
//! let fast = FastWindingNumber::new(&sphere, &FastParams::default())?.values(&queries)?;
//! assert!((exact[0] - 1.0).abs() < 1e-12 && exact[1].abs() < 1e-12);
//! assert!((fast[0] - exact[0]).abs() < 1e-2 && (fast[1] - exact[1]).abs() < 1e-2);
//! # Ok::<(), meridian_inside_outside::InsideOutsideError>(())
//! ```

pub mod error;
pub mod exact;
pub mod fast;
pub mod field;
mod query;
pub mod rays;
pub mod segment;
pub mod signed;
mod simd;
pub mod solid_angle;
#[cfg(any(test, feature = "testing"))]
pub mod testing;
mod turns;
mod walk;

pub use error::{InsideOutsideError, Result};
pub use exact::{WindingNumber, winding_number, winding_number_direct};
pub use fast::{ExpansionOrder, FastParams, FastWindingNumber, OrientedPoints};
pub use field::InsideOutside;
pub use signed::{SignRule, signed_distances};
pub use solid_angle::solid_angle;
