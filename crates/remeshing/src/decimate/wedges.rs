//! Wedges and their attribute quadrics (Hoppe 1999, "New quadric metric for simplifying meshes
//! with appearance attributes").
//!
//! A wedge is one attribute value (UV and normal) shared by a fan of face corners at a vertex: a
//! vertex inside a chart has one wedge, a vertex on a UV seam or normal crease has one per side.
//! Every face adds to each of its corners' vertices the quadric of its attributes' linear
//! interpolant, `Σ_j area·(s_j − g_j·p − d_j)²`; the part that depends on the attribute values
//! `s` is kept per wedge (`G = Σ area·g`, `E = Σ area·d`, `W = Σ area`), so that the optimal
//! value of every wedge at a position `p` is `(Gᵀp + E)/W` and eliminating it leaves a quadric
//! in `p` alone (the Schur complement), which is added to the geometric one.
//!
//! A collapse of `v` into `u` pairs each wedge of `v` with the wedge of `u` across the collapsed
//! edge's faces; it is refused when a wedge of `v` has no partner (the seam would move off its
//! line) or two wedges would merge (the seam would close). Seams therefore survive: their
//! vertices collapse only along seam edges, and planes through the seam edges (like the
//! boundary planes) keep their shape.

use meridian_mesh_core::nalgebra::{Point3, Vector3};
use meridian_mesh_core::seamed::SeamedMesh;
use rayon::prelude::*;

use super::engine::NONE;
use super::quadric::Quadric;

/// Attribute components at most: a UV (2) and a normal (3).
pub(crate) const MAX_DIM: usize = 5;

/// One attribute value: UV components first (when present), then the normal's.
pub(crate) type Value = [f64; MAX_DIM];

/// The attribute-dependent part of a wedge's quadric.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct WedgeQuadric {
    g: [Vector3<f64>; MAX_DIM],
    e: [f64; MAX_DIM],
    w: f64,
}

impl WedgeQuadric {
    fn add_assign(&mut self, o: &Self) {
        for j in 0..MAX_DIM {
            self.g[j] += o.g[j];
            self.e[j] += o.e[j];
        }
        self.w += o.w;
    }
}

/// The wedges of a mesh during a decimation run.
pub(crate) struct Wedges {
    /// Whether values start with a UV.
    pub has_uv: bool,
    /// Whether values end with a normal.
    pub has_normal: bool,
    dim: usize,
    /// Attribute units per mesh unit (the attribute weight times the bounding-box diagonal).
    scale: f64,
    /// Current value of every wedge (in the attributes' own units).
    pub values: Vec<Value>,
    quadrics: Vec<WedgeQuadric>,
    /// Wedge of every face corner.
    pub corners: Vec<[u32; 3]>,
    /// Per vertex, the position-only part of its attribute quadric.
    pub vertex: Vec<Quadric>,
    /// Endpoints of the seam edges (interior edges whose sides differ at an end), lower first.
    pub seam_edges: Vec<[u32; 2]>,
}

/// Up to two `(wedge of v, wedge of u)` pairs of a collapse of `v` into `u`.
pub(crate) type Pairs = ([(u32, u32); 2], usize);

