//! A bounding-volume hierarchy over triangles: binned SAH, one flat node array, built in parallel.
//!
//! Layout: nodes are stored depth first. An internal node's left child is the next node; its right
//! child is `skip` nodes further on (stored relative, so that subtrees built in parallel are
//! concatenated without fixing indices). A leaf lists `count` entries of the permuted triangle
//! index array starting at `first`.
//!
//! Bounds are stored as `f32`, rounded outward, so a node is 32 bytes. With SAH leaves of one to
//! eight triangles the tree costs about 40 bytes per triangle (node array plus the `u32`
//! permutation), inside the 64 bytes per triangle budget; `Bvh::memory_bytes` reports it and a
//! test checks it. Queries work in `f64`; the outward rounding keeps them conservative.
//!
//! Build: every node bins triangle centroids into [`BINS`] buckets along each axis and takes the
//! split of least surface-area cost (MacDonald and Booth 1990; binning after Wald 2007). Subtrees
//! above [`PAR_THRESHOLD`] triangles are built with `rayon::join`. The result does not depend on
//! the thread count: every decision is a function of the node's triangles only.
//!
//! [`Split::Median`] builds the other tree the workspace needs: median splits along the longest
//! centroid extent, a balanced tree at most [`MEDIAN_MAX_DEPTH`] deep. The winding numbers of
//! `meridian-inside-outside` walk it with packets of queries on fixed-size stacks and keep one
//! expansion (or boundary cap) per node, which [`Bvh::flat_nodes`] serves: every node's exact
//! `f64` box, its contiguous range of the permutation and its right child. SAH's leaner trees
//! answer rays and closest points faster; a balanced tree with leaves of a chosen size is what a
//! per-node far field wants (its cost is per node, its accuracy is per leaf).

use nalgebra::Point3;
use rayon::prelude::*;

use crate::mesh::TriMesh;

/// Number of SAH bins per axis.
pub const BINS: usize = 16;
/// Largest leaf the SAH may choose.
pub const MAX_LEAF: usize = 8;
/// Subtrees with more triangles than this are built in parallel.
pub const PAR_THRESHOLD: usize = 4096;
/// Deepest tree [`Split::Median`] builds (a leaf this deep keeps all its primitives): traversal
/// stacks of median trees are sized from it.
pub const MEDIAN_MAX_DEPTH: usize = 60;

/// How a node's primitives are split between its children.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Split {
    /// Binned surface-area heuristic, leaves of one to [`MAX_LEAF`] primitives: the tree of ray
    /// casting and closest points.
    #[default]
    Sah,
    /// At the median centroid along the longest centroid extent (ties by index), until a node has
    /// at most `leaf_size` primitives (`0` counts as `1`): a balanced tree, at most
    /// [`MEDIAN_MAX_DEPTH`] deep, whose shape depends on the primitive count alone.
    Median {
        /// Most primitives per leaf.
        leaf_size: usize,
    },
}

/// A node as the per-node algorithms read it ([`Bvh::flat_nodes`]): its exact box, its range of
/// [`Bvh::primitives`] and its right child.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlatNode {
    /// The smallest box holding the node's primitives' boxes (exact, not rounded to `f32`).
    pub bounds: Aabb,
    /// First entry of [`Bvh::primitives`] under the node.
    pub start: u32,
    /// One past the last entry under the node.
    pub end: u32,
    /// Index of the right child, `0` for a leaf (the root is nobody's child); the left child of
    /// an internal node is the next node.
    pub right: u32,
}

impl FlatNode {
    /// True for a leaf.
    #[inline(always)]
    pub fn is_leaf(&self) -> bool {
        self.right == 0
    }
}

/// An axis-aligned box in `f64`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    /// Lower corner.
    pub min: [f64; 3],
    /// Upper corner.
    pub max: [f64; 3],
}

impl Aabb {
    /// The empty box (grows from nothing).
    pub const EMPTY: Aabb = Aabb { min: [f64::INFINITY; 3], max: [f64::NEG_INFINITY; 3] };

    /// Smallest box holding `self` and `p`.
    #[inline]
    pub fn grow_point(&mut self, p: &[f64; 3]) {
        for k in 0..3 {
            self.min[k] = self.min[k].min(p[k]);
            self.max[k] = self.max[k].max(p[k]);
        }
    }

