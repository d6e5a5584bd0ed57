//! The local operations and their legality tests (after OpenMesh's `TriConnectivity`, written
//! from the half-edge invariants of the module docs).

use meridian_mesh_core::nalgebra::Point3;

use super::{EditMesh, NONE};

impl EditMesh {
    #[inline]
    fn link(&mut self, a: u32, b: u32) {
        self.he_next[a as usize] = b;
        self.he_prev[b as usize] = a;
    }

    /// Points `v`'s outgoing half-edge at a boundary one when it has one.
    fn adjust_outgoing(&mut self, v: u32) {
        if let Some(h) = self.ring(v).find(|&h| self.is_boundary_he(h)) {
            self.v_out[v as usize] = h;
        }
    }

    fn new_edge(&mut self, from: u32, to: u32) -> u32 {
        let h = self.he_to.len() as u32;
        self.he_to.extend([to, from]);
        self.he_next.extend([NONE, NONE]);
        self.he_prev.extend([NONE, NONE]);
        self.he_face.extend([NONE, NONE]);
        self.e_locked.push(false);
        h
    }

    fn new_face(&mut self, h: u32) -> u32 {
        self.f_he.push(h);
        (self.f_he.len() - 1) as u32
    }

    /// Splits edge `e` at `p` and triangulates its one or two faces with the new vertex, which
    /// is returned. The two halves keep the edge's lock.
    pub(crate) fn split(&mut self, e: u32, p: Point3<f64>) -> u32 {
        let h0 = 2 * e;
        let o0 = h0 ^ 1;
        let b = self.to(h0);
        let m = self.pos.len() as u32;
        self.pos.push(p);
        self.v_out.push(NONE);
        self.stamp.push(0);
        // h0 becomes a → m (its twin o0 m → a); the new pair n is m → b (twin b → m).
        let n = self.new_edge(m, b);
        self.e_locked[(n >> 1) as usize] = self.e_locked[e as usize];
        self.he_to[h0 as usize] = m;
        if self.is_boundary_he(h0) {
            let after = self.next(h0);
            self.link(n, after);
            self.link(h0, n);
        } else {
            // Face (a → b → c): becomes (a → m → c) and the new (m → b → c).
            let (hn, hp) = (self.next(h0), self.prev(h0));
            let c = self.to(hn);
            let f0 = self.face(h0);
            let e1 = self.new_edge(m, c);
            let f2 = self.new_face(n);
            self.link(h0, e1);
            self.link(e1, hp);
            self.link(hp, h0);
            self.he_face[e1 as usize] = f0;
            self.f_he[f0 as usize] = h0;
            self.link(n, hn);
            self.link(hn, e1 ^ 1);
            self.link(e1 ^ 1, n);
            for h in [n, hn, e1 ^ 1] {
                self.he_face[h as usize] = f2;
            }
        }
        if self.is_boundary_he(o0) {
            // Boundary … → (b → a) → …  becomes … → (b → m) → (m → a) → …
            let before = self.prev(o0);
            self.link(before, n ^ 1);
            self.link(n ^ 1, o0);
        } else {
            // Face (b → a → d), o0 now m → a: becomes (m → a → d) and the new (b → m → d).
            let (on, op) = (self.next(o0), self.prev(o0));
            let d = self.to(on);
            let f1 = self.face(o0);
            let e2 = self.new_edge(d, m);
            let f3 = self.new_face(n ^ 1);
            self.link(o0, on);
            self.link(on, e2);
            self.link(e2, o0);
            self.he_face[e2 as usize] = f1;
            self.f_he[f1 as usize] = o0;
            self.link(n ^ 1, e2 ^ 1);
            self.link(e2 ^ 1, op);
            self.link(op, n ^ 1);
            for h in [n ^ 1, e2 ^ 1, op] {
                self.he_face[h as usize] = f3;
            }
        }
        self.v_out[m as usize] = if self.is_boundary_he(n) { n } else { o0 };
        if self.v_out[b as usize] == o0 {
            self.v_out[b as usize] = n ^ 1;
        }
        m
    }

    /// True when flipping edge `e` keeps the mesh a manifold triangle mesh: both sides have
    /// faces, the edge is not locked, and the new diagonal does not exist yet.
    pub(crate) fn can_flip(&self, e: u32) -> bool {
        let (h, o) = (2 * e, 2 * e + 1);
        if self.is_locked(e) || self.is_boundary_he(h) || self.is_boundary_he(o) {
            return false;
        }
        let c = self.to(self.next(h));
        let d = self.to(self.next(o));
        c != d && self.find_halfedge(c, d).is_none()
    }

    /// Flips edge `e` (its two faces `(a, b, c)`, `(b, a, d)` become `(d, c, a)`, `(c, d, b)`).
    /// Call only when [`EditMesh::can_flip`] holds.
    pub(crate) fn flip(&mut self, e: u32) {
        let (a0, b0) = (2 * e, 2 * e + 1);
        let (a1, b1) = (self.next(a0), self.next(b0));
        let (a2, b2) = (self.next(a1), self.next(b1));
        let (va0, va1) = (self.to(a0), self.to(a1));
        let (vb0, vb1) = (self.to(b0), self.to(b1));
        let (fa, fb) = (self.face(a0), self.face(b0));
        self.he_to[a0 as usize] = va1;
        self.he_to[b0 as usize] = vb1;
        self.link(a0, a2);
        self.link(a2, b1);
        self.link(b1, a0);
        self.link(b0, b2);
        self.link(b2, a1);
        self.link(a1, b0);
        self.he_face[a1 as usize] = fb;
        self.he_face[b1 as usize] = fa;
        self.f_he[fa as usize] = a0;
        self.f_he[fb as usize] = b0;
        if self.v_out[va0 as usize] == b0 {
            self.v_out[va0 as usize] = a1;
        }
        if self.v_out[vb0 as usize] == a0 {
            self.v_out[vb0 as usize] = b1;
        }
    }

