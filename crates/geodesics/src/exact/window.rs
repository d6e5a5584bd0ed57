//! Windows (Surazhsky et al. 2005): an interval `[b0, b1]` of an edge over which the distance is
//! `sigma + |x − s|`, the straight-line distance to an unfolded pseudo-source `s = (sx, −sy)` below
//! the edge plus the distance `sigma` from the pseudo-source back to the source.
//!
//! Coordinates are in the edge's frame: origin at its first vertex (`a < b`), x along the edge.
//! Windows live in one pool (`Vec<Window>` plus a free list), so that no window allocates; each
//! edge keeps a sorted array of its non-overlapping windows' ids.

use super::slab::Slab;

/// One window on an edge: 58 bytes of fields padded to one 64-byte cache line, and aligned to
/// it, so that reading a window popped from the queue (a cache miss: it was written long before)
/// costs one line instead of two.
#[derive(Clone, Copy, Debug)]
#[repr(align(64))]
pub(crate) struct Window {
    pub b0: f64,
    pub b1: f64,
    pub sx: f64,
    /// Distance of the pseudo-source from the edge's line, non-negative.
    pub sy: f64,
    pub sigma: f64,
    pub edge: u32,
    /// The face the pseudo-source lies behind; the window propagates into every other face of the
    /// edge.
    pub from_face: u32,
    /// Bumped whenever the slot dies, so that stale queue entries are recognised.
    pub generation: u32,
    /// Index of the source the window descends from.
    pub source: u32,
    pub alive: bool,
    pub propagated: bool,
}

impl Window {
    /// Distance at position `x` of the edge (valid for `x` in `[b0, b1]`).
    #[inline]
    pub fn dist(&self, x: f64) -> f64 {
        let dx = x - self.sx;
        // Plain sqrt: `hypot`'s overflow care costs several times more and distances are far
        // from overflow.
        self.sigma + (dx * dx + self.sy * self.sy).sqrt()
    }

    /// Smallest distance over the window: the queue key.
    #[inline]
    pub fn min_dist(&self) -> f64 {
        self.dist(self.sx.clamp(self.b0, self.b1))
    }
}

/// What a propagation reads and writes about one edge, in one cache line: adding a window to an
/// edge touched six separate arrays before (length, ends, list, sealed flag, seal bound and
/// flag), each a cache miss of its own.
#[derive(Clone, Debug, Default)]
#[repr(align(64))]
pub(crate) struct EdgeSlot {
    /// The edge's windows as `(b1, id)` sorted along the edge: windows of an edge do not overlap,
    /// so the ends are sorted too and an insertion finds its place by a binary search in
    /// contiguous memory instead of walking a linked list through the pool.
    list: Vec<(f64, u32)>,
    /// Length of the edge.
    pub len: f64,
    /// End vertices, `a < b`.
    pub ends: [u32; 2],
    /// An upper bound of the distance over the edge's windows (`distances_only` only).
    pub max: f64,
    /// Whether its windows were freed because the front has passed it entirely.
    sealed: bool,
    /// Whether a seal event is queued for it (`distances_only` only).
    pub seal_queued: bool,
}

/// The window pool and the per-edge lists.
#[derive(Clone, Debug, Default)]
pub(crate) struct Pool {
    pub w: Slab<Window>,
    /// Per edge, its windows and state.
    pub edges: Vec<EdgeSlot>,
    free: Vec<u32>,
    dead: Vec<u32>,
    /// Windows created by the last [`Pool::insert`] that still have to be propagated.
    pub fresh: Vec<u32>,
    // Scratch buffers reused by every insertion.
    wins: Vec<(f64, f64)>,
    tmp: Vec<(f64, f64)>,
    keep: Vec<(f64, f64)>,
    order: Vec<u32>,
    run: Vec<(f64, u32)>,
    /// The windows were given up after a `distances_only` propagation.
    pub released: bool,
}

/// Intervals shorter than this fraction of the edge length are dropped.
pub(crate) const REL_EPS: f64 = 1e-12;