    /// Smallest box holding `self` and `o`.
    #[inline]
    pub fn grow(&mut self, o: &Aabb) {
        for k in 0..3 {
            self.min[k] = self.min[k].min(o.min[k]);
            self.max[k] = self.max[k].max(o.max[k]);
        }
    }

    /// Half the surface area (the SAH only needs ratios); 0 for an empty box.
    #[inline]
    pub fn half_area(&self) -> f64 {
        let d = [self.max[0] - self.min[0], self.max[1] - self.min[1], self.max[2] - self.min[2]];
        if d[0] < 0.0 { 0.0 } else { d[0] * d[1] + d[1] * d[2] + d[2] * d[0] }
    }

    /// Squared distance from `p` to the box (0 inside).
    #[inline]
    pub fn distance_squared(&self, p: &[f64; 3]) -> f64 {
        let mut d2 = 0.0;
        for k in 0..3 {
            let d = (self.min[k] - p[k]).max(p[k] - self.max[k]).max(0.0);
            d2 += d * d;
        }
        d2
    }
}

/// One node: `f32` bounds rounded outward, then either a leaf (`count > 0`: triangles
/// `first..first + count` of the permutation) or an internal node (`count == 0`: left child is
/// the next node, right child `first` nodes further on).
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C)]
pub struct Node {
    min: [f32; 3],
    max: [f32; 3],
    first: u32,
    count: u32,
}

impl Node {
    /// The node's box in `f64` (contains every triangle below it).
    #[inline]
    pub fn bounds(&self) -> Aabb {
        Aabb {
            min: [self.min[0] as f64, self.min[1] as f64, self.min[2] as f64],
            max: [self.max[0] as f64, self.max[1] as f64, self.max[2] as f64],
        }
    }

    /// The node's `f32` box as (lower, upper) corners.
    #[inline]
    pub fn bounds_f32(&self) -> ([f32; 3], [f32; 3]) {
        (self.min, self.max)
    }

    /// True for a leaf.
    #[inline]
    pub fn is_leaf(&self) -> bool {
        self.count > 0
    }

    /// Range of the permutation array a leaf covers (empty for internal nodes).
    #[inline]
    pub fn leaf_range(&self) -> std::ops::Range<usize> {
        if self.count > 0 { self.first as usize..(self.first + self.count) as usize } else { 0..0 }
    }

    /// Index of the right child of the internal node stored at `index`.
    #[inline]
    pub fn right_child(&self, index: usize) -> usize {
        index + self.first as usize
    }

    fn new(b: &Aabb, first: u32, count: u32) -> Self {
        Node { min: b.min.map(round_down), max: b.max.map(round_up), first, count }
    }
}

/// Largest `f32` not above `x`.
pub(crate) fn round_down(x: f64) -> f32 {
    let y = x as f32;
    if (y as f64) <= x { y } else { step_f32(y, false) }
}

/// Smallest `f32` not below `x`.
pub(crate) fn round_up(x: f64) -> f32 {
    let y = x as f32;
    if (y as f64) >= x { y } else { step_f32(y, true) }
}

/// The adjacent `f32` towards +∞ (`up`) or −∞, for finite `y` (what `f32::next_up` does, which is
/// newer than our minimum Rust version).
fn step_f32(y: f32, up: bool) -> f32 {
    if y == 0.0 {
        let tiny = f32::from_bits(1);
        return if up { tiny } else { -tiny };
    }
    let bits = y.to_bits();
    let away_from_zero = (y > 0.0) == up;
    f32::from_bits(if away_from_zero { bits + 1 } else { bits - 1 })
}

/// A BVH over the triangles of one mesh. It stores no geometry: queries take the mesh again
/// (the owners in this module, e.g. the closest-point queries, keep both together).
#[derive(Clone, Debug, PartialEq)]
pub struct Bvh {
    nodes: Vec<Node>,
    prims: Vec<u32>,
}

/// A primitive during the build: its box, the point SAH bins, its index. The build partitions
/// these records themselves (not indices into them), so every pass over a node's primitives reads
/// memory in order instead of gathering from the whole mesh.
#[derive(Clone, Copy)]
struct PrimRef {
    bounds: Aabb,
    centroid: [f64; 3],
    id: u32,
}

