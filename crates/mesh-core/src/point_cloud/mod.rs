//! Point clouds: the [`PointCloud`] value type and what is computed on it.
//!
//! - [`PointCloud`] ([`cloud`]): validated positions with optional unit normals and colours;
//!   read and written by [`crate::io::points`] (PLY, OBJ, `.xyz`/`.pts`/`.txt`/`.csv`, `.npy`,
//!   and the vertices of any mesh file);
//! - [`estimate_normals`] ([`normals`]): PCA normals over the `k` nearest neighbours, a radius or
//!   both, signed towards a viewpoint, along a direction or away from the centroid;
//! - [`point_areas`] ([`areas`]): the tangent-plane Voronoi area of every point, the weights of
//!   the point-cloud winding number.
//!
//! Neighbourhoods come from the spatial layer's [`crate::spatial::KdTree`], which the cloud
//! builds once and caches. Everything here is parallel over points and gives the same bits for
//! any thread count.
//!
//! ```
//! use meridian_mesh_core::point_cloud::{NormalParams, PointCloud, point_areas};
//! let sphere = meridian_mesh_core::shapes::icosphere(3)?;
//! let cloud = PointCloud::new(sphere.positions().to_vec())?
//!     .with_estimated_normals(&NormalParams::default())?;
//! let areas = point_areas(&cloud, 12)?;
//! // The areas of a unit sphere's samples add up to about its area, 4π.
//! let total: f64 = areas.iter().sum();
//! assert!((total - 4.0 * std::f64::consts::PI).abs() < 0.1);
//! # Ok::<(), meridian_mesh_core::MeshError>(())
//! ```

pub mod areas;
pub mod cloud;
pub mod normals;

pub use areas::point_areas;
pub use cloud::PointCloud;
pub use normals::{
    Neighbourhood, NormalOrientation, NormalParams, estimate_normals, estimate_normals_with_tree,
};
