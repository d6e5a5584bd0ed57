//! Closest point on a mesh: face, point, barycentric coordinates and squared distance.
//!
//! Depth-first traversal of the [`Bvh`](super::Bvh), nearer child first, pruning every box
//! farther than the best triangle so far. The per-triangle test is
//! [`super::closest_on_triangle`], which answers degenerate triangles by
//! their edges, so a sliver or a collapsed triangle neither returns NaN nor hides a neighbour.
//! Equal distances are broken towards the lower face index, so the answer does not depend on the
//! traversal order. Batches run in parallel, one output per query in input order.

use nalgebra::Point3;
use rayon::prelude::*;

use super::MeshBvh;
use super::bvh::arr;
use super::triangle::{Feature, closest_on_triangle};
use crate::error::{MeshError, Result};

/// The closest point of a mesh to a query.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Closest {
    /// Index of the closest face.
    pub face: u32,
    /// The closest point.
    pub point: Point3<f64>,
    /// Its barycentric coordinates in `face`.
    pub barycentric: [f64; 3],
    /// Squared distance from the query.
    pub distance_squared: f64,
    /// Which part of `face` the point lies on.
    pub feature: Feature,
}

/// Checks that every query is finite.
/// Queries must be finite and within the safe coordinate range
/// ([`crate::geometry::range::check_queries`]).
pub(crate) fn check_finite(points: &[Point3<f64>]) -> Result<()> {
    crate::geometry::range::check_queries(points)
}

/// Reusable traversal stack of the closest-point queries, for callers that issue many single
/// queries (one scratch per thread, e.g. through rayon's `map_init`) and must not allocate per
/// query.
#[derive(Clone, Debug, Default)]
pub struct ClosestScratch {
    stack: Vec<(u32, f64)>,
}

impl ClosestScratch {
    /// An empty scratch (it grows to the tree's depth on first use and is then reused).
    pub fn new() -> Self {
        Self { stack: Vec::with_capacity(64) }
    }
}

impl MeshBvh {
    /// Closest point of the mesh to `p`; with `max_distance`, `None` when nothing is that close
    /// (the limit also prunes the search). Without a limit the answer is always `Some`.
    ///
    /// # Errors
    /// [`MeshError::NonFiniteQuery`] when `p` has a NaN or infinite coordinate;
    /// [`MeshError::InvalidArgument`] for a negative or NaN `max_distance`.
    pub fn closest_point(
        &self,
        p: &Point3<f64>,
        max_distance: Option<f64>,
    ) -> Result<Option<Closest>> {
        self.closest_point_with(p, max_distance, &mut ClosestScratch::new())
    }

    /// [`MeshBvh::closest_point`] with a caller-owned traversal stack: no allocation once the
    /// scratch has grown to the tree's depth.
    ///
    /// ```
    /// use meridian_mesh_core::{shapes, spatial::{ClosestScratch, MeshBvh}, nalgebra::Point3};
    /// let tree = MeshBvh::new(&shapes::icosphere(2)?);
    /// let mut scratch = ClosestScratch::new();
    /// let far = Point3::new(3.0, 0.0, 0.0);
    /// assert!(tree.closest_point_with(&far, Some(1.0), &mut scratch)?.is_none());
    /// assert!(tree.closest_point_with(&far, Some(2.5), &mut scratch)?.is_some());
    /// # Ok::<(), meridian_mesh_core::MeshError>(())
    /// ```
    ///
    /// # Errors
    /// As [`MeshBvh::closest_point`].
    pub fn closest_point_with(
        &self,
        p: &Point3<f64>,
        max_distance: Option<f64>,
        scratch: &mut ClosestScratch,
    ) -> Result<Option<Closest>> {
        let r2 = squared_limit(max_distance)?;
        check_finite(std::slice::from_ref(p))?;
        Ok(self.nearest(p, r2, &mut scratch.stack))
    }

