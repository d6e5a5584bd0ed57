//! k-nearest and radius search over 3D point sets: a static kd-tree of our own.
//!
//! **Why not `kiddo`.** `kiddo` 6 is well kept and fast, and was the first candidate. We kept our
//! own tree because (1) its v6 query API is generic over distance metrics and buckets in ways our
//! callers (sampling, registration, reconstruction) never need, and its tie order between equal
//! distances is not documented, whereas our callers need results that are identical for any
//! thread count and input order of equal-distance neighbours (ties go to the lower index here);
//! (2) it adds a handful of transitive crates to the bottom layer of the workspace, which every
//! crate builds; (3) the tree below is ~250 lines, static (points do not move between queries in
//! any of our uses), and its query cost is dominated by the same leaf scans. The benches
//! (`benches/spatial.rs`) measure it; if a caller ever needs dynamic insertion, `kiddo` is the
//! one to take.
//!
//! Layout: the points are copied in tree order (so leaves are contiguous in memory) with their
//! original indices beside them. Every internal node splits its index range at the middle, along
//! the axis of largest extent, at the median (`select_nth_unstable`), so the tree is balanced and
//! its nodes are addressed as a heap (children of `i` are `2i+1`, `2i+2`); an internal node only
//! stores its children's bounding boxes, which the searches prune with (the tree is a kd-tree in
//! how it splits and a bounding-volume hierarchy in how it is searched).

use nalgebra::Point3;
use rayon::prelude::*;

use super::closest::{check_finite, check_radius, squared_limit};
use crate::error::{MeshError, Result};

/// Points per leaf (at most). With box pruning, 32 measured a little faster than 16 on ICP's
/// correspondence searches (fewer levels to descend, leaf scans are cheap).
const LEAF: usize = 32;

/// A neighbour found by a query.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Neighbour {
    /// Index of the point in the input order.
    pub index: u32,
    /// Squared distance to the query.
    pub distance_squared: f64,
}

/// A static kd-tree over a point set.
#[derive(Clone, Debug)]
pub struct KdTree {
    points: Vec<[f64; 3]>,
    index: Vec<u32>,
    nodes: Vec<Node>,
}

/// An internal node: the bounding boxes of its two children's points (rounded outwards to
/// `f32`), one cache line. Tight boxes rather than the split planes' cells prune far better on
/// surface samples, whose cells reach far into empty space: a query off the surface meets many
/// cells but few boxes.
#[derive(Clone, Copy, Debug, Default)]
#[repr(C, align(64))]
struct Node {
    lo: [[f32; 3]; 2],
    hi: [[f32; 3]; 2],
}

