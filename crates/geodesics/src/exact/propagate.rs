//! The window propagation loop: a monotone radix heap of windows and pseudo-source vertices keyed
//! by their smallest distance, with lazy deletion (stale entries are recognised by a generation
//! stamp or a changed vertex distance and skipped when popped).

use crate::surface::{NONE, Surface};

use super::queue::RadixHeap;
use super::window::{Pool, REL_EPS, Window};

/// Queue tags: a window id, a vertex with the top bit set, or (with `distances_only`) an edge
/// to seal with the next bit set. Window ids stay below 2³⁰ (64 GiB of windows).
const VERTEX_BIT: u32 = 1 << 31;
const EDGE_BIT: u32 = 1 << 30;

/// Mutable state of one propagation.
pub(crate) struct Propagation<'a> {
    pub surf: &'a Surface,
    pub pool: Pool,
    pub dist: Vec<f64>,
    pub nearest: Vec<u32>,
    /// The distance at which each vertex last spread as a pseudo-source.
    spread_at: Vec<f64>,
    heap: RadixHeap,
    cutoff: f64,
    /// Free each edge's windows once the front has passed it (see `ExactParams::distances_only`).
    distances_only: bool,
    /// The memory limit the windows are checked against as they grow (whole-mesh propagations;
    /// the hybrid method's narrow bands do not need it), read once before the run.
    pub memory_limit: Option<meridian_mesh_core::memory::Limit>,
    /// Set when the check stopped the run.
    pub out_of_memory: Option<meridian_mesh_core::MeshError>,
}

/// Pops between two memory checks: the windows grow by at most a few per pop, and a check is
/// one multiplication, so the overshoot past the limit stays a few kilobytes.
const MEMORY_CHECK_EVERY: usize = 1 << 10;

/// Bytes per live window: the window and its heap entry.
const WINDOW_BYTES: usize = std::mem::size_of::<super::window::Window>() + 32;

impl<'a> Propagation<'a> {
    pub fn new(surf: &'a Surface, n_vertices: usize, cutoff: f64, distances_only: bool) -> Self {
        Self {
            surf,
            pool: Pool::new(&surf.edge_len, &surf.edge_vertices),
            dist: vec![f64::INFINITY; n_vertices],
            nearest: vec![NONE; n_vertices],
            spread_at: vec![f64::INFINITY; n_vertices],
            heap: RadixHeap::new(),
            cutoff,
            distances_only,
            memory_limit: None,
            out_of_memory: None,
        }
    }

    /// `Err` once the windows (with their heap entries) exceed the memory limit. Windows cannot
    /// be counted before the run (their number depends on the geometry, from `O(V)` to
    /// `O(V²)`), so the check follows their growth instead.
    fn memory_check(
        &self,
        limit: meridian_mesh_core::memory::Limit,
    ) -> meridian_mesh_core::Result<()> {
        let n = self.pool.w.len();
        if (n as u128) * (WINDOW_BYTES as u128) <= u128::from(limit.bytes) {
            return Ok(());
        }
        meridian_mesh_core::memory::MemoryNeed::new(
            format!("exact geodesics (at {n} windows and growing)"),
            "use the heat or hybrid method (or a coarser mesh)",
        )
        .items(n as u128, WINDOW_BYTES)
        .check_against(limit)
    }

    /// A source (or pseudo-source) at vertex `v` at distance `d`, spreading whatever its type.
    pub fn seed_vertex(&mut self, v: u32, d: f64, source: u32) {
        if d < self.dist[v as usize] {
            self.dist[v as usize] = d;
            self.nearest[v as usize] = source;
        }
        self.heap.push(d, v | VERTEX_BIT, 0);
    }

