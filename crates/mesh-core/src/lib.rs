//! # meridian-mesh-core
//!
//! The bottom layer of Meridian: the [`TriMesh`] and [`PointCloud`] value types and what every
//! algorithm above needs of them.
//!
//! - [`mesh`], [`edges`], [`topology`]: the validated triangle mesh, its edges and its
//!   connectivity summary (components, boundaries, manifoldness, orientation, genus);
//! - [`point_cloud`]: the validated point cloud (positions, unit normals, colours), PCA normal
//!   estimation over k nearest neighbours or a radius, and per-point areas;
//! - [`io`]: meshes (OBJ, PLY, OFF, STL, glTF/GLB), point clouds ([`io::points`]: PLY, OBJ,
//!   `.xyz`/`.pts`/`.txt`/`.csv`, `.npy`) and per-element values;
//! - [`geometry`]: per-element areas, normals, angles, lengths, whole-mesh measures, transforms;
//! - [`spatial`]: BVH, closest points, signed distance, rays, kd-tree, Morton order;
//! - [`memory`]: the memory a computation will need, checked against the available memory
//!   (or `--max-memory`) before allocating;
//! - [`sampling`], [`marching`], [`subdivide`], [`triangulate`], [`shapes`]: surface samples,
//!   marching cubes and tetrahedra, subdivision, polygon triangulation, procedural shapes.
//!
//! Conventions (see `docs/ARCHITECTURE.md`): positions are `f64` [`nalgebra::Point3`], triangles are
//! `[u32; 3]` counter-clockwise seen from outside; units are those of the input file; derived
//! connectivity is computed once on first use and shared by clones.
//!
//! The first program to write with this crate is `examples/getting_started.rs`
//! (`cargo run -p meridian-mesh-core --example mesh_core_getting_started -- MESH`).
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
pub mod memory;
pub mod mesh;
pub mod par;
pub mod point_cloud;
pub mod sampling;
pub mod seamed;
pub mod shapes;
pub mod spatial;
pub mod subdivide;
pub mod topology;
pub mod triangulate;

pub use edges::Edges;
pub use error::{MeshError, Result};
pub use mesh::{TriMesh, VertexAttributes};
pub use nalgebra;
pub use point_cloud::PointCloud;
pub use topology::Topology;
