//! Normals of a point cloud by principal component analysis of each point's neighbourhood,
//! signed by a simple global rule.
//!
//! The normal of a point is the eigenvector of the smallest eigenvalue of the covariance of its
//! neighbours (the point itself included; Hoppe et al. 1992, what Open3D's `estimate_normals`
//! and PCL's `NormalEstimation` compute). The neighbourhood is the `k` nearest points, the points
//! within a radius, or the `k` nearest within a radius (Open3D's "hybrid" search), found on the
//! cloud's [`KdTree`]. Its sign is then chosen by one of three rules ([`NormalOrientation`]):
//! away from the cloud's centroid (right for closed, roughly star-shaped objects), towards a
//! viewpoint (what a scanner sees) or along a direction (Open3D's
//! `orient_normals_to_align_with_direction`). A sign that is consistent across a complicated
//! surface needs propagation over a neighbour graph (minimum spanning tree orientation), which
//! belongs to the reconstruction crate.
//!
//! Parallel over points with rayon; each normal depends on its neighbourhood alone, which the
//! tree returns in a fixed order (nearest first, ties by lower index), so the result is the same
//! bits for any thread count.

use nalgebra::{Matrix3, Point3, SymmetricEigen, Vector3};
use rayon::prelude::*;

use super::cloud::PointCloud;
use crate::error::{MeshError, Result};
use crate::geometry::points_centroid;
use crate::spatial::{KdTree, Neighbour};

/// Which neighbours of a point enter its covariance (the point itself always does).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Neighbourhood {
    /// The `k` nearest points (`k ≥ 3`; fewer when the cloud is smaller).
    Nearest(usize),
    /// Every point within this distance (inclusive; finite and positive).
    Radius(f64),
    /// The `k` nearest points that are within `radius` (Open3D's hybrid search): the radius
    /// keeps neighbourhoods local where the cloud is sparse, `k` bounds the work where it is
    /// dense.
    NearestWithin {
        /// At most this many points (`k ≥ 3`).
        k: usize,
        /// Within this distance (inclusive; finite and positive).
        radius: f64,
    },
}

/// How estimated normals are signed: `n` is flipped when `n · d < 0` for the rule's `d`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum NormalOrientation {
    /// Away from the centroid of the cloud: `d = p − c`.
    #[default]
    AwayFromCentroid,
    /// Towards a viewpoint such as the scanner position: `d = v − p`.
    TowardsViewpoint(Point3<f64>),
    /// Along a fixed direction (e.g. `+z` for terrain seen from above): `d` is the direction.
    AlongDirection(Vector3<f64>),
}

/// Settings of [`estimate_normals`]. `Default`: the 12 nearest points, away from the centroid
/// (the neighbourhood registration has always used).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NormalParams {
    /// Which neighbours enter the covariance.
    pub neighbourhood: Neighbourhood,
    /// How the sign is chosen.
    pub orientation: NormalOrientation,
}

impl Default for NormalParams {
    fn default() -> Self {
        Self {
            neighbourhood: Neighbourhood::Nearest(12),
            orientation: NormalOrientation::AwayFromCentroid,
        }
    }
}

impl NormalParams {
    /// Checks the ranges.
    ///
    /// # Errors
    /// [`MeshError::InvalidArgument`] for `k < 3` or a radius that is not finite and positive,
    /// or a zero or non-finite orientation direction or viewpoint.
    pub fn validate(&self) -> Result<()> {
        let bad = |m: String| Err(MeshError::InvalidArgument(m));
        let (k, radius) = match self.neighbourhood {
            Neighbourhood::Nearest(k) => (Some(k), None),
            Neighbourhood::Radius(r) => (None, Some(r)),
            Neighbourhood::NearestWithin { k, radius } => (Some(k), Some(radius)),
        };
        if let Some(k) = k.filter(|&k| k < 3) {
            return bad(format!(
                "normal estimation needs at least 3 neighbours (a plane), got k = {k}"
            ));
        }
        if let Some(r) = radius.filter(|r| !(r.is_finite() && *r > 0.0)) {
            return bad(format!("the neighbourhood radius must be finite and positive, got {r}"));
        }
        match self.orientation {
            NormalOrientation::AwayFromCentroid => Ok(()),
            NormalOrientation::TowardsViewpoint(v) if v.iter().all(|c| c.is_finite()) => Ok(()),
            NormalOrientation::AlongDirection(d)
                if d.iter().all(|c| c.is_finite()) && d.norm_squared() > 0.0 =>
            {
                Ok(())
            }
            o => bad(format!("the orientation {o:?} needs a finite (non-zero) vector")),
        }
    }
}

