//! Normals of a point cloud by PCA of its `k` nearest neighbours, oriented consistently.
//!
//! The normal of a point is the eigenvector of the smallest eigenvalue of the covariance of its
//! `k` nearest neighbours (itself included; Hoppe et al. 1992). Its sign is then chosen by one of
//! two rules ([`Orientation`]): towards a viewpoint (what a scanner sees: `(v − p)·n ≥ 0`), or
//! away from the cloud's centroid (`(p − c)·n ≥ 0`, right for closed, roughly star-shaped
//! objects). Point-to-plane ICP does not depend on the sign (its residual `(x − q)·n` is
//! squared or passed through an even kernel); the sign matters only to users of the normals.

use meridian_mesh_core::nalgebra::{Matrix3, Point3, SymmetricEigen, Vector3};
use meridian_mesh_core::spatial::KdTree;
use rayon::prelude::*;

use crate::error::Result;

/// How estimated normals are signed.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Orientation {
    /// Away from the centroid of the cloud.
    #[default]
    AwayFromCentroid,
    /// Towards this viewpoint (the scanner position).
    TowardsViewpoint(Point3<f64>),
}

/// Unit normals of `points` from their `k` nearest neighbours (`k` is clamped to `3..=len`).
/// Points whose neighbourhood is degenerate (all coincident) get a zero normal, which removes
/// them from point-to-plane sums instead of giving them an arbitrary direction.
///
/// # Errors
/// Those of [`KdTree::new`].
pub fn estimate_normals(
    points: &[Point3<f64>],
    tree: &KdTree,
    k: usize,
    orientation: Orientation,
) -> Result<Vec<Vector3<f64>>> {
    let k = k.clamp(3, points.len().max(3));
    let centroid = Point3::from(
        points.iter().fold(Vector3::zeros(), |a, p| a + p.coords) / points.len() as f64,
    );
    let nn = tree.k_nearest_lists(points, k)?;
    Ok(points
        .par_iter()
        .zip(nn.par_iter())
        .map(|(p, nbrs)| {
            let mean =
                nbrs.iter().fold(Vector3::zeros(), |a, n| a + points[n.index as usize].coords)
                    / nbrs.len() as f64;
            let mut cov = Matrix3::zeros();
            for nb in nbrs {
                let d = points[nb.index as usize].coords - mean;
                cov += d * d.transpose();
            }
            if !crate::check::positive(cov.trace()) {
                return Vector3::zeros();
            }
            let eig = SymmetricEigen::new(cov);
            let n: Vector3<f64> = eig.eigenvectors.column(eig.eigenvalues.imin()).into_owned();
            let towards = match orientation {
                Orientation::AwayFromCentroid => p - centroid,
                Orientation::TowardsViewpoint(v) => v - p,
            };
            if n.dot(&towards) < 0.0 { -n } else { n }
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sphere_normals_are_radial_and_outward() -> Result<()> {
        let mesh = meridian_mesh_core::shapes::icosphere(3)?;
        let pts = mesh.positions().to_vec();
        let tree = KdTree::new(&pts)?;
        let n = estimate_normals(&pts, &tree, 10, Orientation::AwayFromCentroid)?;
        for (p, n) in pts.iter().zip(&n) {
            assert!(n.dot(&p.coords.normalize()) > 0.99);
        }
        let inward =
            estimate_normals(&pts, &tree, 10, Orientation::TowardsViewpoint(Point3::origin()))?;
        assert!(inward.iter().zip(&pts).all(|(n, p)| n.dot(&p.coords) < 0.0));
        Ok(())
    }
}