impl Pool {
    /// An empty pool for the edges of lengths `len` and ends `ends`.
    pub fn new(len: &[f64], ends: &[[u32; 2]]) -> Self {
        let edges = len
            .iter()
            .zip(ends)
            .map(|(&len, &ends)| EdgeSlot { len, ends, ..Default::default() })
            .collect();
        Self { edges, ..Default::default() }
    }

    /// An empty pool standing for windows that were released.
    pub fn released() -> Self {
        Self { released: true, ..Default::default() }
    }

    fn alloc(&mut self, w: Window) -> u32 {
        match self.free.pop() {
            Some(id) => {
                let g = self.w[id as usize].generation;
                self.w[id as usize] = Window { generation: g, ..w };
                id
            }
            None => {
                self.w.push(w);
                (self.w.len() - 1) as u32
            }
        }
    }

    fn kill(&mut self, id: u32) {
        let w = &mut self.w[id as usize];
        w.alive = false;
        w.generation = w.generation.wrapping_add(1);
        // Freed only after the list is rebuilt, so that a slot is never listed twice.
        self.dead.push(id);
    }

    /// Iterates the windows of edge `e`.
    pub fn on_edge(&self, e: u32) -> impl Iterator<Item = &Window> + '_ {
        self.edges
            .get(e as usize)
            .into_iter()
            .flat_map(|s| &s.list)
            .map(|&(_, id)| &self.w[id as usize])
    }

    /// Inserts `w` into its edge of length `len`, keeping at every point the smaller distance.
    /// Leaves in [`Pool::fresh`] every new window piece that must be propagated.
    ///
    /// Only the run of windows overlapping `w` is visited and replaced, so an insertion costs
    /// a binary search plus the size of that run, not the edge's whole list.
    pub fn insert(&mut self, w: Window) {
        let len = self.edges[w.edge as usize].len;
        let eps = REL_EPS * len;
        self.fresh.clear();
        let e = w.edge as usize;
        if self.edges[e].sealed {
            return;
        }
        self.wins.clear();
        self.wins.push((w.b0, w.b1));
        self.order.clear();
        let list = std::mem::take(&mut self.edges[e].list);
        // The run: the windows from the first ending after `w` starts to the last starting
        // before it ends.
        let first = list.partition_point(|&(b1, _)| b1 <= w.b0 + eps);
        let mut last = first;
        while last < list.len() && self.w[list[last].1 as usize].b0 < w.b1 - eps {
            let id = list[last].1;
            last += 1;
            self.order.push(id);
            let u = self.w[id as usize];
            let (l, r) = (w.b0.max(u.b0), w.b1.min(u.b1));
            if r - l > eps {
                self.keep.clear();
                if u.b0 < l - eps {
                    self.keep.push((u.b0, l));
                }
                let mut cuts = [l, r, r, r];
                let mut n = 1;
                for x in crossings(&w, &u) {
                    if x > l + eps && x < r - eps {
                        cuts[n] = x;
                        n += 1;
                    }
                }
                cuts[n] = r;
                // At most two crossings: one compare-and-swap sorts them.
                if n == 3 && cuts[2] < cuts[1] {
                    cuts.swap(1, 2);
                }
                for i in 0..n {
                    let (p, q) = (cuts[i], cuts[i + 1]);
                    if q - p <= 0.0 {
                        continue;
                    }
                    let m = 0.5 * (p + q);
                    // Ties keep the existing window: no churn between equal fronts.
                    if u.dist(m) <= w.dist(m) {
                        push_merge(&mut self.keep, (p, q));
                        subtract(&mut self.wins, &mut self.tmp, (p, q));
                    }
                }
                if u.b1 > r + eps {
                    push_merge(&mut self.keep, (r, u.b1));
                }
                self.apply_keep(id);
            }
        }
        for i in 0..self.wins.len() {
            let (p, q) = self.wins[i];
            if q - p > eps {
                let nid = self.alloc(Window { b0: p, b1: q, alive: true, propagated: false, ..w });
                self.order.push(nid);
                self.fresh.push(nid);
            }
        }
        self.edges[e].list = list;
        self.splice(e, first, last);
        if !self.dead.is_empty() {
            self.free.append(&mut self.dead);
        }
    }

    /// Frees the windows of edge `e` if they cover it without gaps longer than
    /// the drop tolerance, and marks it sealed so that later windows are rejected. The caller
    /// guarantees that every later window is at least as far as every point of these ones (the
    /// front has passed the edge), so a covered edge can only reject them anyway.
    pub fn seal(&mut self, e: u32) -> bool {
        let len = self.edges[e as usize].len;
        let eps = REL_EPS * len;
        let mut covered = 0.0_f64;
        for w in self.on_edge(e) {
            if w.b0 > covered + eps || !w.propagated {
                return false;
            }
            covered = covered.max(w.b1);
        }
        if covered < len - eps {
            return false;
        }
        let list = std::mem::take(&mut self.edges[e as usize].list);
        for &(_, id) in &list {
            self.kill(id);
        }
        self.edges[e as usize].sealed = true;
        self.free.append(&mut self.dead);
        true
    }

    /// Shrinks window `id` to the first kept piece; further pieces become copies (appended to
    /// `order`), which inherit the `propagated` flag: a propagated window's children stay valid.
    fn apply_keep(&mut self, id: u32) {
        if self.keep.is_empty() {
            self.kill(id);
            return;
        }
        let (p, q) = self.keep[0];
        let w = &mut self.w[id as usize];
        w.b0 = p;
        w.b1 = q;
        let base = *w;
        for i in 1..self.keep.len() {
            let (p, q) = self.keep[i];
            let nid = self.alloc(Window { b0: p, b1: q, ..base });
            self.order.push(nid);
            if !base.propagated {
                self.fresh.push(nid);
            }
        }
    }

    /// Replaces `first..last` of edge `e`'s list by the live windows of `order` (sorted here).
    fn splice(&mut self, e: usize, first: usize, last: usize) {
        let mut order = std::mem::take(&mut self.order);
        order.retain(|&id| self.w[id as usize].alive);
        // A run holds a handful of windows: an insertion sort by start, on `(b0, b1, id)`.
        self.run.clear();
        for &id in &order {
            let w = &self.w[id as usize];
            let (b0, item) = (w.b0, (w.b1, id));
            let mut i = self.run.len();
            self.run.push(item);
            while i > 0 && self.w[self.run[i - 1].1 as usize].b0.total_cmp(&b0).is_gt() {
                self.run[i] = self.run[i - 1];
                i -= 1;
            }
            self.run[i] = item;
        }
        let list = &mut self.edges[e].list;
        if self.run.len() == last - first {
            // The common case: the run is replaced piece for piece, nothing moves.
            list[first..last].copy_from_slice(&self.run);
        } else {
            list.splice(first..last, self.run.iter().copied());
        }
        self.order = order;
    }

    /// Whether a queue entry still refers to the same window.
    #[inline]
    pub fn current(&self, id: u32, generation: u32) -> bool {
        let w = &self.w[id as usize];
        w.alive && w.generation == generation
    }
}

