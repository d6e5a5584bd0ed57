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

impl Bvh {
    /// Builds the tree over primitives with boxes `lo[i]..hi[i]` and centroids `centroid[i]`,
    /// with at most `leaf_size` primitives per leaf. Needs at least one primitive.
    pub(crate) fn build(
        lo: &[[f64; 3]],
        hi: &[[f64; 3]],
        centroid: &[[f64; 3]],
        leaf_size: usize,
    ) -> Self {
        let n = centroid.len();
        let mut bvh = Bvh {
            nodes: Vec::with_capacity(2 * n / leaf_size.max(1) + 1),
            order: (0..n as u32).collect(),
        };
        let input = Input { lo, hi, centroid, leaf_size: leaf_size.max(1) };
        bvh.split(&input, 0, n, 0);
        bvh
    }

    fn split(&mut self, input: &Input<'_>, start: usize, end: usize, depth: usize) -> usize {
        let mut node = Node {
            lo: [f64::INFINITY; 3],
            hi: [f64::NEG_INFINITY; 3],
            start: start as u32,
            end: end as u32,
            right: 0,
        };
        let mut clo = [f64::INFINITY; 3];
        let mut chi = [f64::NEG_INFINITY; 3];
        for &p in &self.order[start..end] {
            let p = p as usize;
            for d in 0..3 {
                node.lo[d] = node.lo[d].min(input.lo[p][d]);
                node.hi[d] = node.hi[d].max(input.hi[p][d]);
                clo[d] = clo[d].min(input.centroid[p][d]);
                chi[d] = chi[d].max(input.centroid[p][d]);
            }
        }
        let index = self.nodes.len();
        self.nodes.push(node);
        if end - start <= input.leaf_size || depth + 1 >= MAX_DEPTH {
            return index;
        }
        let extent = [chi[0] - clo[0], chi[1] - clo[1], chi[2] - clo[2]];
        let axis = if extent[0] >= extent[1] && extent[0] >= extent[2] {
            0
        } else if extent[1] >= extent[2] {
            1
        } else {
            2
        };
        let mid = start + (end - start) / 2;
        // Ties broken by index, so the tree does not depend on the unstable selection's whims.
        self.order[start..end].select_nth_unstable_by(mid - start, |&a, &b| {
            input.centroid[a as usize][axis]
                .total_cmp(&input.centroid[b as usize][axis])
                .then(a.cmp(&b))
        });
        self.split(input, start, mid, depth + 1);
        let right = self.split(input, mid, end, depth + 1);
        self.nodes[index].right = right as u32;
        index
    }
}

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
        let pts: Vec<[f64; 3]> = (0..1000)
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
}
