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
//! the perturbation: its parity is either value.

use meridian_mesh_core::TriMesh;
use meridian_mesh_core::spatial::{MeshBvh, Ray};
use nalgebra::{Point3, Vector3};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use rayon::prelude::*;

use crate::error::{InsideOutsideError, Result};
use crate::query::check_queries;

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
        Ok(Self { tree: MeshBvh::new(mesh), directions })
    }

    fn odd(&self, q: Point3<f64>, d: Vector3<f64>) -> Result<bool> {
        Ok(self.tree.all_hits(&Ray::new(q, d))?.len() % 2 == 1)
    }

    /// Parity of one ray (the first direction): 1 inside, 0 outside.
    ///
    /// # Errors
    /// [`InsideOutsideError::NonFiniteQuery`].
    pub fn parities(&self, queries: &[Point3<f64>]) -> Result<Vec<f64>> {
        check_queries(queries)?;
        queries
            .par_iter()
            .map(|&q| Ok(f64::from(u8::from(self.odd(q, self.directions[0])?))))
            .collect()
    }

    /// Fraction of the rays with an odd crossing count (inside when `≥ ½`).
    ///
    /// # Errors
    /// [`InsideOutsideError::NonFiniteQuery`].
    pub fn votes(&self, queries: &[Point3<f64>]) -> Result<Vec<f64>> {
        check_queries(queries)?;
        let k = self.directions.len() as f64;
        queries
            .par_iter()
            .map(|&q| {
                let mut odd = 0usize;
                for &d in &self.directions {
                    odd += usize::from(self.odd(q, d)?);
                }
                Ok(odd as f64 / k)
            })
            .collect()
    }
}