impl Bvh {
    /// Builds the tree over every face of `mesh`.
    ///
    /// ```
    /// use meridian_mesh_core::{shapes, spatial::Bvh};
    /// let mesh = shapes::icosphere(3)?;
    /// let bvh = Bvh::build(&mesh);
    /// assert!(bvh.memory_bytes() <= 64 * mesh.n_faces());
    /// # Ok::<(), meridian_mesh_core::MeshError>(())
    /// ```
    pub fn build(mesh: &TriMesh) -> Self {
        Self::build_with(mesh, Split::Sah)
    }

    /// Builds the tree over every face of `mesh` with the given split rule; the triangles'
    /// boxes are [`triangle_bounds`].
    ///
    /// ```
    /// use meridian_mesh_core::{shapes, spatial::bvh::{Bvh, Split}};
    /// let mesh = shapes::icosphere(3)?;
    /// let bvh = Bvh::build_with(&mesh, Split::Median { leaf_size: 8 });
    /// let nodes = bvh.flat_nodes(&meridian_mesh_core::spatial::bvh::triangle_bounds(&mesh).0);
    /// assert_eq!((nodes[0].start, nodes[0].end), (0, mesh.n_faces() as u32));
    /// assert!(nodes.iter().all(|n| !n.is_leaf() || n.end - n.start <= 8));
    /// # Ok::<(), meridian_mesh_core::MeshError>(())
    /// ```
    pub fn build_with(mesh: &TriMesh, split: Split) -> Self {
        let (bounds, centroids) = triangle_bounds(mesh);
        Self::from_bounds_with(&bounds, &centroids, split)
    }

    /// Builds the tree over arbitrary primitives given their boxes and reference points (the
    /// centroids that SAH bins). `bounds.len()` must equal `centroids.len()` and be non-zero.
    ///
    /// # Panics
    /// When the lengths differ or are zero (a contract between our modules).
    #[track_caller]
    pub fn from_bounds(bounds: &[Aabb], centroids: &[[f64; 3]]) -> Self {
        Self::from_bounds_with(bounds, centroids, Split::Sah)
    }

    /// [`Bvh::from_bounds`] with the given split rule.
    ///
    /// # Panics
    /// When the lengths differ or are zero (a contract between our modules).
    #[track_caller]
    pub fn from_bounds_with(bounds: &[Aabb], centroids: &[[f64; 3]], split: Split) -> Self {
        assert!(
            !bounds.is_empty() && bounds.len() == centroids.len(),
            "Bvh::from_bounds: bad input"
        );
        let mut refs: Vec<PrimRef> = bounds
            .par_iter()
            .zip(centroids.par_iter())
            .enumerate()
            .map(|(i, (b, c))| PrimRef { bounds: *b, centroid: *c, id: i as u32 })
            .collect();
        let nodes = match split {
            Split::Sah => build_node(&mut refs, 0),
            Split::Median { leaf_size } => {
                let median = Median { leaf_size: leaf_size.max(1) };
                let empty = Node { min: [0.0; 3], max: [0.0; 3], first: 0, count: 0 };
                let mut nodes = vec![empty; median.count(refs.len(), 0)];
                median.fill(&mut refs, &mut nodes, 0, 0);
                nodes
            }
        };
        let prims = refs.iter().map(|r| r.id).collect();
        Bvh { nodes, prims }
    }

    /// The node array, root first.
    pub fn nodes(&self) -> &[Node] {
        &self.nodes
    }

    /// The permutation of primitive (face) indices that leaves point into.
    pub fn primitives(&self) -> &[u32] {
        &self.prims
    }

    /// Bytes held by the tree beyond the mesh: nodes plus the permutation.
    pub fn memory_bytes(&self) -> usize {
        self.nodes.len() * std::mem::size_of::<Node>()
            + self.prims.len() * std::mem::size_of::<u32>()
    }

    /// Box of everything in the tree.
    pub fn bounds(&self) -> Aabb {
        self.nodes[0].bounds()
    }

