//! A binary bounding-volume hierarchy over primitives, split at the median centroid along the
//! longest axis, stored in depth-first pre-order (the left child follows its parent).
//!
//! Both winding-number hierarchies use it: the exact one stores boundary caps per node, the fast
//! one multipole expansions. Primitives are reordered so that every node owns a contiguous range.

/// One node: its box, its primitive range in [`Bvh::order`] and its right child.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Node {
    /// Lower corner of the box of the node's primitives.
    pub lo: [f64; 3],
    /// Upper corner.
    pub hi: [f64; 3],
    /// First primitive (index into `order`).
    pub start: u32,
    /// One past the last primitive.
    pub end: u32,
    /// Index of the right child; `0` for a leaf (the root is never a child). The left child is
    /// the next node.
    pub right: u32,
}

impl Node {
    /// True when the node has no children.
    #[inline(always)]
    pub fn is_leaf(&self) -> bool {
        self.right == 0
    }

    /// True when `q` is outside the box enlarged by `margin` on every side.
    #[inline(always)]
    pub fn excludes(&self, q: [f64; 3], margin: f64) -> bool {
        q[0] < self.lo[0] - margin
            || q[0] > self.hi[0] + margin
            || q[1] < self.lo[1] - margin
            || q[1] > self.hi[1] + margin
            || q[2] < self.lo[2] - margin
            || q[2] > self.hi[2] + margin
    }
}

/// The hierarchy: nodes (root first) and the primitive permutation.
#[derive(Clone, Debug)]
pub(crate) struct Bvh {
    /// Nodes in depth-first pre-order.
    pub nodes: Vec<Node>,
    /// `order[i]` is the original index of the `i`-th primitive in tree order.
    pub order: Vec<u32>,
}

/// Deepest tree the builder makes; traversal stacks are sized from it.
pub(crate) const MAX_DEPTH: usize = 60;

/// Subtrees with at least this many primitives build their two children in parallel.
const PARALLEL_FROM: usize = 4096;

impl Bvh {
    /// Builds the tree over primitives with boxes `lo[i]..hi[i]` and centroids `centroid[i]`,
    /// with at most `leaf_size` primitives per leaf. Needs at least one primitive.
    ///
    /// The shape of the tree depends on the primitive count alone (median splits), so every
    /// subtree's place in the pre-order array is known before it is built: the two halves of a
    /// large node are built in parallel, each into its own slice, and the result is the same for
    /// any thread count.
    pub(crate) fn build(
        lo: &[[f64; 3]],
        hi: &[[f64; 3]],
        centroid: &[[f64; 3]],
        leaf_size: usize,
    ) -> Self {
        let n = centroid.len();
        let input = Input { lo, hi, centroid, leaf_size: leaf_size.max(1) };
        let empty = Node { lo: [0.0; 3], hi: [0.0; 3], start: 0, end: 0, right: 0 };
        let mut nodes = vec![empty; input.count(n, 0)];
        let mut order: Vec<u32> = (0..n as u32).collect();
        input.fill(&mut nodes, 0, &mut order, 0, 0);
        Bvh { nodes, order }
    }
}

impl Input<'_> {
    /// Nodes of the subtree over `n` primitives at `depth`.
    fn count(&self, n: usize, depth: usize) -> usize {
        if n <= self.leaf_size || depth + 1 >= MAX_DEPTH {
            1
        } else {
            1 + self.count(n / 2, depth + 1) + self.count(n - n / 2, depth + 1)
        }
    }

    /// Builds the subtree over `order` (primitives `offset..` in tree order) into `nodes`, whose
    /// first element gets index `index` in the whole tree.
    fn fill(
        &self,
        nodes: &mut [Node],
        index: usize,
        order: &mut [u32],
        offset: usize,
        depth: usize,
    ) {
        let n = order.len();
        let mut node = Node {
            lo: [f64::INFINITY; 3],
            hi: [f64::NEG_INFINITY; 3],
            start: offset as u32,
            end: (offset + n) as u32,
            right: 0,
        };
        let mut clo = [f64::INFINITY; 3];
        let mut chi = [f64::NEG_INFINITY; 3];
        for &p in order.iter() {
            let p = p as usize;
            for d in 0..3 {
                node.lo[d] = node.lo[d].min(self.lo[p][d]);
                node.hi[d] = node.hi[d].max(self.hi[p][d]);
                clo[d] = clo[d].min(self.centroid[p][d]);
                chi[d] = chi[d].max(self.centroid[p][d]);
            }
        }
        if n <= self.leaf_size || depth + 1 >= MAX_DEPTH {
            nodes[0] = node;
            return;
        }
        let extent = [chi[0] - clo[0], chi[1] - clo[1], chi[2] - clo[2]];
        let axis = if extent[0] >= extent[1] && extent[0] >= extent[2] {
            0
        } else if extent[1] >= extent[2] {
            1
        } else {
            2
        };
        let mid = n / 2;
        // Ties broken by index, so the tree does not depend on the unstable selection's whims.
        order.select_nth_unstable_by(mid, |&a, &b| {
            self.centroid[a as usize][axis]
                .total_cmp(&self.centroid[b as usize][axis])
                .then(a.cmp(&b))
        });
        let left_nodes = self.count(mid, depth + 1);
        node.right = (index + 1 + left_nodes) as u32;
        nodes[0] = node;
        let (ln, rn) = nodes[1..].split_at_mut(left_nodes);
        let (lo, ro) = order.split_at_mut(mid);
        let mut left = move || self.fill(ln, index + 1, lo, offset, depth + 1);
        let mut right = move || self.fill(rn, index + 1 + left_nodes, ro, offset + mid, depth + 1);
        if n >= PARALLEL_FROM {
            rayon::join(left, right);
        } else {
            left();
            right();
        }
    }
}