    /// True when collapsing `h` (removing its tail into its head) keeps the mesh a manifold
    /// triangle mesh: the link condition, no interior edge between two boundary vertices, no
    /// face left with two boundary edges, no tetrahedron collapsed.
    pub(crate) fn can_collapse(&mut self, h: u32) -> bool {
        let o = h ^ 1;
        let (v0, v1) = (self.from(h), self.to(h));
        let vl = (!self.is_boundary_he(h)).then(|| self.to(self.next(h)));
        let vr = (!self.is_boundary_he(o)).then(|| self.to(self.next(o)));
        if vl.is_some() && vl == vr {
            return false;
        }
        if self.is_boundary_vertex(v0)
            && self.is_boundary_vertex(v1)
            && !self.is_boundary_edge(h >> 1)
        {
            return false;
        }
        // A face whose two other edges are both boundary edges would be left dangling.
        for g in [h, o] {
            if !self.is_boundary_he(g) {
                let (n, p) = (self.next(g), self.prev(g));
                if self.is_boundary_he(n ^ 1) && self.is_boundary_he(p ^ 1) {
                    return false;
                }
            }
        }
        // Link condition: the common neighbours of v0 and v1 are exactly vl and vr.
        let s = self.next_stamp();
        let mut ring = self.v_out[v0 as usize];
        let start = ring;
        loop {
            let w = self.to(ring);
            self.stamp[w as usize] = s;
            ring = self.next(ring ^ 1);
            if ring == start {
                break;
            }
        }
        let mut common = 0;
        for g in self.ring(v1) {
            let w = self.to(g);
            if self.stamp[w as usize] == s {
                if Some(w) != vl && Some(w) != vr {
                    return false;
                }
                common += 1;
            }
        }
        // Two triangles glued into a closed pair, or a tetrahedron, would vanish.
        if common > 0
            && self.valence(v0) == 3
            && self.valence(v1) == 3
            && vl.is_some()
            && vr.is_some()
        {
            return false;
        }
        true
    }

    /// Collapses `h`: its tail is deleted and its edges move to its head. Call only when
    /// [`EditMesh::can_collapse`] holds.
    pub(crate) fn collapse(&mut self, h: u32) {
        let o = h ^ 1;
        let (h1, o1) = (self.next(h), self.next(o));
        let (vo, vh) = (self.from(h), self.to(h));
        // Incoming half-edges of vo now point at vh.
        let start = self.v_out[vo as usize];
        let mut g = start;
        loop {
            self.he_to[(g ^ 1) as usize] = vh;
            g = self.next(g ^ 1);
            if g == start {
                break;
            }
        }
        let (hn, hp, on, op) = (self.next(h), self.prev(h), self.next(o), self.prev(o));
        let (fh, fo) = (self.face(h), self.face(o));
        self.link(hp, hn);
        self.link(op, on);
        if fh != NONE {
            self.f_he[fh as usize] = hn;
        }
        if fo != NONE {
            self.f_he[fo as usize] = on;
        }
        if self.v_out[vh as usize] == o {
            self.v_out[vh as usize] = hn;
        }
        self.adjust_outgoing(vh);
        self.v_out[vo as usize] = NONE;
        self.he_to[h as usize] = NONE;
        self.he_to[o as usize] = NONE;
        if self.next(self.next(h1)) == h1 {
            self.collapse_loop(self.next(h1));
        }
        if self.next(self.next(o1)) == o1 {
            self.collapse_loop(o1);
        }
    }

    /// Removes the two-edge face of `h0` left by a collapse: `h0`'s edge goes, `next(h0)` takes
    /// the place of `h0`'s twin (and inherits its lock).
    fn collapse_loop(&mut self, h0: u32) {
        let h1 = self.next(h0);
        let o0 = h0 ^ 1;
        let o1 = h1 ^ 1;
        let (v0, v1) = (self.to(h0), self.to(h1));
        let (fh, fo) = (self.face(h0), self.face(o0));
        let (on, op) = (self.next(o0), self.prev(o0));
        self.link(h1, on);
        self.link(op, h1);
        self.he_face[h1 as usize] = fo;
        self.v_out[v0 as usize] = h1;
        self.adjust_outgoing(v0);
        self.v_out[v1 as usize] = o1;
        self.adjust_outgoing(v1);
        if fo != NONE && self.f_he[fo as usize] == o0 {
            self.f_he[fo as usize] = h1;
        }
        if fh != NONE {
            self.f_he[fh as usize] = NONE;
        }
        let (e0, e1) = ((h0 >> 1) as usize, (h1 >> 1) as usize);
        self.e_locked[e1] |= self.e_locked[e0];
        self.he_to[h0 as usize] = NONE;
        self.he_to[o0 as usize] = NONE;
    }
}
