//! The small amount of intrinsic geometry and adjacency the propagation methods need: edge
//! lengths, vertex–face and vertex–edge incidence, saddle flags and the unfolding of a triangle
//! onto one of its edges.
//!
//! Built locally from [`meridian_mesh_core::Edges`] (unique edges with their incident faces) so
//! that every method here also runs on meshes that are not edge-manifold: a propagation front that
//! reaches an edge continues into every other face of that edge.

use std::f64::consts::TAU;

use meridian_mesh_core::TriMesh;

use crate::error::{GeodesicsError, Result};

/// Sentinel for "no element".
pub(crate) const NONE: u32 = u32::MAX;

/// A triangle laid flat with one of its edges on the x axis.
///
/// Edge `e` joins `a` (at the origin) and `b` (at `(len, 0)`), `a < b` as in [`meridian_mesh_core::Edges`];
/// the third corner `c` sits at `(px, py)` with `py > 0`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Unfolded {
    pub len: f64,
    pub a: u32,
    pub b: u32,
    pub c: u32,
    pub px: f64,
    pub py: f64,
    /// Edge joining `a` and `c`.
    pub e_ac: u32,
    /// Edge joining `b` and `c`.
    pub e_bc: u32,
}

/// Intrinsic data of a mesh shared by the exact method, fast marching and Dijkstra.
#[derive(Clone, Debug)]
pub(crate) struct Surface {
    pub faces: Vec<[u32; 3]>,
    pub face_edges: Vec<[u32; 3]>,
    pub edge_vertices: Vec<[u32; 2]>,
    pub edge_len: Vec<f64>,
    /// CSR: faces of edge `e` are `ef[ef_off[e]..ef_off[e + 1]]`.
    pub ef_off: Vec<u32>,
    pub ef: Vec<u32>,
    /// CSR: faces around vertex `v`.
    pub vf_off: Vec<u32>,
    pub vf: Vec<u32>,
    /// CSR: edges around vertex `v`.
    pub ve_off: Vec<u32>,
    pub ve: Vec<u32>,
    /// Vertices through which shortest geodesics may pass: boundary, non-manifold or with a total
    /// angle of at least 2π (saddles and flat vertices).
    pub saddle: Vec<bool>,
    /// The first face of zero area, if any.
    pub degenerate_face: Option<usize>,
    /// Per face corner `3f + k`: the corner's position `(px, py)` with the face laid flat on the
    /// opposite edge (see [`Surface::unfold`]), precomputed since every propagation step needs it.
    apex: Vec<(f64, f64)>,
}

impl Surface {
    pub fn new(mesh: &TriMesh) -> Self {
        let edges = mesh.edges();
        let pos = mesh.positions();
        let nv = mesh.n_vertices();
        let edge_vertices = edges.vertices().to_vec();
        let edge_len: Vec<f64> = edge_vertices
            .iter()
            .map(|&[a, b]| (pos[a as usize] - pos[b as usize]).norm())
            .collect();
        let mut ef_off = Vec::with_capacity(edges.len() + 1);
        let mut ef = Vec::with_capacity(3 * mesh.n_faces());
        ef_off.push(0);
        for e in 0..edges.len() {
            ef.extend_from_slice(edges.faces_of(e));
            ef_off.push(ef.len() as u32);
        }
        let faces = mesh.faces().to_vec();
        let (vf_off, vf) =
            csr(nv, faces.iter().enumerate().flat_map(|(f, t)| t.map(|v| (v, f as u32))));
        let (ve_off, ve) = csr(
            nv,
            edge_vertices
                .iter()
                .enumerate()
                .flat_map(|(e, &[a, b])| [(a, e as u32), (b, e as u32)]),
        );
        let mut angle = vec![0.0f64; nv];
        let mut degenerate_face = None;
        let face_edges = edges.face_edges().to_vec();
        for (f, t) in faces.iter().enumerate() {
            let l = face_edges[f].map(|e| edge_len[e as usize]);
            let area2 = double_area(l);
            // NaN-safe: a NaN area counts as degenerate.
            if area2.partial_cmp(&(1e-14 * (l[0] * l[0] + l[1] * l[1] + l[2] * l[2])))
                != Some(std::cmp::Ordering::Greater)
            {
                degenerate_face.get_or_insert(f);
            }
            for k in 0..3 {
                angle[t[k] as usize] += corner_angle(l[k], l[(k + 1) % 3], l[(k + 2) % 3]);
            }
        }
        let mut saddle: Vec<bool> = angle.iter().map(|&a| a >= TAU - 1e-9).collect();
        for (e, ends) in edge_vertices.iter().enumerate() {
            if edges.valence(e) != 2 {
                for &v in ends {
                    saddle[v as usize] = true;
                }
            }
        }
        let apex = (0..faces.len() * 3)
            .map(|i| {
                let (f, k) = (i / 3, i % 3);
                let e = face_edges[f][k] as usize;
                let b = edge_vertices[e][1];
                let t = faces[f];
                let slot_b = if t[(k + 1) % 3] == b { (k + 1) % 3 } else { (k + 2) % 3 };
                let slot_a = 3 - k - slot_b;
                let len = edge_len[e];
                let lac = edge_len[face_edges[f][slot_b] as usize];
                let lbc = edge_len[face_edges[f][slot_a] as usize];
                let px = (len * len + lac * lac - lbc * lbc) / (2.0 * len);
                (px, (lac * lac - px * px).max(0.0).sqrt())
            })
            .collect();
        Self {
            apex,
            faces,
            face_edges,
            edge_vertices,
            edge_len,
            ef_off,
            ef,
            vf_off,
            vf,
            ve_off,
            ve,
            saddle,
            degenerate_face,
        }
    }

