//! Distances between a mesh and a reference surface.

use meridian_mesh_core::TriMesh;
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
    let d_ab: Vec<f64> = MeshBvh::new(reference)
        .closest_points(&to_points(mesh), None)?
        .iter()
        .flatten() // no limit: every query has a closest point
        .map(|c| c.distance_squared.sqrt())
        .collect();
    let back = MeshBvh::new(mesh)
        .closest_points(&to_points(reference), None)?
        .iter()
        .flatten()
        .map(|c| c.distance_squared.sqrt())
        .fold(0.0, f64::max);
    Ok(summarise(&d_ab, back))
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
