//! Triangle shape statistics and the enclosed volume.

use meridian_mesh_core::TriMesh;
use rayon::prelude::*;

use crate::geom::{angle, next, prev};
use crate::topology::ordered_sum;

/// Shape statistics over the triangles of a mesh. Angles in degrees.
///
/// The aspect ratio of a triangle is its radius ratio `R / (2r)` (circumradius over twice the
/// inradius): 1 for an equilateral triangle, growing without bound as it flattens. Zero-area
/// triangles have no finite ratio; they are counted in `degenerate` and left out of the aspect
/// statistics (their angles, 0° and 180° or undefined, still count).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TriangleQuality {
    /// Mean over all corners of `|θ − 60°|`.
    pub mean_angle_deviation: f64,
    /// Smallest corner angle.
    pub min_angle: f64,
    /// Largest corner angle.
    pub max_angle: f64,
    /// Mean radius ratio over non-degenerate triangles.
    pub mean_aspect_ratio: f64,
    /// Largest radius ratio over non-degenerate triangles (1 if all are degenerate).
    pub max_aspect_ratio: f64,
    /// Number of zero-area triangles.
    pub degenerate: usize,
}

/// Triangle quality of `mesh`.
///
/// ```
/// let s = meridian_mesh_core::shapes::icosphere(3)?;
/// let q = meridian_fairing::quality::triangle_quality(&s);
/// assert!(q.mean_angle_deviation < 5.0 && q.min_angle > 50.0 && q.degenerate == 0);
/// # Ok::<(), meridian_mesh_core::MeshError>(())
/// ```
pub fn triangle_quality(mesh: &TriMesh) -> TriangleQuality {
    struct Face {
        dev: f64,
        min: f64,
        max: f64,
        aspect: Option<f64>,
    }
    let per: Vec<Face> = (0..mesh.n_faces())
        .into_par_iter()
        .map(|f| {
            let p = mesh.triangle(f).map(|q| q.coords);
            let th = [0, 1, 2].map(|k| angle(&p[k], &p[next(k)], &p[prev(k)]).to_degrees());
            let l = [0, 1, 2].map(|k| (p[next(k)] - p[prev(k)]).norm());
            let a2 = (p[1] - p[0]).cross(&(p[2] - p[0])).norm_squared() / 4.0;
            // R/(2r) = abc(a+b+c) / (16 A²).
            let aspect = (a2 > 0.0)
                .then(|| l[0] * l[1] * l[2] * (l[0] + l[1] + l[2]) / (16.0 * a2))
                .filter(|r| r.is_finite());
            Face {
                dev: th.iter().map(|t| (t - 60.0).abs()).sum(),
                min: th.iter().copied().fold(f64::INFINITY, f64::min),
                max: th.iter().copied().fold(0.0, f64::max),
                aspect,
            }
        })
        .collect();
    let n = per.len() as f64;
    let good: Vec<f64> = per.iter().filter_map(|f| f.aspect).collect();
    TriangleQuality {
        mean_angle_deviation: ordered_sum(&per, |f| f.dev) / (3.0 * n),
        min_angle: per.iter().map(|f| f.min).fold(f64::INFINITY, f64::min),
        max_angle: per.iter().map(|f| f.max).fold(0.0, f64::max),
        mean_aspect_ratio: if good.is_empty() {
            1.0
        } else {
            ordered_sum(&good, |a| *a) / good.len() as f64
        },
        max_aspect_ratio: good.iter().copied().fold(1.0, f64::max),
        degenerate: per.len() - good.len(),
    }
}

/// Signed enclosed volume `Σ a · (b × c) / 6` (positive for a closed mesh with outward, CCW
/// faces; for an open mesh it depends on the origin).
///
/// ```
/// let s = meridian_mesh_core::shapes::icosphere(4)?;
/// let v = meridian_fairing::quality::volume(&s);
/// assert!((v - 4.0 / 3.0 * std::f64::consts::PI).abs() < 0.02);
/// # Ok::<(), meridian_mesh_core::MeshError>(())
/// ```
pub fn volume(mesh: &TriMesh) -> f64 {
    let p = mesh.positions();
    ordered_sum(mesh.faces(), |t| {
        let [a, b, c] = t.map(|v| p[v as usize].coords);
        a.dot(&b.cross(&c)) / 6.0
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use meridian_mesh_core::nalgebra::Point3;

    #[test]
    fn closed_forms() {
        let right = TriMesh::new(
            vec![
                Point3::new(0.0, 0.0, 0.0),
                Point3::new(1.0, 0.0, 0.0),
                Point3::new(0.0, 1.0, 0.0),
            ],
            vec![[0, 1, 2]],
        )
        .unwrap();
        let q = triangle_quality(&right);
        // Angles 90, 45, 45: mean deviation (30 + 15 + 15) / 3 = 20.
        assert!((q.mean_angle_deviation - 20.0).abs() < 1e-12);
        assert!((q.min_angle - 45.0).abs() < 1e-12 && (q.max_angle - 90.0).abs() < 1e-12);
        // Legs 1, 1, hypotenuse √2: R = √2/2, r = (2 − √2)/2, R/(2r) = 1/(2 − √2)·(√2/2)... = 1.2071.
        let expect = (2f64.sqrt() / 2.0) / (2.0 - 2f64.sqrt());
        assert!((q.mean_aspect_ratio - expect).abs() < 1e-12, "{}", q.mean_aspect_ratio);
        let flat = TriMesh::new(
            vec![
                Point3::new(0.0, 0.0, 0.0),
                Point3::new(1.0, 0.0, 0.0),
                Point3::new(2.0, 0.0, 0.0),
            ],
            vec![[0, 1, 2]],
        )
        .unwrap();
        let q = triangle_quality(&flat);
        assert_eq!(q.degenerate, 1);
        assert!(q.mean_aspect_ratio.is_finite() && q.mean_angle_deviation.is_finite());
    }

    #[test]
    fn volume_of_a_torus() {
        let t = meridian_mesh_core::shapes::torus(1.0, 0.25, 128, 64).unwrap();
        let exact = 2.0 * std::f64::consts::PI.powi(2) * 1.0 * 0.25f64.powi(2);
        assert!((volume(&t) - exact).abs() < 0.01 * exact);
    }
}
