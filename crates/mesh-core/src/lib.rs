//! # meridian-mesh-core
//!
//! The bottom layer of Meridian: the [`TriMesh`] value type, file IO, topology, per-element
//! geometry, procedural shapes and (later) spatial queries.
//!
//! Conventions (see `docs/ARCHITECTURE.md`): positions are `f64` [`nalgebra::Point3`], triangles are
//! `[u32; 3]` counter-clockwise seen from outside; units are those of the input file; derived
//! connectivity is computed once on first use and shared by clones.
//!
//! ```
//! use meridian_mesh_core::{shapes, geometry};
//! let sphere = shapes::icosphere(2)?;
//! let edges = sphere.edges();
//! // Euler characteristic of a sphere.
//! let chi = sphere.n_vertices() as i64 - edges.len() as i64 + sphere.n_faces() as i64;
//! assert_eq!(chi, 2);
//! assert_eq!(geometry::face_areas(&sphere).len(), 320);
//! // The cached topology summary says the same, and more.
//! let topo = sphere.topology();
//! assert_eq!((topo.euler_characteristic(), topo.genus()), (2, Some(0)));
//! assert!(topo.is_closed() && topo.is_manifold() && topo.is_orientable());
//! # Ok::<(), meridian_mesh_core::MeshError>(())
//! ```

pub mod edges;
pub mod error;
pub mod geometry;
pub mod io;
pub mod marching;
pub mod mesh;
pub mod par;
pub mod sampling;
pub mod shapes;
pub mod spatial;
pub mod subdivide;
pub mod topology;
pub mod triangulate;

pub use edges::Edges;
pub use error::{MeshError, Result};
pub use mesh::{TriMesh, VertexAttributes};
pub use nalgebra;
pub use topology::Topology;