    /// Every node with its exact box, its range of [`Bvh::primitives`] and its right child, in
    /// the order of [`Bvh::nodes`]. `bounds` are the primitives' boxes the tree was built from
    /// (indexed by primitive); the node boxes are their unions, in `f64`, where [`Node::bounds`]
    /// is rounded outward to `f32`. Every node's primitives are contiguous in the permutation
    /// (the builders partition it in place), leaves and internal nodes alike.
    ///
    /// # Panics
    /// When `bounds` is shorter than the primitive count (a contract between our modules).
    pub fn flat_nodes(&self, bounds: &[Aabb]) -> Vec<FlatNode> {
        let mut out =
            vec![FlatNode { bounds: Aabb::EMPTY, start: 0, end: 0, right: 0 }; self.nodes.len()];
        // Children follow their parent, so a reverse sweep meets them first.
        for i in (0..self.nodes.len()).rev() {
            let node = &self.nodes[i];
            out[i] = if node.is_leaf() {
                let range = node.leaf_range();
                let mut b = Aabb::EMPTY;
                for &p in &self.prims[range.clone()] {
                    b.grow(&bounds[p as usize]);
                }
                FlatNode { bounds: b, start: range.start as u32, end: range.end as u32, right: 0 }
            } else {
                let right = node.right_child(i);
                let (l, r) = (&out[i + 1], &out[right]);
                let mut b = l.bounds;
                b.grow(&r.bounds);
                FlatNode { bounds: b, start: l.start, end: r.end, right: right as u32 }
            };
        }
        out
    }
}

/// Every face's box and the box's centre (the point the builders split by), in parallel.
pub fn triangle_bounds(mesh: &TriMesh) -> (Vec<Aabb>, Vec<[f64; 3]>) {
    (0..mesh.n_faces())
        .into_par_iter()
        .map(|f| {
            let mut b = Aabb::EMPTY;
            for p in mesh.triangle(f) {
                b.grow_point(&[p.x, p.y, p.z]);
            }
            let c = [
                0.5 * (b.min[0] + b.max[0]),
                0.5 * (b.min[1] + b.max[1]),
                0.5 * (b.min[2] + b.max[2]),
            ];
            (b, c)
        })
        .unzip()
}

/// The box of some primitives and the box of their centroids; large runs in parallel chunks
/// (merging boxes is exact, so the result is the serial one).
fn span(refs: &[PrimRef]) -> (Aabb, Aabb) {
    let serial = |refs: &[PrimRef]| {
        let mut bounds = Aabb::EMPTY;
        let mut cbounds = Aabb::EMPTY;
        for r in refs {
            bounds.grow(&r.bounds);
            cbounds.grow_point(&r.centroid);
        }
        (bounds, cbounds)
    };
    if refs.len() > PAR_BIN {
        refs.par_chunks(PAR_BIN / 4).map(serial).reduce(
            || (Aabb::EMPTY, Aabb::EMPTY),
            |(mut a, mut b), (c, d)| {
                a.grow(&c);
                b.grow(&d);
                (a, b)
            },
        )
    } else {
        serial(refs)
    }
}

/// The median builder ([`Split::Median`]). The tree's shape depends on the primitive count
/// alone, so every subtree's place in the pre-order array is known before it is built: the two
/// halves of a large node are built in parallel, each into its own slice of the node array.
struct Median {
    leaf_size: usize,
}

impl Median {
    /// Nodes of the subtree over `n` primitives at `depth`.
    fn count(&self, n: usize, depth: usize) -> usize {
        if n <= self.leaf_size || depth + 1 >= MEDIAN_MAX_DEPTH {
            1
        } else {
            1 + self.count(n / 2, depth + 1) + self.count(n - n / 2, depth + 1)
        }
    }

