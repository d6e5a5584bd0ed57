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
//! Crossings are counted, not collected. The directions are drawn once per [`RayTest`] and
//! shared by every query, so each gets its own structure (module `grid`): the triangles projected
//! along it into a 2D grid, where a ray is a point-stabbing query plus a depth cut, decided by
//! the same watertight test (module `watertight`) the spatial layer's BVH runs, with the same counts
//! bit for bit. Meshes whose coordinates the grids' error analysis does not cover (beyond
//! `1e30`) are cast through the BVH ([`MeshBvh::hit_count_with`]) instead. The answers do not
//! depend on the thread count or on the batch.

mod grid;
mod watertight;

use meridian_mesh_core::TriMesh;
use meridian_mesh_core::spatial::{Aabb, MeshBvh, MortonGrid, Ray, RayScratch, morton_order};
use nalgebra::{Point3, Vector3};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

use crate::error::{InsideOutsideError, Result};
use crate::field::InsideOutside;
use crate::query::{BLOCK, check_queries, map_blocks};

/// From this many queries, each direction buckets them by grid cell before casting
/// ([`DirectionGrid::parities`]); fewer are cast one by one.
const BUCKET_FROM: usize = 4096;

/// Queries per task of the final sum.
const QUERY_CHUNK: usize = 4096;
use grid::DirectionGrid;
use rayon::prelude::*;

/// Multi-ray voting as an [`InsideOutside`] field: the value is the fraction of all
/// [`RayTest::directions`] with an odd crossing count ([`RayTest::votes`]); a test with one
/// direction is the parity test. [`InsideOutside::value`] gives NaN for a non-finite query.
impl InsideOutside for RayTest {
    fn value(&self, q: Point3<f64>) -> f64 {
        self.votes(&[q]).map_or(f64::NAN, |v| v[0])
    }

    fn values(&self, queries: &[Point3<f64>]) -> Result<Vec<f64>> {
        self.votes(queries)
    }
}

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
    bounds: Aabb,
    directions: Vec<Vector3<f64>>,
    caster: Caster,
}

/// How the rays are cast.
#[derive(Clone, Debug)]
enum Caster {
    /// One stabbing grid per direction over the mesh's triangles.
    Grids { grids: Vec<DirectionGrid>, triangles: Vec<[[f64; 3]; 3]> },
    /// The spatial layer's BVH (coordinates the grids do not cover).
    Bvh(MeshBvh),
}

