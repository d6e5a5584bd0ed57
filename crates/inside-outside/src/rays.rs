//! Ray parity and multi-ray voting on the spatial layer's watertight ray casting.
//!
//! **Parity**: cast one ray from the query and count the surface crossings; odd means inside.
//! The spatial layer's ray–triangle test is watertight and breaks ties on shared edges and
//! vertices by symbolic perturbation, so a ray through an edge or a vertex of a surface counts
//! exactly one crossing: never zero, never two. Exact answer on closed, consistently meshed
//! surfaces; any hole the ray passes through flips it.
//!
//! **Voting**: `k` rays in seeded random directions; the value is the fraction of odd counts and
//! the query is inside when it is at least ½. A hole now flips only the rays through it.
//!
//! A query exactly on the surface counts the face it lies on as a crossing or not depending on
//! the perturbation: its parity is either value. A query outside the mesh's bounding box is
//! outside (value 0) without casting a ray, as trimesh's `contains` does: no surface encloses
//! it, and on an open mesh this is also the right answer where a ray through a hole would
//! count an odd number of crossings.
//!
//! Crossings are counted, not collected ([`MeshBvh::hit_count_with`]): no allocation and no
//! sort per ray. The directions are drawn once per [`RayTest`] and shared by every query, so
//! the answers do not depend on the thread count or on the batch.

use meridian_mesh_core::TriMesh;
use meridian_mesh_core::spatial::{Aabb, MeshBvh, Ray, RayScratch};
use nalgebra::{Point3, Vector3};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

use crate::error::{InsideOutsideError, Result};
use crate::query::{BLOCK, map_blocks};

/// Parameters of [`RayTest`].
#[derive(Clone, Debug, PartialEq)]
pub struct RayParams {
    /// Rays per query for voting (odd avoids ties). Default 9.
    pub rays: usize,
    /// Seed of the ray directions. Default 0.
    pub seed: u64,
}

impl Default for RayParams {
    fn default() -> Self {
        Self { rays: 9, seed: 0 }
    }
}

/// Ray-casting inside tests over a mesh's BVH; build once, query from any thread.
///
/// ```
/// use meridian_inside_outside::rays::{RayParams, RayTest};
/// use nalgebra::Point3;
/// let s = meridian_mesh_core::shapes::icosphere(3)?;
/// let t = RayTest::new(&s, &RayParams::default())?;
/// assert_eq!(t.parities(&[Point3::origin(), Point3::new(2.0, 0.0, 0.0)])?, vec![1.0, 0.0]);
/// assert_eq!(t.votes(&[Point3::new(0.1, 0.2, 0.3)])?, vec![1.0]);
/// # Ok::<(), meridian_inside_outside::InsideOutsideError>(())
/// ```
#[derive(Clone, Debug)]
pub struct RayTest {
    tree: MeshBvh,
    bounds: Aabb,
    directions: Vec<Vector3<f64>>,
}

impl RayTest {
    /// Builds the BVH and draws the directions (uniform on the sphere).
    ///
    /// # Errors
    /// [`InsideOutsideError::Empty`] without faces, [`InsideOutsideError::InvalidParameter`] for
    /// zero rays.
    pub fn new(mesh: &TriMesh, params: &RayParams) -> Result<Self> {
        if mesh.n_faces() == 0 {
            return Err(InsideOutsideError::Empty { what: "the mesh has no faces" });
        }
        if params.rays == 0 {
            return Err(InsideOutsideError::InvalidParameter("at least one ray is needed".into()));
        }
        let mut rng = Pcg64::seed_from_u64(params.seed);
        let directions = (0..params.rays)
            .map(|_| {
                let z: f64 = rng.random_range(-1.0..1.0);
                let phi: f64 = rng.random_range(0.0..std::f64::consts::TAU);
                let r = (1.0 - z * z).sqrt();
                Vector3::new(r * phi.cos(), r * phi.sin(), z)
            })
            .collect();
        let tree = MeshBvh::new(mesh);
        let bounds = tree.bvh().bounds();
        Ok(Self { tree, bounds, directions })
    }

    fn inside_box(&self, q: &Point3<f64>) -> bool {
        (0..3).all(|k| self.bounds.min[k] <= q[k] && q[k] <= self.bounds.max[k])
    }

    /// Parity of one ray (the first direction): 1 inside, 0 outside.
    ///
    /// # Errors
    /// [`InsideOutsideError::NonFiniteQuery`].
    pub fn parities(&self, queries: &[Point3<f64>]) -> Result<Vec<f64>> {
        self.fractions(queries, &self.directions[..1])
    }

    /// Fraction of the rays with an odd crossing count (inside when `≥ ½`).
    ///
    /// # Errors
    /// [`InsideOutsideError::NonFiniteQuery`].
    pub fn votes(&self, queries: &[Point3<f64>]) -> Result<Vec<f64>> {
        self.fractions(queries, &self.directions)
    }

    /// Per query, the fraction of `directions` with an odd crossing count. Blocks of queries
    /// (neighbours in Morton order) cast one direction after the other, so consecutive rays are
    /// parallel and close, and walk the same nodes.
    fn fractions(&self, queries: &[Point3<f64>], directions: &[Vector3<f64>]) -> Result<Vec<f64>> {
        let k = directions.len() as f64;
        map_blocks(queries, |qs, out| {
            let mut scratch = RayScratch::default();
            let mut odd = [0u32; BLOCK];
            for d in directions {
                for (q, odd) in qs.iter().zip(&mut odd) {
                    let q = Point3::from(*q);
                    if self.inside_box(&q) {
                        // Queries are finite (checked) and directions unit vectors, so the
                        // ray check cannot fail; 0 crossings would be the answer if it did.
                        let n = self.tree.hit_count_with(&Ray::new(q, *d), &mut scratch);
                        *odd += (n.unwrap_or(0) % 2) as u32;
                    }
                }
            }
            for (o, n) in out.iter_mut().zip(odd) {
                *o = f64::from(n) / k;
            }
        })
    }
}