fn push_merge(v: &mut Vec<(f64, f64)>, (p, q): (f64, f64)) {
    match v.last_mut() {
        Some(last) if p <= last.1 => last.1 = last.1.max(q),
        _ => v.push((p, q)),
    }
}

/// Removes `[p, q]` from a sorted list of disjoint intervals.
fn subtract(v: &mut Vec<(f64, f64)>, tmp: &mut Vec<(f64, f64)>, (p, q): (f64, f64)) {
    tmp.clear();
    for &(s, t) in v.iter() {
        if t <= p || s >= q {
            tmp.push((s, t));
        } else {
            if s < p {
                tmp.push((s, p));
            }
            if q < t {
                tmp.push((q, t));
            }
        }
    }
    std::mem::swap(v, tmp);
}

/// Candidate positions where the distance functions of `w` and `u` are equal: the roots of the
/// squared equation, possibly with spurious ones (callers only use them to split intervals and
/// then compare at midpoints, so spurious cuts are harmless and no root is missed).
fn crossings(w: &Window, u: &Window) -> impl Iterator<Item = f64> {
    let delta = u.sigma - w.sigma;
    let a = 2.0 * (u.sx - w.sx);
    let b = w.sx * w.sx - u.sx * u.sx + w.sy * w.sy - u.sy * u.sy - delta * delta;
    let mut out = [f64::NAN; 2];
    let scale = w.sx.abs() + u.sx.abs() + w.sy + u.sy + w.sigma.abs() + u.sigma.abs() + 1e-300;
    if delta.abs() <= 1e-14 * scale {
        if a.abs() > 1e-300 {
            out[0] = -b / a;
        }
    } else {
        let d2 = 4.0 * delta * delta;
        let qa = a * a - d2;
        let qb = 2.0 * a * b + 2.0 * d2 * u.sx;
        let qc = b * b - d2 * (u.sx * u.sx + u.sy * u.sy);
        if qa.abs() <= 1e-14 * (a * a + d2) {
            if qb.abs() > 1e-300 {
                out[0] = -qc / qb;
            }
        } else {
            let disc = qb * qb - 4.0 * qa * qc;
            if disc >= 0.0 {
                let s = disc.sqrt();
                // Numerically stable pair of roots.
                let t = -0.5 * (qb + qb.signum() * s);
                out[0] = t / qa;
                if t != 0.0 {
                    out[1] = qc / t;
                }
            }
        }
    }
    out.into_iter().filter(|x| x.is_finite())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn win(b0: f64, b1: f64, sx: f64, sy: f64, sigma: f64) -> Window {
        Window {
            b0,
            b1,
            sx,
            sy,
            sigma,
            edge: 0,
            from_face: 0,
            generation: 0,
            source: 0,
            alive: true,
            propagated: false,
        }
    }

    #[test]
    fn crossing_is_where_distances_agree() {
        let w = win(0.0, 1.0, 0.2, 0.5, 0.1);
        let u = win(0.0, 1.0, 0.9, 0.3, 0.0);
        let xs: Vec<f64> = crossings(&w, &u).collect();
        assert!(xs.iter().any(|&x| (w.dist(x) - u.dist(x)).abs() < 1e-12));
    }

    #[test]
    fn insertion_keeps_the_minimum() {
        let mut pool = Pool::new(&[1.0], &[[0, 1]]);
        pool.insert(win(0.0, 1.0, 0.0, 1.0, 0.0));
        assert_eq!(pool.fresh.len(), 1);
        pool.insert(win(0.0, 1.0, 1.0, 1.0, 0.0));
        assert_eq!(pool.fresh.len(), 1);
        let ws: Vec<Window> = pool.on_edge(0).copied().collect();
        assert_eq!(ws.len(), 2);
        assert!((ws[0].b1 - 0.5).abs() < 1e-12 && (ws[1].b0 - 0.5).abs() < 1e-12);
        // A window worse everywhere creates nothing.
        pool.insert(win(0.0, 1.0, 0.5, 5.0, 0.0));
        assert!(pool.fresh.is_empty());
        // A window better in the middle trims both neighbours.
        pool.insert(win(0.3, 0.7, 0.5, 0.1, 0.0));
        assert_eq!(pool.fresh.len(), 1);
        let ws: Vec<Window> = pool.on_edge(0).copied().collect();
        for pair in ws.windows(2) {
            assert!(pair[0].b1 <= pair[1].b0 + 1e-15);
        }
        for i in 0..=100 {
            let x = f64::from(i) / 100.0;
            let best = ws.iter().filter(|w| w.b0 <= x && x <= w.b1).map(|w| w.dist(x));
            let truth = [(0.0, 1.0), (1.0, 1.0)]
                .iter()
                .map(|&(sx, sy)| (x - sx).hypot(sy))
                .chain((0.3..=0.7).contains(&x).then(|| (x - 0.5).hypot(0.1)))
                .fold(f64::INFINITY, f64::min);
            let got = best.fold(f64::INFINITY, f64::min);
            assert!((got - truth).abs() < 1e-12, "x={x} got={got} truth={truth}");
        }
    }
}
