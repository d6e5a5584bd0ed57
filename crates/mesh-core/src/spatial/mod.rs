//! Spatial queries on triangle meshes and point sets.
//!
//! - [`Bvh`]: a triangle bounding-volume hierarchy (binned SAH, flat nodes, parallel build).
//! - [`MeshBvh`]: a mesh with its BVH, answering closest-point ([`closest`]), signed-distance
//!   ([`signed`]) and ray ([`ray`]) queries, one at a time or batched in parallel.
//! - [`KdTree`]: k-nearest and radius search over point sets ([`kdtree`]).
//! - [`morton_order`]: a Z-curve processing order for batches of queries ([`morton`]).
//!
//! ```
//! use meridian_mesh_core::{shapes, spatial::MeshBvh, nalgebra::Point3};
//! let sphere = shapes::icosphere(3)?;
//! let tree = MeshBvh::new(&sphere);
//! let hit = tree.closest_point(&Point3::new(0.0, 0.0, 2.0))?;
//! assert!((hit.distance_squared.sqrt() - 1.0).abs() < 1e-2);
//! # Ok::<(), meridian_mesh_core::MeshError>(())
//! ```

#![allow(clippy::needless_range_loop, reason = "x, y, z loops index several arrays at once")]

pub mod bvh;
pub mod closest;
pub mod kdtree;
pub mod morton;
pub mod ray;
pub mod signed;
mod slab;
pub mod triangle;
pub mod watertight;
pub mod wide;

pub use bvh::{Aabb, Bvh};
pub use closest::{Closest, ClosestScratch};
pub use kdtree::{KdTree, Neighbour};
pub use morton::{MortonGrid, morton_order};
pub use ray::{Ray, RayHit, RayScratch};
pub use signed::SignedDistance;
pub use triangle::{Feature, TrianglePoint, closest_on_triangle};
pub use watertight::{Crossing, Shear};
pub use wide::WideBvh;

use crate::mesh::TriMesh;

/// A mesh together with its [`Bvh`]: owns both (the mesh is a cheap reference-counted clone), is
/// `Send + Sync`, and answers queries from any thread.
#[derive(Clone, Debug)]
pub struct MeshBvh {
    mesh: TriMesh,
    bvh: Bvh,
    /// The 4-wide tree ray casting traverses (`None` only beyond 2²⁸ triangles).
    wide: Option<WideBvh>,
}

impl MeshBvh {
    /// Builds the BVH of `mesh` (in parallel).
    pub fn new(mesh: &TriMesh) -> Self {
        let bvh = Bvh::build(mesh);
        let wide = WideBvh::collapse(&bvh);
        Self { mesh: mesh.clone(), bvh, wide }
    }

    /// Bytes held beyond the mesh: the binary tree and the 4-wide tree of ray casting.
    pub fn memory_bytes(&self) -> usize {
        self.bvh.memory_bytes() + self.wide.as_ref().map_or(0, WideBvh::memory_bytes)
    }

    /// The mesh.
    pub fn mesh(&self) -> &TriMesh {
        &self.mesh
    }

    /// The tree.
    pub fn bvh(&self) -> &Bvh {
        &self.bvh
    }
}