    /// A source at a point of face `f` with barycentric coordinates `bary`.
    pub fn seed_face_point(&mut self, f: u32, bary: [f64; 3], source: u32) {
        let t = self.surf.faces[f as usize];
        for k in 0..3 {
            let u = self.surf.unfold(f, k);
            // 2D corner positions in the frame of the edge opposite corner k.
            let corner = |v: u32| {
                if v == u.a {
                    (0.0, 0.0)
                } else if v == u.b {
                    (u.len, 0.0)
                } else {
                    (u.px, u.py)
                }
            };
            let (mut x, mut y) = (0.0, 0.0);
            for i in 0..3 {
                let (cx, cy) = corner(t[i]);
                x += bary[i] * cx;
                y += bary[i] * cy;
            }
            let w = Window {
                b0: 0.0,
                b1: u.len,
                sx: x,
                sy: y.max(0.0),
                sigma: 0.0,
                edge: self.surf.face_edges[f as usize][k],
                from_face: f,
                generation: 0,
                source,
                alive: true,
                propagated: false,
            };
            self.add(w);
        }
    }

    /// Runs the propagation until the heap is empty or the cutoff is reached.
    pub fn run(&mut self) {
        let mut pops = 0usize;
        while let Some((popped, tag, generation)) = self.heap.pop() {
            if popped > self.cutoff {
                break;
            }
            pops += 1;
            if let Some(limit) = self.memory_limit.filter(|_| pops % MEMORY_CHECK_EVERY == 0) {
                if let Err(e) = self.memory_check(limit) {
                    self.out_of_memory = Some(e);
                    return;
                }
            }
            if tag & VERTEX_BIT != 0 {
                // Spread again only for a material improvement over the last spread; the entry
                // with the current distance may be any of those queued for this vertex.
                let v = tag & !VERTEX_BIT;
                let (d, last) = (self.dist[v as usize], self.spread_at[v as usize]);
                if d < last - 1e-13 * d {
                    self.spread_at[v as usize] = d;
                    self.spread_from_vertex(v);
                }
                continue;
            }
            if self.distances_only && tag & EDGE_BIT != 0 {
                // Every window queued from now on is at least `popped` away, and no point of
                // this edge is farther than that: its windows can only reject newcomers.
                let e = tag & !EDGE_BIT;
                let slot = &mut self.pool.edges[e as usize];
                let m = slot.max;
                if m > popped {
                    self.heap.push(m, tag, 0);
                } else {
                    slot.seal_queued = false;
                    self.pool.seal(e);
                }
                continue;
            }
            let id = tag;
            debug_assert!(id & EDGE_BIT == 0, "more than 2^30 windows");
            if !self.pool.current(id, generation) {
                continue;
            }
            let w = self.pool.w[id as usize];
            if w.propagated {
                continue;
            }
            self.read_ahead();
            // A window trimmed since it was queued is propagated now rather than requeued at its
            // new key: every order of propagation gives the exact distances, its children are no
            // closer than its new key (so the queue stays monotone and sealed edges stay passed),
            // and nearly every such window is propagated later anyway; requeueing cost a tenth
            // of the instructions.
            self.pool.w[id as usize].propagated = true;
            let surf = self.surf;
            for &g in surf.faces_of_edge(w.edge) {
                if g != w.from_face {
                    self.propagate_into(&w, g);
                }
            }
        }
    }

    /// Prefetches the window the queue will most likely give next, so that its cache line is
    /// loaded while this one is propagated: that load was the largest single stall (a window is
    /// written long before it is popped). A hint only: a wrong guess costs nothing but the hint.
    #[inline]
    fn read_ahead(&self) {
        if let Some(tag) = self.heap.peek_tag() {
            if tag & (VERTEX_BIT | EDGE_BIT) == 0 {
                if let Some(w) = self.pool.w.get(tag as usize) {
                    prefetch(w);
                }
            }
        }
    }

    /// Prefetches what adding a window to edge `e` reads first: its length, ends and list.
    #[inline]
    fn prefetch_edge(&self, e: u32) {
        if let Some(slot) = self.pool.edges.get(e as usize) {
            prefetch(slot);
        }
    }

