use rayon::prelude::*;

use crate::mesh::TriMesh;

/// Angle at corner `k` of every face, in radians (libigl's `internal_angles` layout, F × 3).
///
/// Computed as `atan2(|u × w|, u · w)`, accurate for slivers; a corner with a zero-length side
/// gets 0. The three angles of a non-degenerate triangle sum to π.
///
/// ```
/// let c = meridian_mesh_core::shapes::cube()?;
/// let a = meridian_mesh_core::geometry::corner_angles(&c);
/// assert!((a[0].iter().sum::<f64>() - std::f64::consts::PI).abs() < 1e-12);
/// # Ok::<(), meridian_mesh_core::MeshError>(())
/// ```
pub fn corner_angles(mesh: &TriMesh) -> Vec<[f64; 3]> {
    (0..mesh.n_faces())
        .into_par_iter()
        .map(|f| {
            let p = mesh.triangle(f);
            std::array::from_fn(|k| {
                let (u, w) = (p[(k + 1) % 3] - p[k], p[(k + 2) % 3] - p[k]);
                u.cross(&w).norm().atan2(u.dot(&w))
            })
        })
        .collect()
}

/// Signed dihedral angle of every edge: `Some(θ)` for edges with exactly two faces, where θ is
/// the angle between the two face normals, positive where the surface is convex (for outward
/// normals), negative where concave, 0 when flat; the interior dihedral angle is `π − θ`.
/// `None` for boundary and non-manifold edges. The sign follows the first face of the edge, so
/// it is meaningful only where the two faces are consistently oriented. Indexed like
/// [`crate::TriMesh::edges`].
///
/// ```
/// let c = meridian_mesh_core::shapes::cube()?;
/// let d = meridian_mesh_core::geometry::dihedral_angles(&c);
/// let creases = d.iter().flatten().filter(|t| (**t - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
/// assert_eq!(creases.count(), 12);
/// # Ok::<(), meridian_mesh_core::MeshError>(())
/// ```
pub fn dihedral_angles(mesh: &TriMesh) -> Vec<Option<f64>> {
    let edges = mesh.edges();
    let faces = mesh.faces();
    (0..edges.len())
        .into_par_iter()
        .map(|e| {
            let [f, g] = *edges.faces_of(e) else { return None };
            let normal = |f: u32| {
                let [a, b, c] = mesh.triangle(f as usize);
                (b - a).cross(&(c - a))
            };
            let (n1, n2) = (normal(f), normal(g));
            let [a, b] = edges.vertices()[e];
            // `f` is the edge's first face, so its corner comes from the incidence directly.
            let (_, k) = edges.first_corner(e);
            let forward = faces[f as usize][(k + 1) % 3] == a;
            let mut dir = mesh.positions()[b as usize] - mesh.positions()[a as usize];
            if !forward {
                dir = -dir;
            }
            let dir = dir.normalize();
            Some(n1.cross(&n2).dot(&dir).atan2(n1.dot(&n2)))
        })
        .collect()
}