/// Unit normals of every point of `cloud` (ignoring any normals it has), in point order.
///
/// Uses the cloud's cached kd-tree. For a cloud with normals in one step, see
/// [`PointCloud::with_estimated_normals`].
///
/// ```
/// use meridian_mesh_core::nalgebra::{Point3, Vector3};
/// use meridian_mesh_core::point_cloud::{Neighbourhood, NormalOrientation, NormalParams, PointCloud, estimate_normals};
/// // A jittered plane z = 0, seen from above.
/// let p: Vec<_> = (0..400)
///     .map(|i| Point3::new((i % 20) as f64 + 0.1 * ((i * 7) % 5) as f64, (i / 20) as f64, 0.0))
///     .collect();
/// let params = NormalParams {
///     neighbourhood: Neighbourhood::NearestWithin { k: 16, radius: 3.0 },
///     orientation: NormalOrientation::TowardsViewpoint(Point3::new(10.0, 10.0, 5.0)),
/// };
/// let n = estimate_normals(&PointCloud::new(p)?, &params)?;
/// assert!(n.iter().all(|n| (n - Vector3::z()).norm() < 1e-12));
/// # Ok::<(), meridian_mesh_core::MeshError>(())
/// ```
///
/// # Errors
/// [`MeshError::InvalidArgument`] from [`NormalParams::validate`];
/// [`MeshError::DegenerateNeighbourhood`] naming the first point whose neighbourhood has fewer
/// than three points or only coincident ones (a radius too small for the sampling, or duplicate
/// points). Collinear neighbourhoods are not detected: their normal is one of the directions
/// perpendicular to the line.
pub fn estimate_normals(cloud: &PointCloud, params: &NormalParams) -> Result<Vec<Vector3<f64>>> {
    let normals = estimate_normals_with_tree(cloud.positions(), cloud.kd_tree()?, params)?;
    match normals.iter().position(|n| *n == Vector3::zeros()) {
        None => Ok(normals),
        Some(index) => {
            let mut nbrs = Vec::new();
            neighbours(
                cloud.kd_tree()?,
                &cloud.positions()[index],
                params.neighbourhood,
                &mut nbrs,
            );
            Err(MeshError::DegenerateNeighbourhood { index, neighbours: nbrs.len() })
        }
    }
}

/// [`estimate_normals`] over a caller's kd-tree built on `points` (the same points, in the same
/// order), for callers that already hold one; a point whose neighbourhood does not define a
/// plane gets a **zero** normal instead of an error (registration uses that to leave the point
/// out of its point-to-plane sums).
///
/// # Errors
/// [`MeshError::InvalidArgument`] from [`NormalParams::validate`];
/// [`MeshError::LengthMismatch`] when the tree does not hold `points.len()` points.
pub fn estimate_normals_with_tree(
    points: &[Point3<f64>],
    tree: &KdTree,
    params: &NormalParams,
) -> Result<Vec<Vector3<f64>>> {
    params.validate()?;
    if tree.len() != points.len() {
        return Err(MeshError::LengthMismatch {
            what: "kd-tree points",
            expected: points.len(),
            got: tree.len(),
        });
    }
    let centroid = points_centroid(points);
    Ok(points
        .par_iter()
        .map_init(Vec::new, |nbrs, p| {
            neighbours(tree, p, params.neighbourhood, nbrs);
            let Some(n) = pca_normal(points, nbrs) else {
                return Vector3::zeros();
            };
            let d = match params.orientation {
                NormalOrientation::AwayFromCentroid => p - centroid,
                NormalOrientation::TowardsViewpoint(v) => v - p,
                NormalOrientation::AlongDirection(d) => d,
            };
            if n.dot(&d) < 0.0 { -n } else { n }
        })
        .collect())
}

/// The neighbourhood of `p` into `out` (cleared first), nearest first. The radius query is the
/// only one that allocates (its result size is not known in advance).
fn neighbours(tree: &KdTree, p: &Point3<f64>, hood: Neighbourhood, out: &mut Vec<Neighbour>) {
    // The tree's queries fail only for non-finite queries, and `p` is a finite point of the set.
    match hood {
        Neighbourhood::Nearest(k) => {
            if tree.k_nearest_with(p, k, out).is_err() {
                out.clear();
            }
        }
        Neighbourhood::Radius(r) => *out = tree.in_radius(p, r).unwrap_or_default(),
        Neighbourhood::NearestWithin { k, radius } => {
            if tree.k_nearest_with(p, k, out).is_err() {
                out.clear();
            }
            let r2 = radius * radius;
            out.retain(|n| n.distance_squared <= r2);
        }
    }
}