    fn spread_from_vertex(&mut self, v: u32) {
        let d = self.dist[v as usize];
        let source = self.nearest[v as usize];
        let surf = self.surf;
        for &f in surf.faces_of_vertex(v) {
            let t = surf.faces[f as usize];
            let k = t.iter().position(|&x| x == v).unwrap_or(0);
            let u = surf.unfold(f, k);
            self.add(Window {
                b0: 0.0,
                b1: u.len,
                sx: u.px,
                sy: u.py,
                sigma: d,
                edge: surf.face_edges[f as usize][k],
                from_face: f,
                generation: 0,
                source,
                alive: true,
                propagated: false,
            });
        }
    }

    /// Unfolds face `g` across the window's edge and creates the windows its visible part casts on
    /// the two other edges of `g`.
    fn propagate_into(&mut self, w: &Window, g: u32) {
        let surf = self.surf;
        let u = surf.unfold(g, surf.slot(g, w.edge));
        // The two edges' data is read only after the geometry below: start loading it now.
        for e in [u.e_ac, u.e_bc] {
            self.prefetch_edge(e);
        }
        let s = (w.sx, -w.sy);
        let a = (0.0, 0.0);
        let b = (u.len, 0.0);
        let c = (u.px, u.py);
        let (mut ac, mut bc) = (None, None);
        if w.sy <= REL_EPS * u.len {
            // Pseudo-source on the edge's line: it sees all of `g` only from inside the window.
            if w.b0 < w.sx && w.sx < w.b1 {
                ac = Some((a, c));
                bc = Some((b, c));
            }
        } else {
            // Where the ray from s through c crosses the edge: it splits what each side sees.
            let x2 = w.sx + (u.px - w.sx) * w.sy / (u.py + w.sy);
            if x2 > w.b0 {
                let start = if w.b0 <= 0.0 { a } else { hit(s, (w.b0, 0.0), a, c) };
                let end = if x2 <= w.b1 { c } else { hit(s, (w.b1, 0.0), a, c) };
                ac = Some((start, end));
            }
            if x2 < w.b1 {
                let start = if w.b1 >= u.len { b } else { hit(s, (w.b1, 0.0), b, c) };
                let end = if x2 >= w.b0 { c } else { hit(s, (w.b0, 0.0), b, c) };
                bc = Some((start, end));
            }
        }
        if let Some((p, q)) = ac {
            self.cast(w, g, u.e_ac, (u.a, a), (u.c, c), p, q, s);
        }
        if let Some((p, q)) = bc {
            self.cast(w, g, u.e_bc, (u.b, b), (u.c, c), p, q, s);
        }
    }

    /// Creates the window on edge `e` (ends `v0` at `p0`, `v1` at `p1` in the unfolded plane)
    /// covering the segment `[p, q]` seen from the pseudo-source `s`.
    #[allow(clippy::too_many_arguments)]
    fn cast(
        &mut self,
        w: &Window,
        g: u32,
        e: u32,
        (v0, p0): (u32, (f64, f64)),
        (v1, p1): (u32, (f64, f64)),
        p: (f64, f64),
        q: (f64, f64),
        s: (f64, f64),
    ) {
        let len = self.pool.edges[e as usize].len;
        let (o, other) = if v0 < v1 { (p0, p1) } else { (p1, p0) };
        let dir = ((other.0 - o.0) / len, (other.1 - o.1) / len);
        let along = |x: (f64, f64)| (x.0 - o.0) * dir.0 + (x.1 - o.1) * dir.1;
        let snap = |x: f64| {
            if x <= REL_EPS * len {
                0.0
            } else if x >= len * (1.0 - REL_EPS) {
                len
            } else {
                x
            }
        };
        let (x0, x1) = (snap(along(p)), snap(along(q)));
        let (b0, b1) = if x0 <= x1 { (x0, x1) } else { (x1, x0) };
        let rs = (s.0 - o.0, s.1 - o.1);
        let sx = rs.0 * dir.0 + rs.1 * dir.1;
        let sy = (dir.0 * rs.1 - dir.1 * rs.0).abs();
        self.add(Window {
            b0,
            b1,
            sx,
            sy,
            sigma: w.sigma,
            edge: e,
            from_face: g,
            generation: 0,
            source: w.source,
            alive: true,
            propagated: false,
        });
    }