impl Wedges {
    /// The wedges of `mesh` (one per distinct UV/normal at a vertex), or `None` when it has no
    /// UVs or normals. `weight` scales attribute differences against distances in units of the
    /// bounding-box diagonal.
    pub fn new(mesh: &SeamedMesh, weight: f64) -> Option<Self> {
        let m = mesh.mesh();
        let attrs = m.attributes();
        let faces = m.faces();
        let uv_at = |f: usize, k: usize| -> Option<[f64; 2]> {
            match mesh.uvs() {
                Some(u) => Some(u.at(f, k)),
                None => attrs.uvs.as_ref().map(|u| u[faces[f][k] as usize]),
            }
        };
        let normal_at = |f: usize, k: usize| -> Option<Vector3<f64>> {
            match mesh.normals() {
                Some(n) => Some(n.at(f, k)),
                None => attrs.normals.as_ref().map(|n| n[faces[f][k] as usize]),
            }
        };
        let has_uv = uv_at(0, 0).is_some();
        let has_normal = normal_at(0, 0).is_some();
        if !has_uv && !has_normal {
            return None;
        }
        let value = |f: usize, k: usize| {
            let mut v = [0.0; MAX_DIM];
            let mut i = 0;
            if let Some(uv) = uv_at(f, k) {
                v[..2].copy_from_slice(&uv);
                i = 2;
            }
            if let Some(n) = normal_at(f, k) {
                v[i..i + 3].copy_from_slice(n.as_slice());
            }
            v
        };
        let dim = 2 * usize::from(has_uv) + 3 * usize::from(has_normal);
        // Wedges: distinct values per vertex (compared by value, in face order).
        let mut per_vertex: Vec<Vec<u32>> = vec![Vec::new(); m.n_vertices()];
        let mut values: Vec<Value> = Vec::new();
        let mut corners = Vec::with_capacity(faces.len());
        for (f, t) in faces.iter().enumerate() {
            let mut c = [0u32; 3];
            for k in 0..3 {
                let x = value(f, k);
                let list = &mut per_vertex[t[k] as usize];
                c[k] = match list.iter().find(|&&w| values[w as usize] == x) {
                    Some(&w) => w,
                    None => {
                        values.push(x);
                        list.push((values.len() - 1) as u32);
                        (values.len() - 1) as u32
                    }
                };
            }
            corners.push(c);
        }
        let diag = meridian_mesh_core::geometry::bounding_box(m).diagonal();
        let scale = weight * if diag > 0.0 { diag } else { 1.0 };
        let positions = m.positions();
        let per_face: Vec<(Quadric, WedgeQuadric)> = faces
            .par_iter()
            .zip(corners.par_iter())
            .map(|(t, c)| {
                let p = t.map(|i| positions[i as usize]);
                let s = c.map(|w| values[w as usize]);
                face_quadric(&p, &s, dim, scale)
            })
            .collect();
        let vf = m.vertex_faces();
        let vertex = (0..m.n_vertices())
            .into_par_iter()
            .map(|v| {
                let mut q = Quadric::default();
                for f in vf.faces_of(v) {
                    q.add_assign(&per_face[f as usize].0);
                }
                q
            })
            .collect();
        // Sequential in face order: the sums do not depend on the thread count.
        let mut quadrics = vec![WedgeQuadric::default(); values.len()];
        for (c, (_, wq)) in corners.iter().zip(&per_face) {
            for &w in c {
                quadrics[w as usize].add_assign(wq);
            }
        }
        let edges = m.edges();
        let seam_edges = (0..edges.len())
            .filter(|&e| {
                let fs = edges.faces_of(e);
                if fs.len() != 2 {
                    return false;
                }
                let [a, b] = edges.vertices()[e];
                let at = |f: u32, x: u32| {
                    let k = faces[f as usize].iter().position(|&y| y == x).unwrap_or(0);
                    corners[f as usize][k]
                };
                at(fs[0], a) != at(fs[1], a) || at(fs[0], b) != at(fs[1], b)
            })
            .map(|e| edges.vertices()[e])
            .collect();
        Some(Self { has_uv, has_normal, dim, scale, values, quadrics, corners, vertex, seam_edges })
    }

    /// The wedge at corner vertex `x` of face `f`.
    fn at(&self, faces: &[[u32; 3]], f: u32, x: u32) -> u32 {
        let k = faces[f as usize].iter().position(|&y| y == x).unwrap_or(0);
        self.corners[f as usize][k]
    }

    /// Pairs the wedges of `v` with those of `u` across the faces `shared` of edge `uv`; `None`
    /// when a wedge of `v` has no partner or two wedges would merge.
    pub fn pairs(
        &self,
        faces: &[[u32; 3]],
        v_faces: &[u32],
        u: u32,
        v: u32,
        shared: &[u32; 2],
    ) -> Option<Pairs> {
        let mut pairs = [(NONE, NONE); 2];
        let mut n = 0;
        for &f in shared.iter().filter(|&&f| f != NONE) {
            let p = (self.at(faces, f, v), self.at(faces, f, u));
            if n == 1 && pairs[0] == p {
                continue;
            }
            // Same wedge on one side and different on the other: a seam would merge or split.
            if n == 1 && (pairs[0].0 == p.0 || pairs[0].1 == p.1) {
                return None;
            }
            pairs[n] = p;
            n += 1;
        }
        let covered = v_faces.iter().all(|&f| {
            let w = self.at(faces, f, v);
            pairs[..n].iter().any(|p| p.0 == w)
        });
        covered.then_some((pairs, n))
    }

