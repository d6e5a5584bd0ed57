//! Distances between a mesh and a reference surface.

use meridian_mesh_core::TriMesh;
use meridian_mesh_core::memory::{MemoryNeed, count};
use meridian_mesh_core::spatial::MeshBvh;
use nalgebra::{Point3, Vector3};
use rayon::prelude::*;

use super::grid::PointGrid;
use crate::error::Result;
use crate::topology::ordered_sum;

/// Distance statistics of a mesh against a reference.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Distances {
    /// Root mean square, over the mesh's vertices, of the distance to the reference.
    pub rms: f64,
    /// Mean of the same distances.
    pub mean: f64,
    /// Largest of the same distances (the one-sided Hausdorff distance).
    pub max: f64,
    /// Symmetric Hausdorff distance: the larger of the two one-sided maxima.
    pub hausdorff: f64,
}

/// Distances from the vertices of `mesh` to the nearest vertex of `reference` (and back, for the
/// symmetric Hausdorff distance). Only referenced vertices count.
///
/// Vertex-to-vertex distances overestimate point-to-surface ones by up to about half an edge
/// length of the reference; they are exact for the question "how far did the vertices go from the
/// reference samples".
///
/// ```
/// let s = meridian_mesh_core::shapes::icosphere(2)?;
/// let d = meridian_fairing::quality::vertex_distances(&s, &s)?;
/// assert_eq!((d.rms, d.hausdorff), (0.0, 0.0));
/// # Ok::<(), meridian_fairing::FairingError>(())
/// ```
///
/// # Errors
/// None today; the signature matches the point-to-surface variant.
pub fn vertex_distances(mesh: &TriMesh, reference: &TriMesh) -> Result<Distances> {
    let a = referenced(mesh);
    let b = referenced(reference);
    let grid_b = PointGrid::new(&b);
    let grid_a = PointGrid::new(&a);
    let d_ab: Vec<f64> = a.par_iter().map(|p| grid_b.nearest_distance(p)).collect();
    let back = b.par_iter().map(|p| grid_a.nearest_distance(p)).reduce(|| 0.0, f64::max);
    Ok(summarise(&d_ab, back))
}

/// Point-to-surface distances: from every referenced vertex of `mesh` to the closest point of
/// the triangles of `reference` (through the spatial layer's BVH), and from the vertices of
/// `reference` to the surface of `mesh` for the symmetric Hausdorff distance (vertex-sampled in
/// both directions, so `hausdorff` is a lower bound that is tight for meshes of similar density).
///
/// ```
/// let s = meridian_mesh_core::shapes::icosphere(3)?;
/// let big = s.with_positions(s.positions().iter().map(|p| p * 1.1).collect())?;
/// let d = meridian_fairing::quality::surface_distances(&big, &s)?;
/// assert!((d.max - 0.1).abs() < 1e-12);
/// # Ok::<(), meridian_fairing::FairingError>(())
/// ```
///
/// # Errors
/// Those of the spatial queries (none for valid meshes).
pub fn surface_distances(mesh: &TriMesh, reference: &TriMesh) -> Result<Distances> {
    let to_points =
        |m: &TriMesh| -> Vec<Point3<f64>> { referenced(m).into_iter().map(Point3::from).collect() };
    let d_ab = distances_to(&MeshBvh::new(reference), &to_points(mesh))?;
    let back =
        distances_to(&MeshBvh::new(mesh), &to_points(reference))?.into_iter().fold(0.0, f64::max);
    Ok(summarise(&d_ab, back))
}

/// Area-weighted distances from the surface of one mesh to another (see
/// [`sampled_distances`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SampledDistances {
    /// Area-weighted mean distance over the surface: `∫ d dA / A` by the composite centroid
    /// rule.
    pub mean: f64,
    /// Area-weighted root mean square distance, by the same rule.
    pub rms: f64,
    /// Largest distance over the quadrature points and the referenced vertices.
    pub max: f64,
    /// Number of points sampled (quadrature points and vertices).
    pub samples: usize,
}

