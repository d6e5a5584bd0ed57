use std::collections::HashMap;
use std::f64::consts::TAU;

use nalgebra::Point3;

use crate::error::{MeshError, Result};
use crate::mesh::TriMesh;

/// Cells of the L: a base plate of 4 × 3 unit cells, one cell thick, and an upright one cell
/// thick on its end (x from 3 to 4), 4 cells high with the base, so the solid spans 4 × 3 × 4.
const BASE: [u32; 2] = [4, 3];
const UPRIGHT_HEIGHT: u32 = 4;
/// The drilled cells and their axes: one hole through the base (along z), one through the
/// upright (along x).
const HOLES: [([u32; 3], usize); 2] = [([1, 1, 0], 2), ([3, 1, 2], 0)];
/// Radius of the holes, in cell sizes.
const HOLE_RADIUS: f64 = 0.3;
/// Rays around a hole: with 8 the square outline of a cell is sampled at its corners and side
/// midpoints, the points of the 2 × 2 grid of an undrilled cell face, so the faces conform.
const AROUND: usize = 8;

/// A machined part: an L-shaped bracket (a 4 × 3 base plate one unit thick, with an upright one
/// unit thick and 4 high on its end) with one 8-sided hole of radius 0.3 drilled through each
/// flange.
///
/// Its sharp edges are the outline (90°, convex and, at the inside of the L, concave) and the
/// four rims of the holes: closed chains of 8 edges at 90°, connected to nothing (the 45° edges
/// of the hole walls are bends of the polygonal hole, not creases). Each face of a unit cell is a
/// 2 × 2 grid of squares, except where a hole comes out: there an annulus of 8 rays and `rings`
/// rings runs from the cell's outline to the hole. Genus 2; enclosed volume 21 unit cells less
/// two octagonal prisms of length 1 (octagons inscribed in a circle of radius 0.3, area
/// `2√2 · 0.3²` each): `21 − 4√2 · 0.09`.
///
/// ```
/// let b = meridian_mesh_core::shapes::bracket(2)?;
/// let t = b.topology();
/// assert!(t.is_closed());
/// assert_eq!(t.genus(), Some(2));
/// let v = meridian_mesh_core::geometry::signed_volume(&b);
/// assert!((v - (21.0 - 4.0 * 2f64.sqrt() * 0.09)).abs() < 1e-9);
/// # Ok::<(), meridian_mesh_core::MeshError>(())
/// ```
///
/// # Errors
/// [`MeshError::InvalidArgument`] unless `rings ≥ 1`.
pub fn bracket(rings: u32) -> Result<TriMesh> {
    if rings == 0 {
        return Err(MeshError::InvalidArgument(
            "bracket needs at least 1 ring of triangles around each hole".into(),
        ));
    }
    let solid = |c: [i64; 3]| {
        let [x, y, z] = c;
        let (w, d) = (i64::from(BASE[0]), i64::from(BASE[1]));
        let in_base = (0..w).contains(&x) && (0..d).contains(&y) && z == 0;
        let in_upright =
            x == w - 1 && (0..d).contains(&y) && (0..i64::from(UPRIGHT_HEIGHT)).contains(&z);
        in_base || in_upright
    };
    let mut b = Builder::default();
    for x in 0..BASE[0] {
        for y in 0..BASE[1] {
            for z in 0..UPRIGHT_HEIGHT {
                let cell = [x, y, z];
                let c = cell.map(i64::from);
                if !solid(c) {
                    continue;
                }
                let drilled = HOLES.iter().find(|(h, _)| *h == cell).map(|&(_, a)| a);
                for axis in 0..3 {
                    for high in [false, true] {
                        let mut n = c;
                        n[axis] += if high { 1 } else { -1 };
                        if solid(n) {
                            continue;
                        }
                        if drilled == Some(axis) {
                            b.annulus(cell, axis, high, rings);
                        } else {
                            b.grid_face(cell, axis, high);
                        }
                    }
                }
                if let Some(axis) = drilled {
                    b.hole_wall(cell, axis, rings);
                }
            }
        }
    }
    TriMesh::new(b.positions, b.faces)
}

/// Vertices welded by position (every shared point is computed from the same lattice values),
/// and faces.
#[derive(Default)]
struct Builder {
    index: HashMap<[i64; 3], u32>,
    positions: Vec<Point3<f64>>,
    faces: Vec<[u32; 3]>,
}

