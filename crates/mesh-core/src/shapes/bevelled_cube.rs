use std::collections::HashMap;

use nalgebra::Point3;

use crate::error::{MeshError, Result};
use crate::mesh::TriMesh;

/// A CAD-like part: the unit cube `[−½, ½]³` with every edge bevelled (chamfered) at 45°, i.e.
/// the solid `|x_i| ≤ ½`, `|x_i| + |x_j| ≤ 1 − c` with `c = bevel / n`, triangulated with `n × n`
/// squares per cube face.
///
/// Its sharp edges are many short chains meeting at corners, as on a machined part: each face
/// keeps a square of side `1 − 2c` bounded by four 45° creases of `n − 2·bevel` mesh edges, each
/// cube edge becomes a flat strip, and at each corner three strips meet along three 60° creases
/// of `bevel` mesh edges: `24·(n − bevel)` crease edges in all, 18 flat patches (6 faces, 12
/// strips). Enclosed volume `1 − 6c² + 6c³`.
///
/// Built as the `n × n` grid of every cube face, each square split along the diagonal that points
/// away from the face centre (so the corner creases, which run along those diagonals, are mesh
/// edges), projected radially from the centre onto the bevelled solid: a projection that maps the
/// grid lines at distance `c` from the cube edges onto the creases, and keeps every triangle in
/// one plane.
///
/// ```
/// let part = meridian_mesh_core::shapes::bevelled_cube(8, 1)?;
/// assert!(part.topology().is_closed());
/// let c: f64 = 1.0 / 8.0;
/// let v = meridian_mesh_core::geometry::signed_volume(&part);
/// assert!((v - (1.0 - 6.0 * c * c + 6.0 * c.powi(3))).abs() < 1e-12);
/// # Ok::<(), meridian_mesh_core::MeshError>(())
/// ```
///
/// # Errors
/// [`MeshError::InvalidArgument`] unless `n` is even and `1 ≤ bevel < n / 2` (the face squares
/// keep at least one edge between the bevels).
pub fn bevelled_cube(n: u32, bevel: u32) -> Result<TriMesh> {
    if n % 2 != 0 || bevel == 0 || 2 * bevel >= n {
        return Err(MeshError::InvalidArgument(format!(
            "bevelled cube needs an even n and 1 <= bevel < n/2 (squares per side, bevel width \
             in squares), got n = {n}, bevel = {bevel}"
        )));
    }
    // Lattice points of the cube surface, welded across the faces by their integer coordinates.
    let mut index: HashMap<[u32; 3], u32> = HashMap::new();
    let mut lattice: Vec<[u32; 3]> = Vec::new();
    let mut id = |p: [u32; 3]| {
        *index.entry(p).or_insert_with(|| {
            lattice.push(p);
            (lattice.len() - 1) as u32
        })
    };
    let mut faces = Vec::with_capacity(12 * (n * n) as usize);
    let half = f64::from(n) / 2.0;
    for axis in 0..3 {
        for side in [0, n] {
            // (u, v) right-handed about the outward normal: swapped on the low side.
            let (mut u, mut v) = ((axis + 1) % 3, (axis + 2) % 3);
            if side == 0 {
                std::mem::swap(&mut u, &mut v);
            }
            let corner = |i: u32, j: u32| {
                let mut p = [0; 3];
                p[axis] = side;
                p[u] = i;
                p[v] = j;
                p
            };
            for i in 0..n {
                for j in 0..n {
                    let [a, b, c, d] = [
                        id(corner(i, j)),
                        id(corner(i + 1, j)),
                        id(corner(i + 1, j + 1)),
                        id(corner(i, j + 1)),
                    ];
                    // The diagonal parallel to the one from the face centre through this square.
                    let du = f64::from(i) + 0.5 - half;
                    let dv = f64::from(j) + 0.5 - half;
                    if du * dv > 0.0 {
                        faces.push([a, b, c]);
                        faces.push([a, c, d]);
                    } else {
                        faces.push([a, b, d]);
                        faces.push([b, c, d]);
                    }
                }
            }
        }
    }
    let c = f64::from(bevel) / f64::from(n);
    let positions = lattice
        .iter()
        .map(|q| {
            let p = q.map(|x| f64::from(x) / f64::from(n) - 0.5);
            let a = p.map(f64::abs);
            let pair = (a[0] + a[1]).max(a[1] + a[2]).max(a[0] + a[2]);
            // On the cube surface the face planes give 1; the bevel planes pull inwards.
            let t = (1.0 - c) / pair;
            let s = t.min(1.0);
            Point3::new(p[0] * s, p[1] * s, p[2] * s)
        })
        .collect();
    TriMesh::new(positions, faces)
}