/// The unit eigenvector of the smallest eigenvalue of the neighbours' covariance, or `None`
/// when there are fewer than three neighbours or they all coincide.
fn pca_normal(points: &[Point3<f64>], nbrs: &[Neighbour]) -> Option<Vector3<f64>> {
    if nbrs.len() < 3 {
        return None;
    }
    let at = |n: &Neighbour| points[n.index as usize].coords;
    let mean = nbrs.iter().fold(Vector3::zeros(), |a, n| a + at(n)) / nbrs.len() as f64;
    let mut cov = Matrix3::zeros();
    for n in nbrs {
        let d = at(n) - mean;
        cov += d * d.transpose();
    }
    // Zero for coincident points; not finite when huge coordinates overflow the products (the
    // eigensolver is not handed such a matrix).
    let trace = cov.trace();
    if trace == 0.0 || !trace.is_finite() {
        return None;
    }
    let eig = SymmetricEigen::new(cov);
    // The eigenvectors are unit already (and were used as they are when this lived in
    // registration, whose results stay the same bits).
    let n: Vector3<f64> = eig.eigenvectors.column(eig.eigenvalues.imin()).into_owned();
    n.iter().all(|c| c.is_finite()).then_some(n)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sphere_cloud() -> PointCloud {
        PointCloud::new(crate::shapes::icosphere(3).unwrap().positions().to_vec()).unwrap()
    }

    /// Largest angle (radians) between estimated and true normals.
    fn worst_angle(n: &[Vector3<f64>], truth: impl Fn(usize) -> Vector3<f64>) -> f64 {
        n.iter().enumerate().map(|(i, n)| n.angle(&truth(i))).fold(0.0, f64::max)
    }

    #[test]
    fn symmetric_neighbourhoods_give_the_exact_normal() {
        // The icosahedron: every vertex and its five neighbours are 5-fold symmetric about the
        // radius, so the covariance is isotropic in the tangent plane and PCA gives the radial
        // direction exactly (to rounding).
        let ico =
            PointCloud::new(crate::shapes::icosphere(0).unwrap().positions().to_vec()).unwrap();
        for hood in [Neighbourhood::Nearest(6), Neighbourhood::NearestWithin { k: 6, radius: 1.2 }]
        {
            let params = NormalParams { neighbourhood: hood, ..Default::default() };
            let n = estimate_normals(&ico, &params).unwrap();
            let worst = worst_angle(&n, |i| ico.positions()[i].coords.normalize());
            assert!(worst < 1e-12, "{hood:?}: {worst}");
        }
    }

    #[test]
    fn sphere_normals_are_radial_for_every_neighbourhood() {
        let c = sphere_cloud();
        // Icosphere(3): 642 points, spacing ≈ 0.1 on the unit sphere. Its neighbourhoods are not
        // symmetric (valence 5 and 6, ties broken by index), which tilts the plane fit by a
        // fraction of the neighbourhood's angular radius (≈ 0.2 rad).
        for hood in [
            Neighbourhood::Nearest(12),
            Neighbourhood::Radius(0.25),
            Neighbourhood::NearestWithin { k: 30, radius: 0.2 },
        ] {
            let params = NormalParams { neighbourhood: hood, ..Default::default() };
            let n = estimate_normals(&c, &params).unwrap();
            let err: Vec<f64> =
                n.iter().zip(c.positions()).map(|(n, p)| n.angle(&p.coords)).collect();
            let worst = err.iter().copied().fold(0.0, f64::max);
            let mean = err.iter().sum::<f64>() / err.len() as f64;
            eprintln!("{hood:?}: mean {:.4}°, worst {:.4}°", mean.to_degrees(), worst.to_degrees());
            assert!(worst < 0.2 / 4.0 && mean < 0.2 / 8.0, "{hood:?}: {mean} {worst}");
        }
        let inward = NormalParams {
            orientation: NormalOrientation::TowardsViewpoint(Point3::origin()),
            ..Default::default()
        };
        let n = estimate_normals(&c, &inward).unwrap();
        assert!(n.iter().zip(c.positions()).all(|(n, p)| n.dot(&p.coords) < 0.0));
    }

    #[test]
    fn plane_normals_are_exact() {
        // A tilted, irregularly sampled plane: PCA recovers its normal to the accuracy of
        // nalgebra's symmetric eigensolver, which resolves the eigenvector to about √ε (2e-8 rad
        // measured here) rather than ε.
        let normal = Vector3::new(1.0, -2.0, 3.0).normalize();
        let u = Vector3::new(2.0, 1.0, 0.0).normalize();
        let v = normal.cross(&u);
        let p: Vec<_> = (0..900)
            .map(|i| {
                let (a, b) = ((i % 30) as f64 + 0.37 * ((i * 13) % 7) as f64, (i / 30) as f64);
                Point3::from(u * a + v * b + Vector3::new(0.5, 0.25, -1.0))
            })
            .collect();
        let c = PointCloud::new(p).unwrap();
        let params = NormalParams {
            neighbourhood: Neighbourhood::Nearest(10),
            orientation: NormalOrientation::AlongDirection(normal),
        };
        let n = estimate_normals(&c, &params).unwrap();
        assert!(worst_angle(&n, |_| normal) < 1e-7, "{}", worst_angle(&n, |_| normal));
        let flipped =
            NormalParams { orientation: NormalOrientation::AlongDirection(-normal), ..params };
        assert!(worst_angle(&estimate_normals(&c, &flipped).unwrap(), |_| -normal) < 1e-7);
    }

    #[test]
    fn same_bits_on_one_and_two_threads() {
        let c = sphere_cloud();
        let run = |threads| {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            pool.install(|| {
                let params = NormalParams {
                    neighbourhood: Neighbourhood::Radius(0.3),
                    ..Default::default()
                };
                estimate_normals(&c, &params).unwrap()
            })
        };
        let (one, two) = (run(1), run(2));
        let bits = |v: &[Vector3<f64>]| {
            v.iter().flat_map(|n| n.iter().map(|x| x.to_bits())).collect::<Vec<_>>()
        };
        assert_eq!(bits(&one), bits(&two));
    }

    #[test]
    fn degenerate_neighbourhoods_and_bad_params_are_typed_errors() {
        let c = sphere_cloud();
        let tiny =
            NormalParams { neighbourhood: Neighbourhood::Radius(1e-6), ..Default::default() };
        assert!(matches!(
            estimate_normals(&c, &tiny),
            Err(MeshError::DegenerateNeighbourhood { index: 0, neighbours: 1 })
        ));
        // The lower-level call gives zeros instead.
        let z = estimate_normals_with_tree(c.positions(), c.kd_tree().unwrap(), &tiny).unwrap();
        assert!(z.iter().all(|n| *n == Vector3::zeros()));
        let dup = PointCloud::new(vec![Point3::new(1.0, 2.0, 3.0); 5]).unwrap();
        assert!(matches!(
            estimate_normals(&dup, &NormalParams::default()),
            Err(MeshError::DegenerateNeighbourhood { index: 0, neighbours: 5 })
        ));
        for hood in [
            Neighbourhood::Nearest(2),
            Neighbourhood::Radius(0.0),
            Neighbourhood::Radius(f64::NAN),
            Neighbourhood::NearestWithin { k: 8, radius: -1.0 },
        ] {
            let p = NormalParams { neighbourhood: hood, ..Default::default() };
            assert!(matches!(estimate_normals(&c, &p), Err(MeshError::InvalidArgument(_))));
        }
        let p = NormalParams {
            orientation: NormalOrientation::AlongDirection(Vector3::zeros()),
            ..Default::default()
        };
        assert!(matches!(estimate_normals(&c, &p), Err(MeshError::InvalidArgument(_))));
        let other = KdTree::new(&c.positions()[..10]).unwrap();
        assert!(matches!(
            estimate_normals_with_tree(c.positions(), &other, &NormalParams::default()),
            Err(MeshError::LengthMismatch { .. })
        ));
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig { cases: 32, ..Default::default() })]

        /// Any plane, any in-plane sampling that is not degenerate: the normal of every point is
        /// the plane's, signed by the orientation rule.
        #[test]
        fn random_planes_give_their_normal(
            dir in (-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0),
            offset in (-100.0f64..100.0, -100.0f64..100.0, -100.0f64..100.0),
            scale in 0.01f64..100.0,
            seed in 0u64..1000,
        ) {
            let normal = Vector3::new(dir.0, dir.1, dir.2);
            proptest::prop_assume!(normal.norm() > 0.1);
            let normal = normal.normalize();
            let u = normal.cross(&if normal.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() }).normalize();
            let v = normal.cross(&u);
            let o = Vector3::new(offset.0, offset.1, offset.2);
            // A jittered 12 × 12 grid (jitter below half the spacing keeps it non-degenerate).
            let jitter = |i: u64| (((i + seed) * 2_654_435_761) % 1000) as f64 / 1000.0 * 0.4;
            let p: Vec<_> = (0..144u64)
                .map(|i| {
                    let (a, b) = ((i % 12) as f64 + jitter(i), (i / 12) as f64 + jitter(i + 7));
                    Point3::from(o + (u * a + v * b) * scale)
                })
                .collect();
            let c = PointCloud::new(p).unwrap();
            let params = NormalParams {
                neighbourhood: Neighbourhood::Nearest(8),
                orientation: NormalOrientation::AlongDirection(normal),
            };
            let n = estimate_normals(&c, &params).unwrap();
            proptest::prop_assert!(worst_angle(&n, |_| normal) < 1e-6);
        }
    }
}