impl Builder {
    fn vertex(&mut self, p: Point3<f64>) -> u32 {
        // Every coordinate is a multiple of 1/2 or an annulus point well inside a cell: a
        // micro-unit grid welds the first exactly and never merges the second.
        let key = [p.x, p.y, p.z].map(|x| (x * 1e6).round() as i64);
        let positions = &mut self.positions;
        *self.index.entry(key).or_insert_with(|| {
            positions.push(p);
            (positions.len() - 1) as u32
        })
    }

    /// The point of the face `axis = high ? cell + 1 : cell` at local coordinates `(s, t)` in
    /// the face's `(u, v) = (axis + 1, axis + 2)` directions, relative to the cell's corner.
    fn point(cell: [u32; 3], axis: usize, high: bool, s: f64, t: f64) -> Point3<f64> {
        let mut p = cell.map(f64::from);
        if high {
            p[axis] += 1.0;
        }
        p[(axis + 1) % 3] += s;
        p[(axis + 2) % 3] += t;
        Point3::new(p[0], p[1], p[2])
    }

    /// A triangle of the face, wound counter-clockwise about `+axis`, flipped on the low side so
    /// that it faces out of the solid.
    fn push(&mut self, high: bool, [a, b, c]: [u32; 3]) {
        self.faces.push(if high { [a, b, c] } else { [a, c, b] });
    }

    /// The undrilled face: a 2 × 2 grid of squares.
    fn grid_face(&mut self, cell: [u32; 3], axis: usize, high: bool) {
        for i in 0..2 {
            for j in 0..2 {
                let q = |di: u32, dj: u32| {
                    let (s, t) = (f64::from(i + di) / 2.0, f64::from(j + dj) / 2.0);
                    Self::point(cell, axis, high, s, t)
                };
                let [a, b, c, d] = [q(0, 0), q(1, 0), q(1, 1), q(0, 1)].map(|p| self.vertex(p));
                self.push(high, [a, b, c]);
                self.push(high, [a, c, d]);
            }
        }
    }

    /// The annulus point on ray `k` (angle `k · 45°`) at ring `r` of `rings` (0: the cell's
    /// square outline, `rings`: the hole's rim), in the face's local coordinates.
    fn annulus_point(k: usize, r: u32, rings: u32) -> (f64, f64) {
        let theta = TAU * k as f64 / AROUND as f64;
        let (sin, cos) = theta.sin_cos();
        let square = 0.5 / cos.abs().max(sin.abs());
        let t = f64::from(r) / f64::from(rings);
        let rho = (1.0 - t) * square + t * HOLE_RADIUS;
        (0.5 + rho * cos, 0.5 + rho * sin)
    }

    /// The face where a hole comes out: rays from the cell centre, rings from the outline to the
    /// rim.
    fn annulus(&mut self, cell: [u32; 3], axis: usize, high: bool, rings: u32) {
        let mut id = |k: usize, r: u32| {
            let (s, t) = Self::annulus_point(k % AROUND, r, rings);
            self.vertex(Self::point(cell, axis, high, s, t))
        };
        let mut quads = Vec::with_capacity(AROUND * rings as usize);
        for r in 0..rings {
            for k in 0..AROUND {
                quads.push([id(k, r), id(k + 1, r), id(k + 1, r + 1), id(k, r + 1)]);
            }
        }
        for [a, b, c, d] in quads {
            self.push(high, [a, b, c]);
            self.push(high, [a, c, d]);
        }
    }

    /// The wall of the hole through `cell` along `axis`: one band of quads from rim to rim,
    /// facing the hole's axis.
    fn hole_wall(&mut self, cell: [u32; 3], axis: usize, rings: u32) {
        let mut rim = |k: usize, high: bool| {
            let (s, t) = Self::annulus_point(k % AROUND, rings, rings);
            self.vertex(Self::point(cell, axis, high, s, t))
        };
        let mut quads = Vec::with_capacity(AROUND);
        for k in 0..AROUND {
            quads.push([rim(k, false), rim(k, true), rim(k + 1, true), rim(k + 1, false)]);
        }
        for [a, b, c, d] in quads {
            self.faces.push([a, b, c]);
            self.faces.push([a, c, d]);
        }
    }
}