/// Distances from the surface of `mesh` to the surface of `reference` (the triangles behind
/// `reference`'s BVH): area-weighted means over `k²` points per face, the centroids of the
/// `k²` triangles of the face's regular `k`-subdivision, each standing for `area/k²`
/// (the composite centroid rule, as Metro samples a surface rather than its vertices), and the
/// largest distance over those points and the referenced vertices.
///
/// Vertex samples alone are biased: a decimation or remeshing that keeps its vertices on the
/// input (midpoints, projections) scores 0 there while its faces cut chords through the
/// surface. `k = 1` samples each face at its centroid; `k = 4` (16 points per face) is within
/// about 1% of the converged mean on typical meshes.
///
/// ```
/// use meridian_mesh_core::spatial::MeshBvh;
/// let s = meridian_mesh_core::shapes::icosphere(3)?;
/// let big = s.with_positions(s.positions().iter().map(|p| p * 1.1).collect())?;
/// let d = meridian_fairing::quality::sampled_distances(&big, &MeshBvh::new(&s), 2)?;
/// // Face points sit 0.1 times their facet's distance from the centre above the small sphere.
/// assert!((d.mean - 0.1).abs() < 2e-3 && d.samples == 4 * 1280 + 642);
/// # Ok::<(), meridian_fairing::FairingError>(())
/// ```
///
/// # Errors
/// Those of the spatial queries (none for valid meshes).
pub fn sampled_distances(
    mesh: &TriMesh,
    reference: &MeshBvh,
    k: usize,
) -> Result<SampledDistances> {
    let k = k.max(1);
    MemoryNeed::new(format!("{k}² surface samples per face"), "a smaller sampling density k")
        .array::<Point3<f64>>(count(&[mesh.n_faces(), k, k]))
        .array::<f64>(count(&[mesh.n_faces(), k, k]))
        .check()?;
    let lattice = centroid_lattice(k);
    let p = mesh.positions();
    let points: Vec<Point3<f64>> = mesh
        .faces()
        .iter()
        .flat_map(|&[a, b, c]| {
            let (a, b, c) = (p[a as usize], p[b as usize], p[c as usize]);
            lattice.iter().map(move |&[x, y]| {
                Point3::from(a.coords * x + b.coords * y + c.coords * (1.0 - x - y))
            })
        })
        .chain(referenced(mesh).into_iter().map(Point3::from))
        .collect();
    let d = distances_to(reference, &points)?;
    let per_face = lattice.len();
    // Weights area/k² per point, summed face by face in order (deterministic).
    let (mut total, mut sum, mut sum2) = (0.0, 0.0, 0.0);
    for (f, &[a, b, c]) in mesh.faces().iter().enumerate() {
        let area =
            0.5 * (p[b as usize] - p[a as usize]).cross(&(p[c as usize] - p[a as usize])).norm();
        let w = area / per_face as f64;
        for &x in &d[f * per_face..(f + 1) * per_face] {
            sum += w * x;
            sum2 += w * x * x;
        }
        total += area;
    }
    let (mean, rms) = if total > 0.0 { (sum / total, (sum2 / total).sqrt()) } else { (0.0, 0.0) };
    let max = d.iter().copied().fold(0.0, f64::max);
    Ok(SampledDistances { mean, rms, max, samples: d.len() })
}

/// The distance from each of `points` to the surface of `bvh`, one per point in order (no
/// distance limit, so every query has a closest point; a surface without faces would give
/// infinity).
fn distances_to(bvh: &MeshBvh, points: &[Point3<f64>]) -> Result<Vec<f64>> {
    Ok(bvh
        .closest_points(points, None)?
        .iter()
        .map(|c| c.as_ref().map_or(f64::INFINITY, |c| c.distance_squared.sqrt()))
        .collect())
}

/// Barycentric weights `[w_a, w_b]` (`w_c = 1 − w_a − w_b`) of the centroids of the `k²`
/// triangles of a face's regular `k`-subdivision: `k(k+1)/2` upward, `k(k−1)/2` downward.
fn centroid_lattice(k: usize) -> Vec<[f64; 2]> {
    let kf = k as f64;
    let mut out = Vec::with_capacity(k * k);
    for i in 0..k {
        for j in 0..k - i {
            out.push([(i as f64 + 1.0 / 3.0) / kf, (j as f64 + 1.0 / 3.0) / kf]);
            if i + j + 1 < k {
                out.push([(i as f64 + 2.0 / 3.0) / kf, (j as f64 + 2.0 / 3.0) / kf]);
            }
        }
    }
    out
}

