//! The collapse engine: a vertex–face incidence that edge collapses edit in place, a priority
//! queue of candidate collapses with lazy invalidation, the validity guards, and the log of
//! applied collapses from which the output mesh and the progressive mesh are numbered.

use std::cmp::Ordering;

use meridian_mesh_core::TriMesh;
use meridian_mesh_core::nalgebra::{Point3, Vector3};
use rayon::prelude::*;

use super::DecimateParams;
use super::heap::QuadHeap;
use super::quadric::Quadric;
use super::wedges::{Pairs, Wedges};

/// No face (an edge on the boundary has one removed face).
pub(crate) const NONE: u32 = u32::MAX;

/// One applied collapse of `removed` into `kept`, in the input's numbering.
#[derive(Clone, Debug)]
pub(crate) struct Collapse {
    pub kept: u32,
    pub removed: u32,
    /// Position of `kept` before the collapse.
    pub kept_before: Point3<f64>,
    /// Position of `removed` before the collapse.
    pub removed_before: Point3<f64>,
    /// Position of `kept` after the collapse.
    pub kept_after: Point3<f64>,
    /// The one or two faces on the collapsed edge (`NONE` for the second on a boundary edge).
    pub removed_faces: [u32; 2],
    /// Range in [`Engine::moved`] of the faces whose corner `removed` became `kept`.
    pub moved: std::ops::Range<usize>,
}

/// A candidate collapse of `v` into `u` in the queue: valid while both vertices carry the
/// stamps it was computed with (every collapse bumps the stamp of the vertex it keeps).
#[derive(Clone, Copy, Debug)]
struct Entry {
    cost: f64,
    u: u32,
    v: u32,
    stamp_u: u32,
    stamp_v: u32,
}

impl PartialEq for Entry {
    fn eq(&self, o: &Self) -> bool {
        self.cmp(o) == Ordering::Equal
    }
}
impl Eq for Entry {}
impl PartialOrd for Entry {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Entry {
    /// Reversed so that the max-heap pops the cheapest collapse; equal costs go to the lower
    /// (kept, removed) pair, so the order is total and the run deterministic.
    fn cmp(&self, o: &Self) -> Ordering {
        o.cost.total_cmp(&self.cost).then_with(|| o.u.cmp(&self.u)).then_with(|| o.v.cmp(&self.v))
    }
}

/// The state of a decimation run.
pub(crate) struct Engine<'p> {
    params: &'p DecimateParams,
    pub positions: Vec<Point3<f64>>,
    pub faces: Vec<[u32; 3]>,
    pub face_alive: Vec<bool>,
    pub vertex_alive: Vec<bool>,
    /// Alive faces around every vertex (exact: collapses keep these lists up to date).
    vertex_faces: Vec<Vec<u32>>,
    quadrics: Vec<Quadric>,
    /// The wedges and attribute quadrics, when the mesh has UVs or normals.
    pub wedges: Option<Wedges>,
    boundary: Vec<bool>,
    stamps: Vec<u32>,
    heap: QuadHeap<Entry>,
    pub n_faces: usize,
    /// Largest RMS plane distance `√(Q(p)/w)` of an applied collapse.
    pub max_error: f64,
    /// Every applied collapse as `(kept, removed, t)`, `t` the new position's parameter along
    /// the edge (the vertex attributes are interpolated with it afterwards).
    pub merges: Vec<(u32, u32, f64)>,
    /// The applied collapses in full (only when recording a progressive mesh).
    pub collapses: Vec<Collapse>,
    /// Faces moved by the recorded collapses ([`Collapse::moved`] ranges into it).
    pub moved: Vec<u32>,
    record: bool,
    // Scratch buffers, reused by every candidate so that the loop does not allocate.
    scratch_moved: Vec<u32>,
    /// Per vertex: the stamp of the last link-condition check that marked it.
    marks: Vec<u32>,
    mark_stamp: u32,
}

/// A collapse that passed the attribute pairing, with its cost and new position.
struct Candidate {
    cost: f64,
    p: Point3<f64>,
    /// RMS distance to the geometric planes only (what `max_error` bounds).
    rms: f64,
    pairs: Option<Pairs>,
}

/// `4√3·area / Σ edge²`: 1 for an equilateral triangle, 0 for a degenerate one.
fn quality(a: &Point3<f64>, b: &Point3<f64>, c: &Point3<f64>) -> (Vector3<f64>, f64) {
    let n = (b - a).cross(&(c - a));
    let s = (b - a).norm_squared() + (c - b).norm_squared() + (a - c).norm_squared();
    let q = if s > 0.0 { 2.0 * 3f64.sqrt() * n.norm() / s } else { 0.0 };
    (n, q)
}

