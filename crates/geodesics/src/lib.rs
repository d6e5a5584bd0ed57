//! # meridian-geodesics
//!
//! Geodesic distances on triangle meshes:
//! - [`exact`]: exact polyhedral distances and shortest paths by window propagation (MMP in the
//!   form of Surazhsky et al. 2005), from any number of vertex, edge or face-point sources, with an
//!   optional cutoff;
//! - [`dijkstra`]: shortest paths along edges (an upper bound, the cheapest baseline);
//! - [`fmm`]: fast marching on triangles (Kimmel & Sethian 1998), first-order accurate;
//! - [`heat`]: the heat method (Crane et al. 2013), fast and approximate;
//! - [`hybrid`]: the crease-aware hybrid, the heat method on nearly flat patches and exact
//!   propagation in a band along sharp creases.
//!
//! Unreachable vertices (another connected component, beyond a cutoff) get `f64::INFINITY`.
//!
//! The first program to write with this crate is `examples/getting_started.rs`
//! (`cargo run -p meridian-geodesics --example geodesics_getting_started -- MESH`).
//!
//! ```
//! use meridian_geodesics::{exact_distance, dijkstra_distance};
//! let mesh = meridian_mesh_core::shapes::icosphere(2)?;
//! let exact = exact_distance(&mesh, &[0])?;
//! let graph = dijkstra_distance(&mesh, &[0])?;
//! // Paths along edges are never shorter than geodesics.
//! assert!(exact.iter().zip(&graph).all(|(e, g)| *e <= g + 1e-12));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod dijkstra;
pub mod error;
pub mod exact;
pub mod fmm;
pub mod heat;
pub mod hybrid;
pub mod point;
mod surface;

pub use dijkstra::dijkstra_distance;
pub use error::{GeodesicsError, Result};
pub use exact::{ExactField, ExactGeodesics, ExactParams, exact_distance};
pub use fmm::fmm_distance;
pub use heat::{Boundary, HeatParams, HeatSolver, LaplacianKind, heat_distance};
pub use hybrid::{HybridParams, HybridSolver, hybrid_distance};
pub use point::SurfacePoint;