    /// Builds the subtree over `refs` (entries `offset..` of the permutation) into `nodes`.
    fn fill(&self, refs: &mut [PrimRef], nodes: &mut [Node], offset: usize, depth: usize) {
        let n = refs.len();
        let (bounds, cb) = span(refs);
        if n <= self.leaf_size || depth + 1 >= MEDIAN_MAX_DEPTH {
            nodes[0] = Node::new(&bounds, offset as u32, n as u32);
            return;
        }
        let extent = [0, 1, 2].map(|a| cb.max[a] - cb.min[a]);
        let axis = if extent[0] >= extent[1] && extent[0] >= extent[2] {
            0
        } else if extent[1] >= extent[2] {
            1
        } else {
            2
        };
        let mid = n / 2;
        // Ties broken by index, so the tree does not depend on the unstable selection's whims.
        refs.select_nth_unstable_by(mid, |a, b| {
            a.centroid[axis].total_cmp(&b.centroid[axis]).then(a.id.cmp(&b.id))
        });
        let left_nodes = self.count(mid, depth + 1);
        nodes[0] = Node::new(&bounds, (1 + left_nodes) as u32, 0);
        let (ln, rn) = nodes[1..].split_at_mut(left_nodes);
        let (lo, hi) = refs.split_at_mut(mid);
        let mut left = move || self.fill(lo, ln, offset, depth + 1);
        let mut right = move || self.fill(hi, rn, offset + mid, depth + 1);
        if n > PAR_THRESHOLD {
            rayon::join(left, right);
        } else {
            left();
            right();
        }
    }
}

/// Builds the subtree of `refs` (which start at `offset` in the full permutation) and returns
/// its nodes, depth first.
fn build_node(refs: &mut [PrimRef], offset: usize) -> Vec<Node> {
    let mut out = Vec::with_capacity(2 * refs.len() / 3 + 1);
    build_into(refs, offset, &mut out);
    out
}

fn build_into(refs: &mut [PrimRef], offset: usize, out: &mut Vec<Node>) {
    let n = refs.len();
    let (bounds, cbounds) = span(refs);
    let leaf = |out: &mut Vec<Node>| out.push(Node::new(&bounds, offset as u32, n as u32));
    if n <= 2 {
        return leaf(out);
    }
    let mid = match sah_split(refs, &bounds, &cbounds) {
        Some(mid) => mid,
        None if n <= MAX_LEAF => return leaf(out),
        // Every centroid in one bin (coincident triangles) and too many for one leaf: split by
        // index, which keeps leaves small and the build finite.
        None => n / 2,
    };
    let me = out.len();
    out.push(Node::new(&bounds, 0, 0));
    let (lo, hi) = refs.split_at_mut(mid);
    if n > PAR_THRESHOLD {
        let (left, right) = rayon::join(|| build_node(lo, offset), || build_node(hi, offset + mid));
        out[me].first = 1 + left.len() as u32;
        out.extend_from_slice(&left);
        out.extend_from_slice(&right);
    } else {
        build_into(lo, offset, out);
        out[me].first = (out.len() - me) as u32;
        build_into(hi, offset + mid, out);
    }
}

/// Partitions `refs` by the cheapest binned SAH split and returns the split position, or `None`
/// when a leaf is cheaper (or no split separates the centroids). One pass bins all three axes.
fn sah_split(refs: &mut [PrimRef], bounds: &Aabb, cb: &Aabb) -> Option<usize> {
    let n = refs.len();
    // Cost model: traversal 1, intersection 1 per triangle, in units of the parent's area.
    let leaf_cost = n as f64;
    let extent = [0, 1, 2].map(|a| cb.max[a] - cb.min[a]);
    let scale = extent.map(|e| if e > 0.0 { BINS as f64 / e } else { 0.0 });
    // Large nodes (the top levels, which run before `rayon::join` has work to split) bin in
    // parallel chunks; merging boxes and counts is exact, so the result is the serial one.
    let Bins { boxes: bin_box, counts: bin_n } = if n > PAR_BIN {
        refs.par_chunks(PAR_BIN / 4)
            .map(|c| Bins::of(c, &cb.min, &scale))
            .reduce(Bins::empty, Bins::merge)
    } else {
        Bins::of(refs, &cb.min, &scale)
    };
    let mut best: Option<(f64, usize, usize)> = None; // (cost, axis, bin boundary)
    for axis in 0..3 {
        if extent[axis] <= 0.0 {
            continue;
        }
        let (bin_box, bin_n) = (&bin_box[axis], &bin_n[axis]);
        // Sweep from the right to get the area and count of every right part.
        let mut right_area = [0.0; BINS];
        let mut right_n = [0usize; BINS];
        let (mut acc, mut cnt) = (Aabb::EMPTY, 0);
        for b in (1..BINS).rev() {
            acc.grow(&bin_box[b]);
            cnt += bin_n[b];
            right_area[b] = acc.half_area();
            right_n[b] = cnt;
        }
        let (mut acc, mut cnt) = (Aabb::EMPTY, 0);
        for b in 1..BINS {
            acc.grow(&bin_box[b - 1]);
            cnt += bin_n[b - 1];
            if cnt == 0 || right_n[b] == 0 {
                continue;
            }
            let cost = 1.0
                + (acc.half_area() * cnt as f64 + right_area[b] * right_n[b] as f64)
                    / bounds.half_area().max(f64::MIN_POSITIVE);
            if best.is_none_or(|(c, _, _)| cost < c) {
                best = Some((cost, axis, b));
            }
        }
    }
    let (cost, axis, split) = best?;
    if cost >= leaf_cost && n <= MAX_LEAF {
        return None;
    }
    let (min, sc) = (cb.min[axis], scale[axis]);
    let mut i = 0;
    let mut j = n;
    while i < j {
        if bin_of(refs[i].centroid[axis], min, sc) < split {
            i += 1;
        } else {
            j -= 1;
            refs.swap(i, j);
        }
    }
    Some(i)
}