impl KdTree {
    /// Builds the tree.
    ///
    /// ```
    /// use meridian_mesh_core::{spatial::KdTree, nalgebra::Point3};
    /// let pts: Vec<_> = (0..100).map(|i| Point3::new(i as f64, 0.0, 0.0)).collect();
    /// let tree = KdTree::new(&pts)?;
    /// let nn = tree.k_nearest(&Point3::new(41.2, 1.0, 0.0), 2)?;
    /// assert_eq!((nn[0].index, nn[1].index), (41, 42));
    /// # Ok::<(), meridian_mesh_core::MeshError>(())
    /// ```
    ///
    /// # Errors
    /// [`MeshError::EmptyPointSet`]; [`MeshError::NonFiniteQuery`] for a non-finite point;
    /// [`MeshError::TooManyVertices`] beyond `u32` indices.
    pub fn new(points: &[Point3<f64>]) -> Result<Self> {
        if points.is_empty() {
            return Err(MeshError::EmptyPointSet);
        }
        check_finite(points)?;
        if points.len() > u32::MAX as usize {
            return Err(MeshError::TooManyVertices { n: points.len() });
        }
        let mut order: Vec<u32> = (0..points.len() as u32).collect();
        let mut leaves = 1;
        while leaves * LEAF < points.len() {
            leaves *= 2;
        }
        build(points, &mut order);
        let points: Vec<[f64; 3]> = order
            .iter()
            .map(|&i| {
                let p = points[i as usize];
                [p.x, p.y, p.z]
            })
            .collect();
        // Internal nodes are the heap's first `leaves - 1` entries (every range at depth
        // log2(leaves) holds at most LEAF points).
        let mut nodes = vec![Node::default(); leaves.max(1)];
        bound_boxes(&points, 0, 0, points.len(), &mut nodes);
        Ok(KdTree { points, index: order, nodes })
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// Always false: an empty tree cannot be built.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// The nearest point to `q` (ties by lower index), `None` when `max_distance` is given and
    /// nothing is that close (inclusive); the limit also prunes the search. Allocates nothing:
    /// the query of hot loops such as ICP's correspondences.
    ///
    /// ```
    /// use meridian_mesh_core::{spatial::KdTree, nalgebra::Point3};
    /// let pts: Vec<_> = (0..100).map(|i| Point3::new(i as f64, 0.0, 0.0)).collect();
    /// let tree = KdTree::new(&pts)?;
    /// let nn = tree.nearest(&Point3::new(41.2, 1.0, 0.0), None)?.expect("a point");
    /// assert_eq!(nn.index, 41);
    /// assert!(tree.nearest(&Point3::new(41.5, 3.0, 0.0), Some(1.0))?.is_none());
    /// # Ok::<(), meridian_mesh_core::MeshError>(())
    /// ```
    ///
    /// # Errors
    /// [`MeshError::NonFiniteQuery`]; [`MeshError::InvalidArgument`] for a negative or NaN
    /// `max_distance`.
    pub fn nearest(&self, q: &Point3<f64>, max_distance: Option<f64>) -> Result<Option<Neighbour>> {
        check_finite(std::slice::from_ref(q))?;
        let r2 = squared_limit(max_distance)?;
        Ok(self.one(&[q.x, q.y, q.z], r2).map(|(_, n)| n))
    }

    /// [`KdTree::nearest`] returning the neighbour's *slot*, its position in the tree's storage
    /// order, with the squared distance. Callers that keep per-point data in slot order
    /// ([`KdTree::slot_order`]) read it next to the leaf the search just scanned instead of at a
    /// random input index: the ICP correspondence search uses this for target normals.
    ///
    /// ```
    /// use meridian_mesh_core::{spatial::KdTree, nalgebra::Point3};
    /// let pts: Vec<_> = (0..100).map(|i| Point3::new(i as f64, 0.0, 0.0)).collect();
    /// let tree = KdTree::new(&pts)?;
    /// let (slot, d2) = tree.nearest_slot(&Point3::new(41.2, 0.0, 0.0), Some(1.0))?.expect("near");
    /// assert_eq!(tree.slot_order()[slot], 41);
    /// assert_eq!(tree.slot_point(slot), pts[41]);
    /// assert!((d2 - 0.04).abs() < 1e-12);
    /// # Ok::<(), meridian_mesh_core::MeshError>(())
    /// ```
    ///
    /// # Errors
    /// As [`KdTree::nearest`].
    pub fn nearest_slot(
        &self,
        q: &Point3<f64>,
        max_distance: Option<f64>,
    ) -> Result<Option<(usize, f64)>> {
        check_finite(std::slice::from_ref(q))?;
        let r2 = squared_limit(max_distance)?;
        Ok(self.one(&[q.x, q.y, q.z], r2).map(|(s, n)| (s, n.distance_squared)))
    }

    /// The input index of the point in each slot (the tree's storage order).
    pub fn slot_order(&self) -> &[u32] {
        &self.index
    }

    /// The point in `slot` (panics if `slot >= len()`).
    #[inline]
    pub fn slot_point(&self, slot: usize) -> Point3<f64> {
        let p = self.points[slot];
        Point3::new(p[0], p[1], p[2])
    }

    /// The `k` nearest points to `q`, nearest first (ties by lower index); fewer when the set
    /// has fewer than `k` points.
    ///
    /// # Errors
    /// [`MeshError::NonFiniteQuery`].
    pub fn k_nearest(&self, q: &Point3<f64>, k: usize) -> Result<Vec<Neighbour>> {
        let mut out = Vec::with_capacity(k);
        self.k_nearest_with(q, k, &mut out)?;
        Ok(out)
    }

    /// [`KdTree::k_nearest`] into a caller-owned buffer (cleared first), so that a loop of
    /// queries allocates nothing once the buffer holds `k` neighbours.
    ///
    /// # Errors
    /// [`MeshError::NonFiniteQuery`].
    pub fn k_nearest_with(
        &self,
        q: &Point3<f64>,
        k: usize,
        out: &mut Vec<Neighbour>,
    ) -> Result<()> {
        check_finite(std::slice::from_ref(q))?;
        self.knn(&[q.x, q.y, q.z], k, out);
        Ok(())
    }

    /// [`KdTree::k_nearest`] for many queries, in parallel, in input order.
    ///
    /// # Errors
    /// [`MeshError::NonFiniteQuery`] naming the first bad query.
    pub fn k_nearest_lists(
        &self,
        queries: &[Point3<f64>],
        k: usize,
    ) -> Result<Vec<Vec<Neighbour>>> {
        check_finite(queries)?;
        Ok(queries
            .par_iter()
            .map(|q| {
                let mut out = Vec::with_capacity(k);
                self.knn(&[q.x, q.y, q.z], k, &mut out);
                out
            })
            .collect())
    }

    /// Every point within `radius` of `q` (inclusive), nearest first (ties by lower index).
    ///
    /// # Errors
    /// [`MeshError::NonFiniteQuery`]; [`MeshError::InvalidArgument`] for a negative radius.
    pub fn in_radius(&self, q: &Point3<f64>, radius: f64) -> Result<Vec<Neighbour>> {
        check_finite(std::slice::from_ref(q))?;
        check_radius("radius", radius)?;
        let mut out = Vec::new();
        self.radius(&[q.x, q.y, q.z], radius * radius, &mut out);
        Ok(out)
    }

    /// [`KdTree::in_radius`] into caller scratch: `out` is cleared and filled, so a loop over
    /// many queries allocates once.
    ///
    /// # Errors
    /// As [`KdTree::in_radius`].
    pub fn in_radius_with(
        &self,
        q: &Point3<f64>,
        radius: f64,
        out: &mut Vec<Neighbour>,
    ) -> Result<()> {
        check_finite(std::slice::from_ref(q))?;
        check_radius("radius", radius)?;
        self.radius(&[q.x, q.y, q.z], radius * radius, out);
        Ok(())
    }

    /// [`KdTree::in_radius`] for many queries, in parallel, in input order.
    ///
    /// # Errors
    /// As [`KdTree::in_radius`], naming the first bad query.
    pub fn in_radius_lists(
        &self,
        queries: &[Point3<f64>],
        radius: f64,
    ) -> Result<Vec<Vec<Neighbour>>> {
        check_finite(queries)?;
        check_radius("radius", radius)?;
        Ok(queries
            .par_iter()
            .map(|q| {
                let mut out = Vec::new();
                self.radius(&[q.x, q.y, q.z], radius * radius, &mut out);
                out
            })
            .collect())
    }

    /// Visits the leaves whose box may hold points within `bound` of `q`, depth first, nearer
    /// box first. The squared distance to a box is summed in the same order as a point's, and
    /// each of its components is at most the point's for a point inside (the box contains the
    /// points exactly, being rounded outwards, and rounding is monotone), so a box is skipped
    /// only when every point in it is farther than the bound: pruning is exact, ties included.
    fn visit(
        &self,
        q: &[f64; 3],
        node: usize,
        lo: usize,
        hi: usize,
        f: &mut impl FnMut(usize, &mut f64),
        bound: &mut f64,
    ) {
        if hi - lo <= LEAF {
            for i in lo..hi {
                f(i, bound);
            }
            return;
        }
        let mid = (lo + hi) / 2;
        let nd = &self.nodes[node];
        let d0 = box_d2(q, &nd.lo[0], &nd.hi[0]);
        let d1 = box_d2(q, &nd.lo[1], &nd.hi[1]);
        let low = (2 * node + 1, lo, mid, d0);
        let high = (2 * node + 2, mid, hi, d1);
        let (first, second) = if d0 <= d1 { (low, high) } else { (high, low) };
        if first.3 <= *bound {
            self.visit(q, first.0, first.1, first.2, f, bound);
        }
        if second.3 <= *bound {
            self.visit(q, second.0, second.1, second.2, f, bound);
        }
    }

    fn one(&self, q: &[f64; 3], r2: f64) -> Option<(usize, Neighbour)> {
        let mut best: Option<Neighbour> = None;
        let mut slot = 0;
        let mut bound = r2;
        let mut f = |i: usize, bound: &mut f64| {
            let d = d2(q, &self.points[i]);
            if d > *bound {
                return;
            }
            let n = Neighbour { index: self.index[i], distance_squared: d };
            if best.is_none_or(|b| before(&n, &b)) {
                best = Some(n);
                slot = i;
                *bound = d;
            }
        };
        self.visit(q, 0, 0, self.points.len(), &mut f, &mut bound);
        best.map(|n| (slot, n))
    }

    fn knn(&self, q: &[f64; 3], k: usize, out: &mut Vec<Neighbour>) {
        out.clear();
        if k == 0 {
            return;
        }
        let mut bound = f64::INFINITY;
        let mut f = |i: usize, bound: &mut f64| {
            let n = Neighbour { index: self.index[i], distance_squared: d2(q, &self.points[i]) };
            if out.len() == k && !before(&n, &out[k - 1]) {
                return;
            }
            if out.len() == k {
                out.pop();
            }
            let at = out.partition_point(|o| before(o, &n));
            out.insert(at, n);
            if out.len() == k {
                *bound = out[k - 1].distance_squared;
            }
        };
        self.visit(q, 0, 0, self.points.len(), &mut f, &mut bound);
    }

    fn radius(&self, q: &[f64; 3], r2: f64, out: &mut Vec<Neighbour>) {
        out.clear();
        let mut bound = r2;
        let mut f = |i: usize, _: &mut f64| {
            let d = d2(q, &self.points[i]);
            if d <= r2 {
                out.push(Neighbour { index: self.index[i], distance_squared: d });
            }
        };
        self.visit(q, 0, 0, self.points.len(), &mut f, &mut bound);
        out.sort_by(|a, b| {
            a.distance_squared.total_cmp(&b.distance_squared).then(a.index.cmp(&b.index))
        });
    }
}

#[inline]
fn before(a: &Neighbour, b: &Neighbour) -> bool {
    (a.distance_squared, a.index) < (b.distance_squared, b.index)
}

#[inline]
fn d2(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    let (x, y, z) = (a[0] - b[0], a[1] - b[1], a[2] - b[2]);
    x * x + y * y + z * z
}

/// Squared distance from `q` to the box `[lo, hi]` (zero inside).
#[inline]
fn box_d2(q: &[f64; 3], lo: &[f32; 3], hi: &[f32; 3]) -> f64 {
    let c = |k: usize| {
        let t = (f64::from(lo[k]) - q[k]).max(q[k] - f64::from(hi[k]));
        if t > 0.0 { t * t } else { 0.0 }
    };
    c(0) + c(1) + c(2)
}

/// The largest `f32` not above `v`, and the least not below it.
fn f32_down(v: f64) -> f32 {
    let f = v as f32;
    if f64::from(f) <= v { f } else { next_f32(f, false) }
}

fn f32_up(v: f64) -> f32 {
    let f = v as f32;
    if f64::from(f) >= v { f } else { next_f32(f, true) }
}

/// The neighbouring `f32` of a finite `f` upwards or downwards.
fn next_f32(f: f32, up: bool) -> f32 {
    if f == 0.0 {
        let tiny = f32::from_bits(1);
        return if up { tiny } else { -tiny };
    }
    let bits = f.to_bits();
    f32::from_bits(if (f > 0.0) == up { bits + 1 } else { bits - 1 })
}

/// Fills `nodes` with the children's boxes below `node` (points in tree order); returns the box
/// of `lo..hi`.
fn bound_boxes(
    points: &[[f64; 3]],
    node: usize,
    lo: usize,
    hi: usize,
    nodes: &mut [Node],
) -> ([f64; 3], [f64; 3]) {
    if hi - lo <= LEAF {
        let mut b = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
        for p in &points[lo..hi] {
            for k in 0..3 {
                b.0[k] = b.0[k].min(p[k]);
                b.1[k] = b.1[k].max(p[k]);
            }
        }
        return b;
    }
    let mid = (lo + hi) / 2;
    let l = bound_boxes(points, 2 * node + 1, lo, mid, nodes);
    let r = bound_boxes(points, 2 * node + 2, mid, hi, nodes);
    let nd = &mut nodes[node];
    for (c, b) in [l, r].iter().enumerate() {
        nd.lo[c] = b.0.map(f32_down);
        nd.hi[c] = b.1.map(f32_up);
    }
    (std::array::from_fn(|k| l.0[k].min(r.0[k])), std::array::from_fn(|k| l.1[k].max(r.1[k])))
}

/// Subtrees at least this large are built in parallel.
const PARALLEL_BUILD: usize = 8192;

/// Orders `order` as the tree's storage: the middle splits the range along the axis of largest
/// extent at the median, recursively down to leaves of at most `LEAF` points.
fn build(points: &[Point3<f64>], order: &mut [u32]) {
    if order.len() <= LEAF {
        return;
    }
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for &i in order.iter() {
        let p = points[i as usize];
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    let axis = (0..3).max_by(|&a, &b| (hi[a] - lo[a]).total_cmp(&(hi[b] - lo[b]))).unwrap_or(0);
    let mid = order.len() / 2;
    // Order by coordinate then index, so the tree does not depend on the input's tie order.
    order.select_nth_unstable_by(mid, |&a, &b| {
        points[a as usize][axis].total_cmp(&points[b as usize][axis]).then(a.cmp(&b))
    });
    let (l, r) = order.split_at_mut(mid);
    if l.len() >= PARALLEL_BUILD {
        rayon::join(|| build(points, l), || build(points, r));
    } else {
        build(points, l);
        build(points, r);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn brute(points: &[Point3<f64>], q: &Point3<f64>) -> Vec<Neighbour> {
        let mut all: Vec<Neighbour> = points
            .iter()
            .enumerate()
            .map(|(i, p)| Neighbour { index: i as u32, distance_squared: (p - q).norm_squared() })
            .collect();
        all.sort_by(|a, b| {
            a.distance_squared.total_cmp(&b.distance_squared).then(a.index.cmp(&b.index))
        });
        all
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]
        #[test]
        fn knn_and_radius_match_brute_force(
            coords in proptest::collection::vec(-1.0f64..1.0, 3..1500),
            q in proptest::collection::vec(-1.2f64..1.2, 3),
            k in 1usize..20,
            r in 0.0f64..0.8,
        ) {
            // Rounded coordinates make many exact ties.
            let pts: Vec<_> = coords.chunks_exact(3).map(|c| Point3::new((c[0] * 8.0).round(), (c[1] * 8.0).round(), c[2])).collect();
            let q = Point3::new(q[0] * 8.0, q[1] * 8.0, q[2]);
            let tree = KdTree::new(&pts).unwrap_or_else(|e| panic!("{e}"));
            let b = brute(&pts, &q);
            let got = tree.k_nearest(&q, k).unwrap_or_else(|e| panic!("{e}"));
            prop_assert_eq!(&got[..], &b[..k.min(b.len())]);
            prop_assert_eq!(tree.nearest(&q, None).unwrap_or_else(|e| panic!("{e}")), Some(b[0]));
            let mut buf = vec![b[0]; 3];
            tree.k_nearest_with(&q, k, &mut buf).unwrap_or_else(|e| panic!("{e}"));
            prop_assert_eq!(&buf[..], &got[..]);
            let lists = tree.k_nearest_lists(&[q, q], k).unwrap_or_else(|e| panic!("{e}"));
            prop_assert_eq!(&lists[1][..], &got[..]);
            let rr = r * 8.0;
            let within = tree.in_radius(&q, rr).unwrap_or_else(|e| panic!("{e}"));
            let expect: Vec<_> = b.iter().copied().filter(|n| n.distance_squared <= rr * rr).collect();
            let lists = tree.in_radius_lists(&[q], rr).unwrap_or_else(|e| panic!("{e}"));
            prop_assert_eq!(&lists[0], &expect);
            let one = tree.nearest(&q, Some(rr)).unwrap_or_else(|e| panic!("{e}"));
            prop_assert_eq!(one, expect.first().copied());
            let slot = tree.nearest_slot(&q, Some(rr)).unwrap_or_else(|e| panic!("{e}"));
            prop_assert_eq!(slot.map(|(s, d)| (tree.slot_order()[s], d)), one.map(|n| (n.index, n.distance_squared)));
            prop_assert_eq!(within, expect);
        }
    }

    #[test]
    fn boxes_round_outwards() {
        for v in [0.1, -0.1, 1.0 / 3.0, -7.3e-12, 3.0e38, 0.0, 1.0, f64::MIN_POSITIVE] {
            let (lo, hi) = (f32_down(v), f32_up(v));
            assert!(f64::from(lo) <= v && v <= f64::from(hi), "{v}: {lo} {hi}");
            assert!(hi.to_bits().abs_diff(lo.to_bits()) <= 2 || (lo < 0.0) != (hi < 0.0));
        }
        assert_eq!((f32_down(0.5), f32_up(0.5)), (0.5, 0.5));
    }

    /// A surface-like set large enough for the parallel build, queried off the surface (where
    /// loose cells would be searched widely) and on it, against brute force.
    #[test]
    fn large_set_matches_brute_force() {
        let pts: Vec<_> = (0..20_000)
            .map(|i| {
                let (u, v) = (f64::from(i % 200) / 200.0, f64::from(i / 200) / 100.0);
                let (t, p) = (u * std::f64::consts::TAU, v * std::f64::consts::PI);
                Point3::new(t.cos() * p.sin(), t.sin() * p.sin(), p.cos() * 0.5)
            })
            .collect();
        let tree = KdTree::new(&pts).unwrap_or_else(|e| panic!("{e}"));
        for j in 0..200 {
            let s = f64::from(j);
            let q = Point3::new((s * 0.37).sin() * 1.3, (s * 0.71).cos() * 0.4, (s * 0.13).sin());
            let b = brute(&pts, &q);
            assert_eq!(tree.nearest(&q, None).unwrap_or_else(|e| panic!("{e}")), Some(b[0]));
            let got = tree.k_nearest(&q, 7).unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(&got[..], &b[..7]);
        }
    }

    #[test]
    fn bad_input() {
        assert!(matches!(KdTree::new(&[]), Err(MeshError::EmptyPointSet)));
        let nan = [Point3::new(0.0, f64::NAN, 0.0)];
        assert!(matches!(KdTree::new(&nan), Err(MeshError::NonFiniteQuery { index: 0 })));
        let tree = KdTree::new(&[Point3::origin()]).unwrap_or_else(|e| panic!("{e}"));
        assert!(matches!(tree.nearest(&nan[0], None), Err(MeshError::NonFiniteQuery { index: 0 })));
        let o = Point3::origin();
        assert!(matches!(tree.nearest(&o, Some(-1.0)), Err(MeshError::InvalidParameter { .. })));
        assert!(matches!(
            tree.nearest_slot(&o, Some(f64::NAN)),
            Err(MeshError::InvalidParameter { .. })
        ));
    }
}