/// Statistics of one-sided distances `d` and the maximum of the reverse direction.
pub(crate) fn summarise(d: &[f64], back_max: f64) -> Distances {
    let n = d.len().max(1) as f64;
    let max = d.iter().copied().fold(0.0, f64::max);
    Distances {
        rms: (ordered_sum(d, |x| x * x) / n).sqrt(),
        mean: ordered_sum(d, |x| *x) / n,
        max,
        hausdorff: max.max(back_max),
    }
}

fn referenced(mesh: &TriMesh) -> Vec<Vector3<f64>> {
    let mut used = vec![false; mesh.n_vertices()];
    for t in mesh.faces() {
        for &v in t {
            used[v as usize] = true;
        }
    }
    mesh.positions().iter().zip(&used).filter(|(_, u)| **u).map(|(p, _)| p.coords).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_scaled_sphere_is_at_the_radius_difference() {
        let s = meridian_mesh_core::shapes::icosphere(3).unwrap();
        let big = s.with_positions(s.positions().iter().map(|p| p * 1.1).collect()).unwrap();
        let d = vertex_distances(&big, &s).unwrap();
        assert!((d.rms - 0.1).abs() < 1e-12 && (d.max - 0.1).abs() < 1e-12);
        assert!((d.hausdorff - 0.1).abs() < 1e-12 && (d.mean - 0.1).abs() < 1e-12);
    }

    #[test]
    fn the_centroid_lattice_has_k_squared_points_inside_the_face_averaging_to_its_centroid() {
        for k in 1..6 {
            let l = centroid_lattice(k);
            assert_eq!(l.len(), k * k);
            assert!(l.iter().all(|&[a, b]| a > 0.0 && b > 0.0 && a + b < 1.0));
            let mean = l.iter().fold([0.0, 0.0], |m, &[a, b]| [m[0] + a, m[1] + b]);
            let n = l.len() as f64;
            assert!(
                (mean[0] / n - 1.0 / 3.0).abs() < 1e-12 && (mean[1] / n - 1.0 / 3.0).abs() < 1e-12
            );
        }
    }

    #[test]
    fn sampled_distances_integrate_a_linear_height_exactly() {
        // A unit square at height z = x over the plane z = 0: the distance x is linear on each
        // face, so the composite centroid rule integrates it exactly for any k (mean 1/2).
        let flat = meridian_mesh_core::shapes::grid(4, 4).unwrap();
        let tilted = flat
            .with_positions(flat.positions().iter().map(|p| Point3::new(p.x, p.y, p.x)).collect())
            .unwrap();
        let (x0, x1) = flat
            .positions()
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| (a.min(p.x), b.max(p.x)));
        let bvh = MeshBvh::new(&flat);
        for k in [1, 2, 4] {
            let d = sampled_distances(&tilted, &bvh, k).unwrap();
            // Height x over [x0, x1] weighted by the tilted area (uniform in x).
            let want = 0.5 * (x0 + x1);
            assert!((d.mean - want).abs() < 1e-12, "k {k}: {} vs {want}", d.mean);
            assert!((d.max - x1.max(-x0)).abs() < 1e-12);
        }
        // A density whose k² points per face do not fit is refused before allocating.
        let err = sampled_distances(&tilted, &bvh, 1 << 24).unwrap_err();
        assert!(err.to_string().contains("smaller sampling density"), "{err}");
    }

    #[test]
    fn surface_distances_are_below_vertex_distances() {
        // Vertices of a finer sphere lie between the coarse sphere's vertices: surface distances
        // see the flat triangles, vertex distances the far vertices.
        let coarse = meridian_mesh_core::shapes::icosphere(2).unwrap();
        let fine = meridian_mesh_core::shapes::icosphere(4).unwrap();
        let s = surface_distances(&fine, &coarse).unwrap();
        let v = vertex_distances(&fine, &coarse).unwrap();
        assert!(s.rms < 0.5 * v.rms && s.max > 0.0);
        // The fine vertices sit outside the coarse facets by at most the sagitta.
        assert!(s.max < 0.02);
    }
}