    /// Adds to `q` the attribute quadric of `u` after merging `v` into it with `pairs`: the
    /// vertex parts and, eliminated, every wedge of `u` (with its partner from `v`).
    #[allow(clippy::too_many_arguments)]
    pub fn add_merged(
        &self,
        q: &mut Quadric,
        faces: &[[u32; 3]],
        u_faces: &[u32],
        u: u32,
        v: u32,
        pairs: &Pairs,
        scratch: &mut Vec<u32>,
    ) {
        q.add_assign(&self.vertex[u as usize]);
        q.add_assign(&self.vertex[v as usize]);
        self.wedges_of(faces, u_faces, u, scratch);
        for &w in scratch.iter() {
            let mut wq = self.quadrics[w as usize];
            if let Some(&(wv, _)) = pairs.0[..pairs.1].iter().find(|p| p.1 == w) {
                wq.add_assign(&self.quadrics[wv as usize]);
            }
            for j in 0..self.dim {
                q.eliminate(&wq.g[j], wq.e[j], wq.w);
            }
        }
    }

    /// Whether collapsing `v` into `u` at `p` would flip a face in UV space (or make it
    /// degenerate there): the texture would fold. `around` are the faces of `u` and of `v`.
    pub fn flips_uv(
        &self,
        faces: &[[u32; 3]],
        around: [&[u32]; 2],
        (u, v): (u32, u32),
        pairs: &Pairs,
        p: &Point3<f64>,
    ) -> bool {
        if !self.has_uv {
            return false;
        }
        let uv = |w: u32| [self.values[w as usize][0], self.values[w as usize][1]];
        // The value a wedge of u or v takes at p, merged with its partner.
        let after = |w: u32| {
            let mut q = self.quadrics[w as usize];
            for &(wv, wu) in &pairs.0[..pairs.1] {
                if wv == w {
                    q.add_assign(&self.quadrics[wu as usize]);
                } else if wu == w {
                    q.add_assign(&self.quadrics[wv as usize]);
                }
            }
            if q.w <= 0.0 {
                return uv(w);
            }
            [0, 1].map(|j| (q.g[j].dot(&p.coords) + q.e[j]) / q.w / self.scale)
        };
        let area = |t: [[f64; 2]; 3]| {
            (t[1][0] - t[0][0]) * (t[2][1] - t[0][1]) - (t[2][0] - t[0][0]) * (t[1][1] - t[0][1])
        };
        for (x, list) in [(u, around[0]), (v, around[1])] {
            for &f in list {
                let t = faces[f as usize];
                // The faces on the edge disappear.
                if t.contains(&u) && t.contains(&v) {
                    continue;
                }
                let c = self.corners[f as usize];
                let before = c.map(uv);
                let moved = [0, 1, 2].map(|k| if t[k] == x { after(c[k]) } else { before[k] });
                let (a0, a1) = (area(before), area(moved));
                if a0 != 0.0 && (a1 == 0.0 || a0.signum() != a1.signum()) {
                    return true;
                }
            }
        }
        false
    }

    /// Distinct wedges of vertex `x` over its faces, into `out`.
    fn wedges_of(&self, faces: &[[u32; 3]], x_faces: &[u32], x: u32, out: &mut Vec<u32>) {
        out.clear();
        out.extend(x_faces.iter().map(|&f| self.at(faces, f, x)));
        out.sort_unstable();
        out.dedup();
    }