impl<'p> Engine<'p> {
    /// Quadrics, boundary flags and the initial queue of `mesh` (in parallel; every sum runs in
    /// a fixed order, so the result does not depend on the thread count).
    pub fn new(
        mesh: &TriMesh,
        wedges: Option<Wedges>,
        params: &'p DecimateParams,
        record: bool,
    ) -> Self {
        let positions = mesh.positions().to_vec();
        let faces = mesh.faces().to_vec();
        let edges = mesh.edges();
        let boundary = edges.boundary_vertices(mesh.n_vertices());
        let face_quadrics: Vec<Quadric> = faces
            .par_iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| positions[i as usize]);
                let n = (b - a).cross(&(c - a));
                let len = n.norm();
                if len > 0.0 {
                    // |n| is twice the area: area weighting.
                    Quadric::plane(&a, &(n / len), 0.5 * len)
                } else {
                    Quadric::default()
                }
            })
            .collect();
        let vf = mesh.vertex_faces();
        let mut quadrics: Vec<Quadric> = (0..mesh.n_vertices())
            .into_par_iter()
            .map(|v| {
                let mut q = Quadric::default();
                for f in vf.faces_of(v) {
                    q.add_assign(&face_quadrics[f as usize]);
                }
                q
            })
            .collect();
        if params.preserve_boundary {
            // A plane through each boundary (and seam) edge, perpendicular to its face, weighted
            // by the squared edge length times the boundary weight (Garland & Heckbert §6.1).
            let seams = wedges.iter().flat_map(|w| w.seam_edges.iter().copied());
            let lines = edges.boundary().map(|e| edges.vertices()[e]).chain(seams);
            for [i, j] in lines {
                let Some(e) = edges.find(i, j) else { continue };
                let f = edges.faces_of(e)[0] as usize;
                let [a, b, c] = faces[f].map(|k| positions[k as usize]);
                let n = (b - a).cross(&(c - a));
                let (pi, pj) = (positions[i as usize], positions[j as usize]);
                let d = pj - pi;
                let side = d.cross(&n);
                let len = side.norm();
                if len > 0.0 {
                    let q = Quadric::plane(
                        &pi,
                        &(side / len),
                        params.boundary_weight * d.norm_squared(),
                    );
                    quadrics[i as usize].add_assign(&q);
                    quadrics[j as usize].add_assign(&q);
                }
            }
        }
        let vertex_faces: Vec<Vec<u32>> =
            (0..mesh.n_vertices()).into_par_iter().map(|v| vf.faces_of(v).collect()).collect();
        let vertex_alive: Vec<bool> = vertex_faces.iter().map(|f| !f.is_empty()).collect();
        let n_faces = faces.len();
        let mut engine = Self {
            params,
            positions,
            face_alive: vec![true; n_faces],
            faces,
            vertex_alive,
            vertex_faces,
            quadrics,
            wedges,
            boundary,
            stamps: vec![0; mesh.n_vertices()],
            heap: QuadHeap::default(),
            n_faces,
            max_error: 0.0,
            collapses: Vec::new(),
            moved: Vec::new(),
            merges: Vec::new(),
            record,
            scratch_moved: Vec::new(),
            marks: vec![u32::MAX; mesh.n_vertices()],
            mark_stamp: 0,
        };
        let entries: Vec<Entry> = edges
            .vertices()
            .par_iter()
            .map_init(Vec::new, |scratch, &[a, b]| engine.entry(a, b, scratch))
            .flatten_iter()
            .collect();
        engine.heap = QuadHeap::from_vec(entries);
        engine
    }

    /// The faces of `u` that contain `v` and their number (more than two only on a
    /// non-manifold edge, which the engine never makes).
    fn shared_faces(&self, u: u32, v: u32) -> ([u32; 2], usize) {
        let mut shared = [NONE; 2];
        let mut n = 0;
        for &f in &self.vertex_faces[u as usize] {
            if self.faces[f as usize].contains(&v) {
                if n < 2 {
                    shared[n] = f;
                }
                n += 1;
            }
        }
        (shared, n)
    }

    /// The collapse of `v` into `u`: `None` when the wedges cannot pair (a seam would move or
    /// close) or the edge is gone.
    fn candidate(&self, u: u32, v: u32, scratch: &mut Vec<u32>) -> Option<Candidate> {
        let (shared, n) = self.shared_faces(u, v);
        if n == 0 || n > 2 {
            return None;
        }
        let plane = self.quadrics[u as usize].add(&self.quadrics[v as usize]);
        let mut total = plane;
        let pairs = match &self.wedges {
            Some(w) => {
                let pairs = w.pairs(&self.faces, &self.vertex_faces[v as usize], u, v, &shared)?;
                let u_faces = &self.vertex_faces[u as usize];
                w.add_merged(&mut total, &self.faces, u_faces, u, v, &pairs, scratch);
                Some(pairs)
            }
            None => None,
        };
        let (cost, p) = self.placement(&total, u, v);
        let w = plane.weight();
        let rms = if w > 0.0 { (plane.error(&p) / w).sqrt() } else { 0.0 };
        Some(Candidate { cost, p, rms, pairs })
    }

    /// The queue entry of edge `ab`: the cheaper valid direction (`b` into `a` on a tie, and
    /// the only one tried without attributes, where both cost the same).
    fn entry(&self, a: u32, b: u32, scratch: &mut Vec<u32>) -> Option<Entry> {
        let entry = |(u, v): (u32, u32), c: Candidate| Entry {
            cost: c.cost,
            u,
            v,
            stamp_u: self.stamps[u as usize],
            stamp_v: self.stamps[v as usize],
        };
        let first = self.candidate(a, b, scratch).map(|c| entry((a, b), c));
        if self.wedges.is_none() {
            return first;
        }
        let second = self.candidate(b, a, scratch).map(|c| entry((b, a), c));
        match (first, second) {
            (Some(x), Some(y)) => Some(if y.cost < x.cost { y } else { x }),
            (x, y) => x.or(y),
        }
    }

    /// The position of the vertex that replaces edge `uv` and its quadric error: the quadric's
    /// minimiser when it is unique and near the edge, else the best of the endpoints and the
    /// midpoint.
    fn placement(&self, q: &Quadric, u: u32, v: u32) -> (f64, Point3<f64>) {
        let (pu, pv) = (self.positions[u as usize], self.positions[v as usize]);
        let mid = Point3::from((pu.coords + pv.coords) * 0.5);
        let mut best = (q.error(&pu), pu);
        for p in [pv, mid] {
            let e = q.error(&p);
            if e < best.0 {
                best = (e, p);
            }
        }
        if let Some(p) = q.minimiser() {
            // A nearly singular system can put the minimiser far away along its flat
            // direction: keep it only within two edge lengths of the midpoint.
            if (p - mid).norm_squared() <= 4.0 * (pv - pu).norm_squared() {
                let e = q.error(&p);
                if e <= best.0 {
                    best = (e, p);
                }
            }
        }
        best
    }

    /// Collapses edges, cheapest first, until at most `target` faces remain or no valid
    /// collapse within the error bound is left.
    pub fn run(&mut self, target: usize) {
        let mut ring = Vec::new();
        let mut scratch = Vec::new();
        while self.n_faces > target {
            let Some(e) = self.heap.pop() else { break };
            let (u, v) = (e.u, e.v);
            if !self.vertex_alive[u as usize]
                || !self.vertex_alive[v as usize]
                || self.stamps[u as usize] != e.stamp_u
                || self.stamps[v as usize] != e.stamp_v
            {
                continue;
            }
            // Neighbouring collapses may have changed the faces around u and v: recompute.
            let Some(c) = self.candidate(u, v, &mut scratch) else { continue };
            if c.rms > self.params.max_error {
                continue;
            }
            let Some(shared) = self.check(u, v, &c.p) else { continue };
            if let (Some(w), Some(pairs)) = (&self.wedges, &c.pairs) {
                let around =
                    [&self.vertex_faces[u as usize][..], &self.vertex_faces[v as usize][..]];
                if w.flips_uv(&self.faces, around, (u, v), pairs, &c.p) {
                    continue;
                }
            }
            let t = {
                let (pu, pv) = (self.positions[u as usize], self.positions[v as usize]);
                let d = pv - pu;
                let l2 = d.norm_squared();
                if l2 > 0.0 { ((c.p - pu).dot(&d) / l2).clamp(0.0, 1.0) } else { 0.5 }
            };
            self.apply(u, v, c.p, shared);
            if let (Some(w), Some(pairs)) = (&mut self.wedges, &c.pairs) {
                let u_faces = &self.vertex_faces[u as usize];
                w.apply(
                    &self.faces,
                    &self.scratch_moved,
                    u_faces,
                    (u, v),
                    pairs,
                    &c.p,
                    &mut scratch,
                );
            }
            self.merges.push((u, v, t));
            self.max_error = self.max_error.max(c.rms);
            // Every edge at u has a new cost.
            ring.clear();
            for &f in &self.vertex_faces[u as usize] {
                ring.extend(self.faces[f as usize].iter().copied().filter(|&w| w != u));
            }
            ring.sort_unstable();
            ring.dedup();
            for &w in &ring {
                // Lower vertex first, as in the initial queue.
                let (a, b) = if u < w { (u, w) } else { (w, u) };
                if let Some(entry) = self.entry(a, b, &mut scratch) {
                    self.heap.push(entry);
                }
            }
        }
    }

    /// The faces on edge `uv` when collapsing it to `p` keeps the mesh manifold, unflipped and
    /// free of slivers; `None` otherwise.
    fn check(&mut self, u: u32, v: u32, p: &Point3<f64>) -> Option<[u32; 2]> {
        let mut shared = [NONE; 2];
        let mut opposite = [NONE; 2];
        let mut n_shared = 0;
        for &f in &self.vertex_faces[u as usize] {
            let t = self.faces[f as usize];
            if t.contains(&v) {
                if n_shared == 2 {
                    return None; // a non-manifold edge (never made by this engine)
                }
                shared[n_shared] = f;
                opposite[n_shared] = t.into_iter().find(|&w| w != u && w != v).unwrap_or(NONE);
                n_shared += 1;
            }
        }
        if n_shared == 0 {
            return None;
        }
        let boundary_edge = n_shared == 1;
        // An interior edge between two boundary vertices would pinch the surface there.
        if !boundary_edge && self.boundary[u as usize] && self.boundary[v as usize] {
            return None;
        }
        // Link condition (Dey et al.): the common neighbours of u and v are exactly the
        // vertices opposite the edge. Marks instead of sorted neighbour lists: u's neighbours
        // get `s`, and each common one found around v is counted once by moving it to `s + 1`.
        let s = self.mark_stamp;
        self.mark_stamp = self.mark_stamp.wrapping_add(2);
        if self.mark_stamp < s {
            self.marks.fill(u32::MAX);
            return self.check(u, v, p);
        }
        for &f in &self.vertex_faces[u as usize] {
            for w in self.faces[f as usize] {
                self.marks[w as usize] = s;
            }
        }
        let mut common = 0;
        for &f in &self.vertex_faces[v as usize] {
            for w in self.faces[f as usize] {
                if w != u && w != v && self.marks[w as usize] == s {
                    self.marks[w as usize] = s + 1;
                    common += 1;
                }
            }
        }
        if common != n_shared {
            return None;
        }
        // Each opposite vertex loses a neighbour: it must keep a proper fan (three neighbours
        // inside, two on the boundary), which also refuses collapsing a tetrahedron flat. Around
        // a manifold vertex the neighbours are its faces, one more on the boundary.
        for &a in &opposite[..n_shared] {
            let boundary = self.boundary[a as usize];
            let neighbours = self.vertex_faces[a as usize].len() + usize::from(boundary);
            if neighbours < if boundary { 3 } else { 4 } {
                return None;
            }
        }
        // Geometry of the faces that stay: no flip, no new sliver.
        let min_q = self.params.min_quality;
        for &w in &[u, v] {
            for &f in &self.vertex_faces[w as usize] {
                if f == shared[0] || f == shared[1] {
                    continue;
                }
                let t = self.faces[f as usize];
                let old = t.map(|i| self.positions[i as usize]);
                let new = t.map(|i| if i == w { *p } else { self.positions[i as usize] });
                let (n0, q0) = quality(&old[0], &old[1], &old[2]);
                let (n1, q1) = quality(&new[0], &new[1], &new[2]);
                // A face that is already degenerate has no normal to flip.
                let flipped = q0 > 0.0 && n1.dot(&n0) <= 0.0;
                if flipped || (q1 < min_q && q1 < q0) {
                    return None;
                }
            }
        }
        Some(shared)
    }

    /// Collapses `v` into `u` at `p`.
    fn apply(&mut self, u: u32, v: u32, p: Point3<f64>, shared: [u32; 2]) {
        let moved_start = self.moved.len();
        self.scratch_moved.clear();
        for f in shared.into_iter().filter(|&f| f != NONE) {
            self.face_alive[f as usize] = false;
            self.n_faces -= 1;
            for w in self.faces[f as usize] {
                if w != v {
                    self.vertex_faces[w as usize].retain(|&g| g != f);
                }
            }
        }
        let fv = std::mem::take(&mut self.vertex_faces[v as usize]);
        for f in fv {
            if f == shared[0] || f == shared[1] {
                continue;
            }
            for w in self.faces[f as usize].iter_mut() {
                if *w == v {
                    *w = u;
                }
            }
            self.vertex_faces[u as usize].push(f);
            self.scratch_moved.push(f);
            if self.record {
                self.moved.push(f);
            }
        }
        if self.record {
            self.collapses.push(Collapse {
                kept: u,
                removed: v,
                kept_before: self.positions[u as usize],
                removed_before: self.positions[v as usize],
                kept_after: p,
                removed_faces: shared,
                moved: moved_start..self.moved.len(),
            });
        }
        self.positions[u as usize] = p;
        let qv = self.quadrics[v as usize];
        self.quadrics[u as usize].add_assign(&qv);
        self.boundary[u as usize] |= self.boundary[v as usize];
        self.vertex_alive[v as usize] = false;
        self.stamps[u as usize] = self.stamps[u as usize].wrapping_add(1);
    }
}