    /// Fails when a face has zero area (methods that unfold triangles need positive areas).
    pub fn require_nondegenerate(&self) -> Result<()> {
        match self.degenerate_face {
            Some(face) => Err(GeodesicsError::DegenerateFace { face }),
            None => Ok(()),
        }
    }

    #[inline]
    pub fn faces_of_edge(&self, e: u32) -> &[u32] {
        &self.ef[self.ef_off[e as usize] as usize..self.ef_off[e as usize + 1] as usize]
    }

    #[inline]
    pub fn faces_of_vertex(&self, v: u32) -> &[u32] {
        &self.vf[self.vf_off[v as usize] as usize..self.vf_off[v as usize + 1] as usize]
    }

    #[inline]
    pub fn edges_of_vertex(&self, v: u32) -> &[u32] {
        &self.ve[self.ve_off[v as usize] as usize..self.ve_off[v as usize + 1] as usize]
    }

    /// The other endpoint of edge `e` seen from `v`.
    #[inline]
    pub fn other_end(&self, e: u32, v: u32) -> u32 {
        let [a, b] = self.edge_vertices[e as usize];
        if a == v { b } else { a }
    }

    /// Slot `k` of edge `e` in face `f` (the corner opposite it).
    #[inline]
    pub fn slot(&self, f: u32, e: u32) -> usize {
        let fe = self.face_edges[f as usize];
        if fe[0] == e {
            0
        } else if fe[1] == e {
            1
        } else {
            2
        }
    }

    /// Lays face `f` flat on its edge in slot `k`.
    #[inline]
    pub fn unfold(&self, f: u32, k: usize) -> Unfolded {
        let t = self.faces[f as usize];
        let fe = self.face_edges[f as usize];
        let e = fe[k];
        let [a, b] = self.edge_vertices[e as usize];
        let c = t[k];
        // Corner k+1 and k+2 are the edge's ends; the edge opposite each corner is the one joining
        // the other two, so the edge a–c is the one opposite b.
        let slot_b = if t[(k + 1) % 3] == b { (k + 1) % 3 } else { (k + 2) % 3 };
        let slot_a = 3 - k - slot_b;
        let (e_ac, e_bc) = (fe[slot_b], fe[slot_a]);
        let len = self.edge_len[e as usize];
        let (px, py) = self.apex[f as usize * 3 + k];
        Unfolded { len, a, b, c, px, py, e_ac, e_bc }
    }
}

/// Twice the area of a triangle from its side lengths (Kahan's stable Heron formula).
pub(crate) fn double_area(l: [f64; 3]) -> f64 {
    let mut s = l;
    s.sort_by(|x, y| y.total_cmp(x));
    let [a, b, c] = s;
    let p = (a + (b + c)) * (c - (a - b)) * (c + (a - b)) * (a + (b - c));
    0.5 * p.max(0.0).sqrt()
}

/// Angle opposite side `opp` in a triangle with sides `opp`, `s1`, `s2`.
pub(crate) fn corner_angle(opp: f64, s1: f64, s2: f64) -> f64 {
    let c = (s1 * s1 + s2 * s2 - opp * opp) / (2.0 * s1 * s2);
    if c.is_finite() { c.clamp(-1.0, 1.0).acos() } else { 0.0 }
}

fn csr(n: usize, pairs: impl Iterator<Item = (u32, u32)> + Clone) -> (Vec<u32>, Vec<u32>) {
    let mut off = vec![0u32; n + 1];
    for (v, _) in pairs.clone() {
        off[v as usize + 1] += 1;
    }
    for i in 0..n {
        off[i + 1] += off[i];
    }
    let mut fill = off.clone();
    let mut out = vec![0u32; off[n] as usize];
    for (v, x) in pairs {
        out[fill[v as usize] as usize] = x;
        fill[v as usize] += 1;
    }
    (off, out)
}