/// The primitives' boxes and centroids, and the leaf size.
struct Input<'a> {
    lo: &'a [[f64; 3]],
    hi: &'a [[f64; 3]],
    centroid: &'a [[f64; 3]],
    leaf_size: usize,
}

/// Lower corners, upper corners and centroids.
pub(crate) type TriangleBoxes = (Vec<[f64; 3]>, Vec<[f64; 3]>, Vec<[f64; 3]>);

/// Boxes and centroids of triangles, for [`Bvh::build`].
pub(crate) fn triangle_boxes(
    positions: &[nalgebra::Point3<f64>],
    faces: &[[u32; 3]],
) -> TriangleBoxes {
    let mut lo = Vec::with_capacity(faces.len());
    let mut hi = Vec::with_capacity(faces.len());
    let mut cen = Vec::with_capacity(faces.len());
    for f in faces {
        let p = f.map(|v| positions[v as usize]);
        let mut l = [f64::INFINITY; 3];
        let mut h = [f64::NEG_INFINITY; 3];
        let mut c = [0.0; 3];
        for v in &p {
            for d in 0..3 {
                l[d] = l[d].min(v[d]);
                h[d] = h[d].max(v[d]);
                c[d] += v[d] / 3.0;
            }
        }
        lo.push(l);
        hi.push(h);
        cen.push(c);
    }
    (lo, hi, cen)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_primitive_in_exactly_one_leaf_and_boxes_nest() {
        // Large enough for the parallel split.
        let pts: Vec<[f64; 3]> = (0..3 * PARALLEL_FROM)
            .map(|i| [(i * 37 % 101) as f64, (i * 11 % 53) as f64, (i % 7) as f64])
            .collect();
        let bvh = Bvh::build(&pts, &pts, &pts, 4);
        let mut seen = vec![0; pts.len()];
        for (i, n) in bvh.nodes.iter().enumerate() {
            if n.is_leaf() {
                assert!(n.end - n.start <= 4);
                for &p in &bvh.order[n.start as usize..n.end as usize] {
                    seen[p as usize] += 1;
                }
            } else {
                let (l, r) = (&bvh.nodes[i + 1], &bvh.nodes[n.right as usize]);
                assert_eq!((l.start, l.end, r.start, r.end), (n.start, l.end, l.end, n.end));
                for d in 0..3 {
                    assert!(n.lo[d] <= l.lo[d] && n.lo[d] <= r.lo[d]);
                    assert!(n.hi[d] >= l.hi[d] && n.hi[d] >= r.hi[d]);
                }
            }
            for &p in &bvh.order[n.start as usize..n.end as usize] {
                let p = pts[p as usize];
                assert!(!n.excludes(p, 0.0));
            }
        }
        assert!(seen.iter().all(|&s| s == 1));
    }

    #[test]
    fn the_same_tree_for_any_thread_count() {
        let pts: Vec<[f64; 3]> = (0..5 * PARALLEL_FROM)
            .map(|i| [(i * 7919 % 10007) as f64, (i * 31 % 97) as f64, (i % 13) as f64])
            .collect();
        let key = |b: &Bvh| {
            let nodes: Vec<_> =
                b.nodes.iter().map(|n| (n.lo, n.hi, n.start, n.end, n.right)).collect();
            (nodes, b.order.clone())
        };
        let with = |threads| {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("pool");
            pool.install(|| key(&Bvh::build(&pts, &pts, &pts, 8)))
        };
        assert_eq!(with(1), with(3));
    }
}
