//! Signed distance to a closed mesh with angle-weighted pseudo-normals.
//!
//! Bærentzen and Aanæs, "Signed distance computation using the angle weighted pseudonormal"
//! (IEEE TVCG 2005): the sign of `(q − c)·n` is right when `n` is the pseudo-normal of the feature
//! the closest point `c` lies on: the face normal inside a face, the sum of the two face normals
//! on an edge, the angle-weighted sum of the incident face normals at a vertex. This holds for
//! any closed, edge-manifold, consistently oriented mesh, including at sharp edges and corners
//! where the plain face normal gives the wrong sign.
//!
//! Sign convention as libigl's `signed_distance`: **negative inside**, positive outside, for
//! outward (counter-clockwise) faces. Zero-area faces contribute no normal.

use nalgebra::{Point3, Vector3};
use rayon::prelude::*;

use super::MeshBvh;
use super::closest::{Closest, check_finite};
use super::triangle::Feature;
use crate::error::{MeshError, Result};
use crate::mesh::TriMesh;

/// Signed-distance queries against a closed mesh: a [`MeshBvh`] plus pseudo-normals.
#[derive(Clone, Debug)]
pub struct SignedDistance {
    tree: MeshBvh,
    face_normals: Vec<Vector3<f64>>,
    edge_normals: Vec<Vector3<f64>>,
    vertex_normals: Vec<Vector3<f64>>,
}

/// One signed-distance answer.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Signed {
    /// Signed distance: negative inside.
    pub distance: f64,
    /// The closest point and its face.
    pub closest: Closest,
}

impl SignedDistance {
    /// Builds the BVH and the pseudo-normals.
    ///
    /// ```
    /// use meridian_mesh_core::{shapes, spatial::SignedDistance, nalgebra::Point3};
    /// let sd = SignedDistance::new(&shapes::icosphere(3)?)?;
    /// assert!(sd.signed_distance(&Point3::origin())?.distance < -0.9);
    /// assert!(sd.signed_distance(&Point3::new(0.0, 2.0, 0.0))?.distance > 0.9);
    /// # Ok::<(), meridian_mesh_core::MeshError>(())
    /// ```
    ///
    /// # Errors
    /// [`MeshError::NotClosed`] unless every edge has exactly two faces;
    /// [`MeshError::InconsistentOrientation`] naming the edges both of whose faces traverse them
    /// the same way (re-orient with [`crate::topology::reorient`] first).
    pub fn new(mesh: &TriMesh) -> Result<Self> {
        let edges = mesh.edges();
        let boundary_edges = (0..edges.len()).filter(|&e| edges.valence(e) < 2).count();
        let non_manifold_edges = (0..edges.len()).filter(|&e| edges.valence(e) > 2).count();
        if boundary_edges + non_manifold_edges > 0 {
            return Err(MeshError::NotClosed { boundary_edges, non_manifold_edges });
        }
        // The pseudo-normals' sign follows the faces: one flipped face flips the sign around
        // it, so a misoriented mesh is refused (naming its edges) rather than answered wrongly.
        mesh.halfedges()?;
        let face_normals = crate::geometry::face_normals(mesh);
        let edge_normals: Vec<Vector3<f64>> = (0..edges.len())
            .into_par_iter()
            .map(|e| edges.faces_of(e).iter().map(|&f| face_normals[f as usize]).sum())
            .collect();
        // Angle-weighted vertex normals, accumulated in face order (deterministic).
        let mut vertex_normals = vec![Vector3::zeros(); mesh.n_vertices()];
        for (f, n) in face_normals.iter().enumerate() {
            let t = mesh.triangle(f);
            for k in 0..3 {
                let u = t[(k + 1) % 3] - t[k];
                let v = t[(k + 2) % 3] - t[k];
                let angle = u.cross(&v).norm().atan2(u.dot(&v));
                vertex_normals[mesh.faces()[f][k] as usize] += n * angle;
            }
        }
        Ok(Self { tree: MeshBvh::new(mesh), face_normals, edge_normals, vertex_normals })
    }

    /// The underlying tree (for unsigned queries on the same mesh).
    pub fn tree(&self) -> &MeshBvh {
        &self.tree
    }

    /// Signed distance from `p` to the mesh.
    ///
    /// # Errors
    /// [`MeshError::NonFiniteQuery`].
    pub fn signed_distance(&self, p: &Point3<f64>) -> Result<Signed> {
        // Without a limit a finite query always has a closest point.
        let c = self.tree.closest_point(p, None)?.ok_or(MeshError::NonFiniteQuery { index: 0 })?;
        Ok(self.sign(p, c))
    }