    /// Updates the end vertices the window reaches, prunes it when a vertex already gives a shorter
    /// path everywhere on it, inserts it and queues the pieces that survive.
    fn add(&mut self, w: Window) {
        // The distances at the window's ends, evaluated once: the key, the vertex updates, the
        // pruning test and the seal bound all read them (a square root each).
        let (d0, d1) = (w.dist(w.b0), w.dist(w.b1));
        let key = if w.sx < w.b0 {
            d0
        } else if w.sx > w.b1 {
            d1
        } else {
            w.dist(w.sx)
        };
        if key > self.cutoff {
            return;
        }
        let e = w.edge as usize;
        let (len, [va, vb]) = (self.pool.edges[e].len, self.pool.edges[e].ends);
        if w.b0 <= 0.0 {
            self.touch(va, if w.b0 == 0.0 { d0 } else { w.dist(0.0) }, w.source);
        }
        if w.b1 >= len {
            self.touch(vb, if w.b1 == len { d1 } else { w.dist(len) }, w.source);
        }
        if w.b1 - w.b0 <= REL_EPS * len {
            return;
        }
        // The window's distance has slope at most 1 along the edge, so a path through an end
        // vertex that wins at the window's far end wins on the whole window (Surazhsky et al. §4.2).
        let tol = 1e-12 * (w.sigma + len);
        if self.dist[va as usize] + w.b1 < d1 - tol
            || self.dist[vb as usize] + (len - w.b0) < d0 - tol
        {
            return;
        }
        self.pool.insert(w);
        for i in 0..self.pool.fresh.len() {
            let id = self.pool.fresh[i];
            let nw = &self.pool.w[id as usize];
            self.heap.push(nw.min_dist(), id, nw.generation);
        }
        if self.distances_only && !self.pool.fresh.is_empty() {
            // The distance is convex along the window, so its largest value is at an end.
            let slot = &mut self.pool.edges[e];
            let m = slot.max.max(d0).max(d1);
            slot.max = m;
            if !slot.seal_queued {
                slot.seal_queued = true;
                self.heap.push(m, w.edge | EDGE_BIT, 0);
            }
        }
    }

    fn touch(&mut self, v: u32, d: f64, source: u32) {
        let old = self.dist[v as usize];
        if d < old {
            self.dist[v as usize] = d;
            self.nearest[v as usize] = source;
            if self.surf.saddle[v as usize] {
                self.heap.push(d, v | VERTEX_BIT, 0);
            }
        }
    }
}

/// Asks the CPU to load the cache line of `x` (a no-op on other architectures).
#[inline]
fn prefetch<T>(x: &T) {
    #[cfg(target_arch = "x86_64")]
    // SAFETY: SSE is part of the x86_64 baseline, and a prefetch never faults nor writes; the
    // pointer comes from a live reference anyway.
    #[allow(unsafe_code)]
    unsafe {
        use std::arch::x86_64::{_MM_HINT_T0, _mm_prefetch};
        _mm_prefetch::<_MM_HINT_T0>(std::ptr::from_ref(x).cast());
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = x;
}

/// Where the line from `s` through `b` crosses the segment `p → q` (clamped to the segment).
#[inline]
fn hit(s: (f64, f64), b: (f64, f64), p: (f64, f64), q: (f64, f64)) -> (f64, f64) {
    let d = (b.0 - s.0, b.1 - s.1);
    let cross = |x: (f64, f64), y: (f64, f64)| x.0 * y.1 - x.1 * y.0;
    let den = cross(d, (q.0 - p.0, q.1 - p.1));
    let t = if den.abs() > 0.0 {
        (cross(d, (s.0 - p.0, s.1 - p.1)) / den).clamp(0.0, 1.0)
    } else {
        1.0
    };
    (p.0 + t * (q.0 - p.0), p.1 + t * (q.1 - p.1))
}