    /// Closest points of many queries, in parallel, in input order (`None` where `max_distance`
    /// is given and nothing is that close).
    ///
    /// ```
    /// use meridian_mesh_core::{shapes, spatial::MeshBvh, nalgebra::Point3};
    /// let tree = MeshBvh::new(&shapes::icosphere(2)?);
    /// let c = tree.closest_points(&[Point3::origin(), Point3::new(3.0, 0.0, 0.0)], None)?;
    /// let d = c[1].expect("no limit").distance_squared.sqrt();
    /// assert!(d >= 2.0 && d < 2.05);
    /// # Ok::<(), meridian_mesh_core::MeshError>(())
    /// ```
    ///
    /// # Errors
    /// As [`MeshBvh::closest_point`], naming the first bad query.
    pub fn closest_points(
        &self,
        points: &[Point3<f64>],
        max_distance: Option<f64>,
    ) -> Result<Vec<Option<Closest>>> {
        let r2 = squared_limit(max_distance)?;
        check_finite(points)?;
        Ok(points
            .par_iter()
            .map_init(|| Vec::with_capacity(64), |stack, p| self.nearest(p, r2, stack))
            .collect())
    }

    /// The nearest triangle with squared distance at most `max_d2`.
    pub(crate) fn nearest(
        &self,
        p: &Point3<f64>,
        max_d2: f64,
        stack: &mut Vec<(u32, f64)>,
    ) -> Option<Closest> {
        let nodes = self.bvh.nodes();
        let prims = self.bvh.primitives();
        let q = arr(p);
        let mut best: Option<Closest> = None;
        let mut best_d2 = max_d2;
        stack.clear();
        let d0 = nodes[0].bounds().distance_squared(&q);
        if d0 > best_d2 {
            return None;
        }
        stack.push((0, d0));
        while let Some((i, d)) = stack.pop() {
            if d > best_d2 {
                continue;
            }
            let node = &nodes[i as usize];
            if node.is_leaf() {
                for &f in &prims[node.leaf_range()] {
                    let t = closest_on_triangle(p, &self.mesh.triangle(f as usize));
                    let better = t.distance_squared < best_d2
                        || (t.distance_squared == best_d2 && best.is_none_or(|b| f < b.face));
                    if better {
                        best_d2 = t.distance_squared;
                        best = Some(Closest {
                            face: f,
                            point: t.point,
                            barycentric: t.barycentric,
                            distance_squared: t.distance_squared,
                            feature: t.feature,
                        });
                    }
                }
            } else {
                let (l, r) = (i as usize + 1, node.right_child(i as usize));
                let dl = nodes[l].bounds().distance_squared(&q);
                let dr = nodes[r].bounds().distance_squared(&q);
                // Push the farther child first so that the nearer one is searched first.
                let (near, dn, far, df) = if dl <= dr { (l, dl, r, dr) } else { (r, dr, l, dl) };
                if df <= best_d2 {
                    stack.push((far as u32, df));
                }
                if dn <= best_d2 {
                    stack.push((near as u32, dn));
                }
            }
        }
        best
    }
}

/// Checks a search radius or distance limit (`what` names it in the error): `>= 0`, not NaN.
pub(crate) fn check_radius(what: &'static str, r: f64) -> Result<()> {
    if r >= 0.0 {
        Ok(())
    } else {
        Err(MeshError::InvalidParameter { name: what, reason: format!("must be >= 0, got {r}") })
    }
}

