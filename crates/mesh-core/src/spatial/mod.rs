//! Spatial queries on triangle meshes and point sets.
//!
//! - [`Bvh`]: a bounding-volume hierarchy over triangles or any boxed primitives (binned SAH, or
//!   median splits for per-node algorithms such as the winding numbers; flat nodes, parallel
//!   build).
//! - [`MeshBvh`]: a mesh with its BVH, answering closest-point ([`closest`]), signed-distance
//!   ([`signed`]) and ray ([`ray`]) queries, one at a time or batched in parallel.
//! - [`KdTree`]: k-nearest and radius search over point sets ([`kdtree`]).
//! - [`morton_order`] and [`morton_points`]: a Z-curve processing order for batches of queries,
//!   as indices or as the points themselves ([`morton`]).
//!
//! ## One naming rule for queries
//!
//! Every query of [`MeshBvh`] and [`KdTree`] is named for what one query returns, and its
//! variants follow one rule:
//!
//! - **singular = one query, plural = a batch.** `closest_point` / `closest_points`,
//!   `first_hit` / `first_hits`; where one query already returns a list (`k_nearest`,
//!   `in_radius`, `all_hits`) the batch returns lists (`k_nearest_lists`, `in_radius_lists`,
//!   `all_hits_lists`). A batch takes a slice, runs in parallel and answers in input order,
//!   with the same results for any thread count.
//! - **`_with(…, &mut Scratch)` = caller-owned scratch** (a traversal stack or an output
//!   buffer), so that a loop of queries allocates nothing: `closest_point_with`,
//!   `hit_count_with`, `k_nearest_with`, `first_hits_with`.
//! - **a distance limit is an argument, `max_distance: Option<f64>`**, never a `_within` twin:
//!   `None` searches everywhere, `Some(d)` returns `None` where nothing is within `d` (inclusive)
//!   and prunes the search with it.
//!
//! ```
//! use meridian_mesh_core::{shapes, spatial::MeshBvh, nalgebra::Point3};
//! let sphere = shapes::icosphere(3)?;
//! let tree = MeshBvh::new(&sphere);
//! let hit = tree.closest_point(&Point3::new(0.0, 0.0, 2.0), None)?.expect("no limit");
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

pub use bvh::{Aabb, Bvh, FlatNode, Split};
pub use closest::{Closest, ClosestScratch};
pub use kdtree::{KdTree, Neighbour};
pub use morton::{MortonGrid, MortonPoint, morton_order, morton_points};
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