    /// Applies a collapse into `u` at `p`, after the engine renumbered the faces: the corners
    /// of the `moved` faces (which had `v`, now `u`) take their partner wedges, the quadrics
    /// merge, and every wedge of `u` (over its faces `u_faces`) gets its optimal value at `p`.
    #[allow(clippy::too_many_arguments)]
    pub fn apply(
        &mut self,
        faces: &[[u32; 3]],
        moved: &[u32],
        u_faces: &[u32],
        (u, v): (u32, u32),
        pairs: &Pairs,
        p: &Point3<f64>,
        scratch: &mut Vec<u32>,
    ) {
        let vq = self.vertex[v as usize];
        self.vertex[u as usize].add_assign(&vq);
        for &(wv, wu) in &pairs.0[..pairs.1] {
            let q = self.quadrics[wv as usize];
            self.quadrics[wu as usize].add_assign(&q);
        }
        for &f in moved {
            if let Some(k) = faces[f as usize].iter().position(|&y| y == u) {
                let w = self.corners[f as usize][k];
                if let Some(&(_, wu)) = pairs.0[..pairs.1].iter().find(|q| q.0 == w) {
                    self.corners[f as usize][k] = wu;
                }
            }
        }
        self.wedges_of(faces, u_faces, u, scratch);
        for &w in scratch.iter() {
            let wq = &self.quadrics[w as usize];
            if wq.w <= 0.0 {
                continue;
            }
            let value = &mut self.values[w as usize];
            for (j, x) in value.iter_mut().enumerate().take(self.dim) {
                *x = (wq.g[j].dot(&p.coords) + wq.e[j]) / wq.w / self.scale;
            }
            if self.has_normal {
                let i = self.dim - 3;
                let n = Vector3::new(value[i], value[i + 1], value[i + 2]);
                if let Some(n) = n.try_normalize(1e-12) {
                    value[i..i + 3].copy_from_slice(n.as_slice());
                }
            }
        }
    }
}

/// The position part and the wedge part of one face's attribute quadric.
fn face_quadric(
    p: &[Point3<f64>; 3],
    s: &[Value; 3],
    dim: usize,
    scale: f64,
) -> (Quadric, WedgeQuadric) {
    let (e1, e2) = (p[1] - p[0], p[2] - p[0]);
    let n = e1.cross(&e2);
    let n2 = n.norm_squared();
    let mut q = Quadric::default();
    let mut wq = WedgeQuadric::default();
    if n2.is_nan() || n2 <= 0.0 {
        return (q, wq);
    }
    let area = 0.5 * n2.sqrt();
    let (a, b) = (e2.cross(&n) / n2, n.cross(&e1) / n2);
    #[allow(clippy::needless_range_loop)] // j indexes the corners' values and the outputs
    for j in 0..dim {
        // The gradient in the face's plane and the offset of the interpolant s(p) = g·p + d.
        let s0 = s[0][j] * scale;
        let g = a * (s[1][j] * scale - s0) + b * (s[2][j] * scale - s0);
        let d = s0 - g.dot(&p[0].coords);
        q.add_assign(&Quadric::affine(&g, d, area));
        wq.g[j] = g * area;
        wq.e[j] = d * area;
    }
    wq.w = area;
    (q, wq)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_face_interpolant_reproduces_the_corner_values() {
        let p =
            [Point3::new(0.0, 0.0, 0.0), Point3::new(2.0, 0.0, 0.0), Point3::new(0.0, 1.0, 1.0)];
        let s = [[0.1, 0.7, 0.0, 0.0, 0.0], [0.9, 0.2, 0.0, 0.0, 0.0], [0.4, 0.4, 0.0, 0.0, 0.0]];
        let (q, wq) = face_quadric(&p, &s, 2, 1.0);
        let area = 0.5 * (p[1] - p[0]).cross(&(p[2] - p[0])).norm();
        assert!((wq.w - area).abs() < 1e-12);
        for k in 0..3 {
            #[allow(clippy::needless_range_loop)]
            for j in 0..2 {
                let value = (wq.g[j].dot(&p[k].coords) + wq.e[j]) / wq.w;
                assert!((value - s[k][j]).abs() < 1e-12);
            }
        }
        // Eliminating both attributes leaves nothing anywhere: one face fits its interpolant.
        let mut r = q;
        for j in 0..2 {
            r.eliminate(&wq.g[j], wq.e[j], wq.w);
        }
        assert!(r.error(&Point3::new(3.0, -1.0, 2.0)) < 1e-9);
    }
}