impl RayTest {
    /// Draws the directions (uniform on the sphere) and builds one stabbing grid per direction.
    ///
    /// # Errors
    /// [`InsideOutsideError::Empty`] without faces, [`InsideOutsideError::InvalidParameter`] for
    /// zero rays.
    pub fn new(mesh: &TriMesh, params: &RayParams) -> Result<Self> {
        if params.rays == 0 {
            return Err(InsideOutsideError::InvalidParameter {
                name: "rays",
                reason: "at least one ray is needed, got 0".into(),
            });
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
        Self::build(mesh, directions)
    }

    /// A test with the given ray directions (any non-zero length; each is scaled so that its
    /// largest component is `±1`, see [`RayTest::directions`]; the first is the one of
    /// [`RayTest::parities`]).
    ///
    /// ```
    /// use meridian_inside_outside::rays::RayTest;
    /// use nalgebra::{Point3, Vector3};
    /// let s = meridian_mesh_core::shapes::icosphere(2)?;
    /// let t = RayTest::with_directions(&s, &[Vector3::z(), Vector3::new(1.0, 1.0, 0.0)])?;
    /// assert_eq!(t.votes(&[Point3::origin()])?, vec![1.0]);
    /// # Ok::<(), meridian_inside_outside::InsideOutsideError>(())
    /// ```
    ///
    /// # Errors
    /// [`InsideOutsideError::Empty`] without faces, [`InsideOutsideError::InvalidParameter`]
    /// without directions or for a zero or non-finite one.
    pub fn with_directions(mesh: &TriMesh, directions: &[Vector3<f64>]) -> Result<Self> {
        if directions.is_empty() {
            return Err(InsideOutsideError::InvalidParameter {
                name: "directions",
                reason: "at least one ray direction is needed".into(),
            });
        }
        if let Some(i) = directions
            .iter()
            .position(|d| !d.iter().all(|x| x.is_finite()) || *d == Vector3::zeros())
        {
            return Err(InsideOutsideError::InvalidParameter {
                name: "directions",
                reason: format!("ray direction {i} is zero or non-finite"),
            });
        }
        // Largest component ±1, as the error bounds of the grids assume (`|1/d[kz]| ≥ 1`);
        // the direction of a ray, hence its crossings, does not depend on its length.
        Self::build(mesh, directions.iter().map(|d| d / d.amax()).collect())
    }

    fn build(mesh: &TriMesh, directions: Vec<Vector3<f64>>) -> Result<Self> {
        if mesh.n_faces() == 0 {
            return Err(InsideOutsideError::Empty { what: "the mesh has no faces" });
        }
        // In Morton order of their centroids: triangles under neighbouring cells of any
        // direction's grid are then mostly neighbours in memory too. Counts ignore the order.
        let centroids: Vec<Point3<f64>> = (0..mesh.n_faces())
            .map(|f| {
                let [a, b, c] = mesh.triangle(f);
                Point3::from((a.coords + b.coords + c.coords) / 3.0)
            })
            .collect();
        let triangles: Vec<[[f64; 3]; 3]> = morton_order(&centroids, MortonGrid::PerAxis)
            .iter()
            .map(|&f| mesh.triangle(f as usize).map(|p| [p.x, p.y, p.z]))
            .collect();
        // The BVH's root box (f64 box rounded outward to f32): the same queries skip casting.
        let mut b = Aabb::EMPTY;
        for t in &triangles {
            for p in t {
                b.grow_point(p);
            }
        }
        let bounds = Aabb {
            min: b.min.map(|x| f64::from(grid::round_down(x))),
            max: b.max.map(|x| f64::from(grid::round_up(x))),
        };
        let grids: Option<Vec<DirectionGrid>> =
            directions.par_iter().map(|d| DirectionGrid::new(d, &triangles, &bounds)).collect();
        let caster = match grids {
            Some(grids) => Caster::Grids { grids, triangles },
            None => Caster::Bvh(MeshBvh::new(mesh)),
        };
        Ok(Self { bounds, directions, caster })
    }

    /// The ray directions, the first being that of [`RayTest::parities`].
    pub fn directions(&self) -> &[Vector3<f64>] {
        &self.directions
    }

    /// Bytes held by the casting structures beyond the mesh.
    pub fn memory_bytes(&self) -> usize {
        match &self.caster {
            Caster::Grids { grids, triangles } => {
                grids.iter().map(DirectionGrid::memory_bytes).sum::<usize>()
                    + std::mem::size_of_val(triangles.as_slice())
            }
            Caster::Bvh(t) => t.bvh().memory_bytes(),
        }
    }

    fn inside_box(&self, q: &[f64; 3]) -> bool {
        (0..3).all(|k| self.bounds.min[k] <= q[k] && q[k] <= self.bounds.max[k])
    }

    /// Parity of one ray (the first direction): 1 inside, 0 outside.
    ///
    /// # Errors
    /// [`InsideOutsideError::NonFiniteQuery`].
    pub fn parities(&self, queries: &[Point3<f64>]) -> Result<Vec<f64>> {
        self.fractions(queries, 1)
    }

    /// Fraction of the rays with an odd crossing count (inside when `≥ ½`).
    ///
    /// # Errors
    /// [`InsideOutsideError::NonFiniteQuery`].
    pub fn votes(&self, queries: &[Point3<f64>]) -> Result<Vec<f64>> {
        self.fractions(queries, self.directions.len())
    }

    /// Per query, the fraction of the first `k` directions with an odd crossing count. Blocks
    /// of queries (neighbours in Morton order) cast one direction after the other, so
    /// consecutive rays are parallel and close, and read the same cells.
    fn fractions(&self, queries: &[Point3<f64>], k: usize) -> Result<Vec<f64>> {
        let scale = k as f64;
        if let (Caster::Grids { grids, triangles }, true) =
            (&self.caster, queries.len() >= BUCKET_FROM)
        {
            check_queries(queries)?;
            let which: Vec<u32> = (0..queries.len() as u32)
                .filter(|&i| {
                    let q = &queries[i as usize];
                    self.inside_box(&[q.x, q.y, q.z])
                })
                .collect();
            // Directions in parallel (each also casts in parallel), summed per query in
            // direction order.
            let bits: Vec<Vec<u8>> =
                grids[..k].par_iter().map(|g| g.parities(queries, &which, triangles)).collect();
            let mut out = vec![0.0; queries.len()];
            out.par_chunks_mut(QUERY_CHUNK).enumerate().for_each(|(c, o)| {
                let first = c * QUERY_CHUNK;
                for (j, o) in o.iter_mut().enumerate() {
                    let n: u32 = bits.iter().map(|b| u32::from(b[first + j])).sum();
                    *o = f64::from(n) / scale;
                }
            });
            return Ok(out);
        }
        map_blocks(queries, |qs, out| {
            let mut odd = [0u32; BLOCK];
            let mut inside = [false; BLOCK];
            for (q, i) in qs.iter().zip(&mut inside) {
                *i = self.inside_box(q);
            }
            match &self.caster {
                Caster::Grids { grids, triangles } => {
                    for g in &grids[..k] {
                        for ((q, odd), _) in qs.iter().zip(&mut odd).zip(&inside).filter(|x| *x.1) {
                            *odd += u32::from(g.odd(q, triangles));
                        }
                    }
                }
                Caster::Bvh(tree) => {
                    let mut scratch = RayScratch::default();
                    for d in &self.directions[..k] {
                        for ((q, odd), _) in qs.iter().zip(&mut odd).zip(&inside).filter(|x| *x.1) {
                            // Queries are finite (checked) and directions non-zero, so the ray
                            // check cannot fail; 0 crossings would be the answer if it did.
                            let ray = Ray::new(Point3::from(*q), *d);
                            let n = tree.hit_count_with(&ray, &mut scratch);
                            *odd += (n.unwrap_or(0) % 2) as u32;
                        }
                    }
                }
            }
            for (o, n) in out.iter_mut().zip(odd) {
                *o = f64::from(n) / scale;
            }
        })
    }
}