/// Nodes with more primitives than this bin in parallel.
const PAR_BIN: usize = 1 << 16;

/// Per axis, the box and count of every bin.
struct Bins {
    boxes: [[Aabb; BINS]; 3],
    counts: [[usize; BINS]; 3],
}

impl Bins {
    fn empty() -> Self {
        Bins { boxes: [[Aabb::EMPTY; BINS]; 3], counts: [[0; BINS]; 3] }
    }

    fn of(refs: &[PrimRef], min: &[f64; 3], scale: &[f64; 3]) -> Self {
        let mut s = Self::empty();
        for r in refs {
            for axis in 0..3 {
                let b = bin_of(r.centroid[axis], min[axis], scale[axis]);
                s.boxes[axis][b].grow(&r.bounds);
                s.counts[axis][b] += 1;
            }
        }
        s
    }

    fn merge(mut self, o: Self) -> Self {
        for axis in 0..3 {
            for b in 0..BINS {
                self.boxes[axis][b].grow(&o.boxes[axis][b]);
                self.counts[axis][b] += o.counts[axis][b];
            }
        }
        self
    }
}

#[inline]
fn bin_of(c: f64, min: f64, scale: f64) -> usize {
    (((c - min) * scale) as usize).min(BINS - 1)
}

/// Converts a point to the array form the tree's box tests use.
#[inline]
pub(crate) fn arr(p: &Point3<f64>) -> [f64; 3] {
    [p.x, p.y, p.z]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes;

    /// Every triangle appears in exactly one leaf and inside every box on its path.
    fn check_tree(mesh: &TriMesh, bvh: &Bvh) {
        let mut seen = vec![0u32; mesh.n_faces()];
        let mut stack =
            vec![(0usize, Aabb { min: [f64::NEG_INFINITY; 3], max: [f64::INFINITY; 3] })];
        while let Some((i, parent)) = stack.pop() {
            let node = &bvh.nodes()[i];
            let b = node.bounds();
            for k in 0..3 {
                assert!(b.min[k] >= parent.min[k] && b.max[k] <= parent.max[k]);
            }
            if node.is_leaf() {
                for &f in &bvh.primitives()[node.leaf_range()] {
                    seen[f as usize] += 1;
                    for p in mesh.triangle(f as usize) {
                        for k in 0..3 {
                            assert!(b.min[k] <= p[k] && p[k] <= b.max[k]);
                        }
                    }
                }
            } else {
                stack.push((i + 1, b));
                stack.push((node.right_child(i), b));
            }
        }
        assert!(seen.iter().all(|&c| c == 1));
    }

    #[test]
    fn covers_every_triangle_once() -> crate::Result<()> {
        for mesh in [shapes::icosphere(4)?, shapes::torus(1.0, 0.3, 64, 32)?] {
            let bvh = Bvh::build(&mesh);
            check_tree(&mesh, &bvh);
        }
        Ok(())
    }

    #[test]
    fn memory_within_64_bytes_per_triangle() -> crate::Result<()> {
        assert_eq!(std::mem::size_of::<Node>(), 32);
        for mesh in [shapes::icosphere(6)?, shapes::torus(1.0, 0.3, 400, 200)?] {
            let bvh = Bvh::build(&mesh);
            let per_tri = bvh.memory_bytes() as f64 / mesh.n_faces() as f64;
            assert_eq!(
                bvh.memory_bytes(),
                bvh.nodes().len() * 32 + 4 * mesh.n_faces(),
                "nodes and permutation are all the tree holds"
            );
            assert!(per_tri <= 64.0, "{per_tri} bytes per triangle");
        }
        Ok(())
    }

    #[test]
    fn coincident_triangles_terminate() -> crate::Result<()> {
        let p = vec![
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(1.0, 0.0, 0.0),
            Point3::new(0.0, 1.0, 0.0),
        ];
        let faces = vec![[0, 1, 2]; 1000];
        let mesh = TriMesh::new(p, faces)?;
        let bvh = Bvh::build(&mesh);
        check_tree(&mesh, &bvh);
        Ok(())
    }

    /// Point primitives on a scrambled lattice, enough for the parallel splits.
    fn points(n: usize) -> (Vec<Aabb>, Vec<[f64; 3]>) {
        let c: Vec<[f64; 3]> = (0..n)
            .map(|i| [(i * 7919 % 10007) as f64, (i * 31 % 97) as f64, (i % 13) as f64])
            .collect();
        (c.iter().map(|p| Aabb { min: *p, max: *p }).collect(), c)
    }

    #[test]
    fn median_tree_is_balanced_nested_and_ranged() {
        let (b, c) = points(3 * PAR_THRESHOLD + 5);
        let bvh = Bvh::from_bounds_with(&b, &c, Split::Median { leaf_size: 4 });
        let flat = bvh.flat_nodes(&b);
        assert_eq!(flat.len(), bvh.nodes().len());
        assert_eq!((flat[0].start, flat[0].end), (0, c.len() as u32));
        let mut seen = vec![0; c.len()];
        for (i, n) in flat.iter().enumerate() {
            assert_eq!(n.is_leaf(), bvh.nodes()[i].is_leaf());
            let prims = &bvh.primitives()[n.start as usize..n.end as usize];
            if n.is_leaf() {
                assert!(n.end - n.start <= 4 && n.end > n.start);
                assert_eq!(bvh.nodes()[i].leaf_range(), n.start as usize..n.end as usize);
                prims.iter().for_each(|&p| seen[p as usize] += 1);
            } else {
                let (l, r) = (&flat[i + 1], &flat[n.right as usize]);
                assert_eq!((l.start, l.end, r.start, r.end), (n.start, l.end, l.end, n.end));
                // Median: the halves differ by at most one primitive.
                assert!((l.end - l.start).abs_diff(r.end - r.start) <= 1);
            }
            // The exact box is the union of the primitives' boxes, inside the rounded one.
            let mut u = Aabb::EMPTY;
            prims.iter().for_each(|&p| u.grow(&b[p as usize]));
            assert_eq!(u, n.bounds);
            let r = bvh.nodes()[i].bounds();
            assert!((0..3).all(|k| r.min[k] <= u.min[k] && u.max[k] <= r.max[k]));
        }
        assert!(seen.iter().all(|&s| s == 1));
    }

    #[test]
    fn median_tree_is_the_same_for_any_thread_count() {
        let (b, c) = points(5 * PAR_THRESHOLD);
        let with = |threads| {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("pool");
            pool.install(|| Bvh::from_bounds_with(&b, &c, Split::Median { leaf_size: 8 }))
        };
        assert_eq!(with(1), with(3));
        // A triangle mesh, and SAH trees get exact ranges too.
        let mesh = shapes::torus(1.0, 0.3, 64, 32).expect("torus");
        let (tb, _) = triangle_bounds(&mesh);
        for split in [Split::Sah, Split::Median { leaf_size: 0 }] {
            let bvh = Bvh::build_with(&mesh, split);
            check_tree(&mesh, &bvh);
            let flat = bvh.flat_nodes(&tb);
            assert_eq!((flat[0].start, flat[0].end), (0, mesh.n_faces() as u32));
        }
    }

    #[test]
    fn outward_rounding() {
        for x in [0.1, -0.1, 1e-30, -3.3, 0.0, 1e7 + 0.3] {
            assert!((round_down(x) as f64) <= x && (round_up(x) as f64) >= x);
        }
    }
}