    /// Signed distances of many queries, in parallel, in input order.
    ///
    /// # Errors
    /// [`MeshError::NonFiniteQuery`] naming the first bad query.
    pub fn signed_distances(&self, points: &[Point3<f64>]) -> Result<Vec<Signed>> {
        check_finite(points)?;
        let closest = self.tree.closest_points(points, None)?;
        points
            .par_iter()
            .zip(closest.par_iter())
            .enumerate()
            .map(|(index, (p, c))| {
                c.map(|c| self.sign(p, c)).ok_or(MeshError::NonFiniteQuery { index })
            })
            .collect()
    }

    /// The pseudo-normal of the feature `c` lies on.
    pub fn pseudo_normal(&self, c: &Closest) -> Vector3<f64> {
        let f = c.face as usize;
        match c.feature {
            Feature::Face => self.face_normals[f],
            Feature::Edge(k) => {
                let e = self.tree.mesh().edges().face_edges()[f][k as usize];
                self.edge_normals[e as usize]
            }
            Feature::Vertex(k) => {
                self.vertex_normals[self.tree.mesh().faces()[f][k as usize] as usize]
            }
        }
    }

    fn sign(&self, p: &Point3<f64>, c: Closest) -> Signed {
        let d = c.distance_squared.sqrt();
        let s = (p - c.point).dot(&self.pseudo_normal(&c));
        Signed { distance: if s < 0.0 { -d } else { d }, closest: c }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes;
    use rand::{Rng, SeedableRng};

    fn random_points(n: usize, r: f64, seed: u64) -> Vec<Point3<f64>> {
        let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
        (0..n)
            .map(|_| {
                Point3::new(
                    rng.random_range(-r..r),
                    rng.random_range(-r..r),
                    rng.random_range(-r..r),
                )
            })
            .collect()
    }

    #[test]
    fn sphere_sign_matches_analytic() -> Result<()> {
        let sd = SignedDistance::new(&shapes::icosphere(4)?)?;
        let pts = random_points(4000, 1.6, 1);
        let got = sd.signed_distances(&pts)?;
        // The polyhedron lies inside the unit sphere, within 1 − cos(edge angle) ≈ 1e-3 of it.
        for (p, s) in pts.iter().zip(&got) {
            let exact = p.coords.norm() - 1.0;
            if exact.abs() > 2e-3 {
                assert_eq!(s.distance < 0.0, exact < 0.0, "{p:?}");
            }
        }
        Ok(())
    }

    #[test]
    fn torus_sign_matches_analytic() -> Result<()> {
        let (big, small) = (1.0, 0.35);
        let sd = SignedDistance::new(&shapes::torus(big, small, 96, 48)?)?;
        let pts = random_points(4000, 1.5, 2);
        for (p, s) in pts.iter().zip(sd.signed_distances(&pts)?) {
            let q = (p.x * p.x + p.y * p.y).sqrt() - big;
            let exact = (q * q + p.z * p.z).sqrt() - small;
            if exact.abs() > 2e-3 {
                assert_eq!(s.distance < 0.0, exact < 0.0, "{p:?}");
            }
        }
        Ok(())
    }

    #[test]
    fn sign_right_near_sharp_vertices_and_edges() -> Result<()> {
        // Coarse icosahedron: points just outside vertices and edge midpoints, where face normals
        // alone can give the wrong sign.
        let mesh = shapes::icosphere(0)?;
        let sd = SignedDistance::new(&mesh)?;
        for v in mesh.positions() {
            let out = Point3::from(v.coords * 1.01);
            let inside = Point3::from(v.coords * 0.99);
            assert!(sd.signed_distance(&out)?.distance > 0.0);
            assert!(sd.signed_distance(&inside)?.distance < 0.0);
        }
        for e in mesh.edges().vertices() {
            let m = nalgebra::center(
                &mesh.positions()[e[0] as usize],
                &mesh.positions()[e[1] as usize],
            );
            assert!(sd.signed_distance(&Point3::from(m.coords * 1.01))?.distance > 0.0);
            assert!(sd.signed_distance(&Point3::from(m.coords * 0.99))?.distance < 0.0);
        }
        Ok(())
    }

    #[test]
    fn open_mesh_is_rejected() -> Result<()> {
        let open = TriMesh::new(
            vec![
                Point3::new(0.0, 0.0, 0.0),
                Point3::new(1.0, 0.0, 0.0),
                Point3::new(0.0, 1.0, 0.0),
            ],
            vec![[0, 1, 2]],
        )?;
        assert!(matches!(
            SignedDistance::new(&open),
            Err(MeshError::NotClosed { boundary_edges: 3, .. })
        ));
        Ok(())
    }
}