/// The squared search bound of a `max_distance` argument: `∞` for `None`.
pub(crate) fn squared_limit(max_distance: Option<f64>) -> Result<f64> {
    match max_distance {
        None => Ok(f64::INFINITY),
        Some(d) => {
            check_radius("max_distance", d)?;
            Ok(d * d)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::TriMesh;
    use crate::shapes;
    use proptest::prelude::*;
    use rand::{Rng, SeedableRng};

    fn brute(mesh: &TriMesh, p: &Point3<f64>) -> (u32, f64) {
        let mut best = (0, f64::INFINITY);
        for f in 0..mesh.n_faces() {
            let d = closest_on_triangle(p, &mesh.triangle(f)).distance_squared;
            if d < best.1 {
                best = (f as u32, d);
            }
        }
        best
    }

    /// A random "triangle soup" mesh: many overlapping triangles of mixed size.
    fn soup(seed: u64, n: usize) -> TriMesh {
        let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
        let mut pos = Vec::new();
        let mut faces = Vec::new();
        for f in 0..n {
            let c = Point3::new(
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
            );
            let s = rng.random_range(0.01..0.3);
            for _ in 0..3 {
                pos.push(
                    c + nalgebra::Vector3::new(
                        rng.random_range(-s..s),
                        rng.random_range(-s..s),
                        rng.random_range(-s..s),
                    ),
                );
            }
            let b = 3 * f as u32;
            faces.push([b, b + 1, b + 2]);
        }
        TriMesh::new(pos, faces).unwrap_or_else(|e| panic!("{e}"))
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(24))]
        #[test]
        fn matches_brute_force(seed in 0u64..1000, qs in proptest::collection::vec(-2.0f64..2.0, 30)) {
            let mesh = soup(seed, 300);
            let tree = MeshBvh::new(&mesh);
            let queries: Vec<_> = qs.chunks(3).map(|c| Point3::new(c[0], c[1], c[2])).collect();
            let got = tree.closest_points(&queries, None).unwrap_or_else(|e| panic!("{e}"));
            for (q, c) in queries.iter().zip(&got) {
                let c = c.unwrap_or_else(|| panic!("no limit, always an answer"));
                let (_, d) = brute(&mesh, q);
                prop_assert_eq!(c.distance_squared, d);
                prop_assert!((c.point - q).norm_squared() - d <= 1e-12);
            }
        }
    }

    #[test]
    fn within_radius() -> Result<()> {
        let tree = MeshBvh::new(&shapes::icosphere(3)?);
        let far = Point3::new(0.0, 0.0, 3.0);
        assert!(tree.closest_point(&far, Some(1.5))?.is_none());
        let hit = tree.closest_point(&far, Some(2.5))?.ok_or(MeshError::EmptyPointSet)?;
        assert!((hit.distance_squared.sqrt() - 2.0).abs() < 1e-2);
        assert_eq!(tree.closest_point(&far, None)?, Some(hit));
        assert!(tree.closest_point(&far, Some(-1.0)).is_err());
        let all = tree.closest_points(&[far, Point3::new(0.0, 0.0, 1.2)], Some(0.5))?;
        assert!(all[0].is_none() && all[1].is_some());
        let mut scratch = ClosestScratch::new();
        for (q, expect) in [far, Point3::new(0.0, 0.0, 1.2)].iter().zip(&all) {
            assert_eq!(tree.closest_point_with(q, Some(0.5), &mut scratch)?, *expect);
        }
        assert!(tree.closest_point_with(&far, Some(f64::NAN), &mut scratch).is_err());
        assert!(tree.closest_points(&[far], Some(f64::NAN)).is_err());
        Ok(())
    }

    #[test]
    fn nan_query_is_an_error() -> Result<()> {
        let tree = MeshBvh::new(&shapes::icosphere(1)?);
        let bad = [Point3::origin(), Point3::new(f64::NAN, 0.0, 0.0)];
        let got = tree.closest_points(&bad, None);
        assert!(matches!(got, Err(MeshError::NonFiniteQuery { index: 1 })));
        Ok(())
    }

    #[test]
    fn degenerate_neighbours_do_not_break_answers() -> Result<()> {
        // A sphere plus collapsed triangles glued to its vertices (zero area, collinear and
        // coincident corners): the answers must equal those on the clean sphere.
        let clean = shapes::icosphere(3)?;
        let mut pos = clean.positions().to_vec();
        let mut faces = clean.faces().to_vec();
        for (k, f) in clean.faces().iter().enumerate().step_by(7) {
            let (a, b) = (pos[f[0] as usize], pos[f[1] as usize]);
            let n = pos.len() as u32;
            pos.push(nalgebra::center(&a, &b)); // collinear with a and b
            pos.push(a); // coincident with a
            faces.push([f[0], f[1], n]);
            faces.push([f[0], n + 1, if k % 2 == 0 { f[1] } else { n }]);
        }
        let dirty = TriMesh::new(pos, faces)?;
        let (tc, td) = (MeshBvh::new(&clean), MeshBvh::new(&dirty));
        let mut rng = rand_pcg::Pcg64::seed_from_u64(7);
        for _ in 0..500 {
            let q = Point3::new(
                rng.random_range(-1.5..1.5),
                rng.random_range(-1.5..1.5),
                rng.random_range(-1.5..1.5),
            );
            let none = || MeshError::EmptyPointSet;
            let a = tc.closest_point(&q, None)?.ok_or_else(none)?;
            let b = td.closest_point(&q, None)?.ok_or_else(none)?;
            assert!(b.distance_squared.is_finite() && b.barycentric.iter().all(|x| x.is_finite()));
            assert!((a.distance_squared - b.distance_squared).abs() <= 1e-12);
        }
        Ok(())
    }
}
