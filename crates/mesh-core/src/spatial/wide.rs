//! A 4-wide BVH for ray casting, collapsed from the binary SAH tree of [`Bvh`].
//!
//! A ray visits a node's four child boxes in one slab test over four `f32` lanes (stored
//! structure-of-arrays, so the lane loops compile to SIMD on any target without `unsafe`), which
//! halves the node visits of the binary tree and quarters its scalar box tests. The tree shares
//! the binary tree's triangle permutation: every binary subtree covers a contiguous range of it,
//! so a wide leaf is a range, and a binary subtree of at most [`LEAF`] triangles becomes one
//! leaf. Collapsing repeatedly opens the child of largest surface area (the SAH's measure of how
//! often it is visited) until a node has four children.
//!
//! Memory: about a tenth of a node (112 bytes) per triangle, ~12 bytes per triangle beside the
//! binary tree's ~40; [`super::MeshBvh::memory_bytes`] reports both together.
//!
//! The boxes are the binary tree's outward-rounded `f32` boxes; the slab test (`RaySlab`)
//! bounds its own `f32` rounding so that it never culls a box the exact ray touches.

use super::bvh::{Bvh, Node};

/// Largest binary subtree (in triangles) made into one wide leaf.
pub const LEAF: u32 = 4;

/// Marks an unused lane (its box is empty, so no ray enters it).
const EMPTY: u32 = u32::MAX;
/// Bits of a leaf lane's `meta` that hold the triangle count (the rest is the first index).
const COUNT_BITS: u32 = 4;

/// One wide node: four child boxes, lane-wise, then what each lane is.
///
/// `bounds[2 a]` and `bounds[2 a + 1]` are the lower and upper `f32` bounds along axis `a` of the
/// four children. `meta[i]` is `EMPTY`, an internal child's node index (`count[i] == 0`) or a
/// leaf's first permutation index (`count[i]` triangles).
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(16))]
pub struct WideNode {
    pub(crate) bounds: [[f32; 4]; 6],
    pub(crate) meta: [u32; 4],
}

impl WideNode {
    pub(crate) const VOID: WideNode = WideNode {
        bounds: [
            [f32::INFINITY; 4],
            [f32::NEG_INFINITY; 4],
            [f32::INFINITY; 4],
            [f32::NEG_INFINITY; 4],
            [f32::INFINITY; 4],
            [f32::NEG_INFINITY; 4],
        ],
        meta: [EMPTY; 4],
    };

    /// What lane `i` holds.
    #[cfg(test)]
    pub(crate) fn child(&self, i: usize) -> Child {
        Child::decode(self.meta[i])
    }
}

/// A lane of a [`WideNode`].
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Child {
    Empty,
    Node(u32),
    Leaf(std::ops::Range<usize>),
}

impl Child {
    /// The lane a `meta` word describes; `0` is the root.
    #[inline]
    pub(crate) fn decode(m: u32) -> Child {
        if m == EMPTY {
            return Child::Empty;
        }
        let count = m >> (32 - COUNT_BITS);
        if count == 0 {
            Child::Node(m)
        } else {
            let first = m & ((1 << (32 - COUNT_BITS)) - 1);
            Child::Leaf(first as usize..(first + count) as usize)
        }
    }
}

/// The 4-wide tree (root first); leaves index the binary tree's permutation.
#[derive(Clone, Debug, PartialEq)]
pub struct WideBvh {
    nodes: Vec<WideNode>,
}

/// Per binary node: first permutation index and triangle count of its subtree.
fn ranges(nodes: &[Node]) -> Vec<(u32, u32)> {
    let mut out = vec![(0, 0); nodes.len()];
    // Children follow their parent, so a reverse sweep sees both children first.
    for i in (0..nodes.len()).rev() {
        let n = &nodes[i];
        out[i] = if n.is_leaf() {
            let r = n.leaf_range();
            (r.start as u32, r.len() as u32)
        } else {
            let (l, r) = (out[i + 1], out[n.right_child(i)]);
            (l.0.min(r.0), l.1 + r.1)
        };
    }
    out
}

impl WideBvh {
    /// Collapses `bvh`. Returns `None` when the tree is too large for the leaf encoding
    /// (2²⁸ triangles); callers then use the binary tree.
    pub fn collapse(bvh: &Bvh) -> Option<Self> {
        let nodes = bvh.nodes();
        if bvh.primitives().len() >= 1 << (32 - COUNT_BITS) {
            return None;
        }
        let ranges = ranges(nodes);
        let mut out = vec![WideNode::VOID];
        let mut todo = vec![(0usize, 0usize)]; // (binary node, wide slot to fill)
        while let Some((b, slot)) = todo.pop() {
            let lanes = open(nodes, &ranges, b);
            let mut w = WideNode::VOID;
            for (i, &c) in lanes.iter().enumerate() {
                let bb = nodes[c].bounds_f32();
                for a in 0..3 {
                    w.bounds[2 * a][i] = bb.0[a];
                    w.bounds[2 * a + 1][i] = bb.1[a];
                }
                let (first, count) = ranges[c];
                if nodes[c].is_leaf() || count <= LEAF {
                    w.meta[i] = first | (count << (32 - COUNT_BITS));
                } else {
                    w.meta[i] = out.len() as u32;
                    todo.push((c, out.len()));
                    out.push(WideNode::VOID);
                }
            }
            out[slot] = w;
        }
        Some(WideBvh { nodes: out })
    }

    /// The node array, root first.
    pub fn nodes(&self) -> &[WideNode] {
        &self.nodes
    }

    /// Bytes held by the tree.
    pub fn memory_bytes(&self) -> usize {
        self.nodes.len() * std::mem::size_of::<WideNode>()
    }
}

/// The (up to four) binary nodes that become the lanes of the wide node made from binary node
/// `b`: open the largest-area internal node until there are four. A root that is a leaf or a
/// small subtree is its own single lane.
fn open(nodes: &[Node], ranges: &[(u32, u32)], b: usize) -> Vec<usize> {
    let opens = |c: usize| !nodes[c].is_leaf() && ranges[c].1 > LEAF;
    let mut lanes = vec![b];
    if !opens(b) {
        return lanes;
    }
    while lanes.len() < 4 {
        let best = lanes
            .iter()
            .enumerate()
            .filter(|&(_, &c)| opens(c))
            .map(|(k, &c)| (k, nodes[c].bounds().half_area()))
            .fold(None, |acc: Option<(usize, f64)>, x| match acc {
                Some(a) if a.1 >= x.1 => Some(a),
                _ => Some(x),
            });
        let Some((k, _)) = best else { break };
        let c = lanes[k];
        lanes[k] = c + 1;
        lanes.insert(k + 1, nodes[c].right_child(c));
    }
    lanes
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes;

    /// Every triangle is in exactly one leaf, and every child box lies inside the box of the
    /// lane that points to it.
    #[test]
    fn covers_every_triangle_once() -> crate::Result<()> {
        for mesh in [shapes::icosphere(4)?, shapes::torus(1.0, 0.3, 64, 32)?, shapes::icosphere(0)?]
        {
            let bvh = Bvh::build(&mesh);
            let wide = WideBvh::collapse(&bvh).unwrap_or_else(|| panic!("small tree"));
            let mut seen = vec![0u32; mesh.n_faces()];
            let mut stack = vec![(0u32, [f32::NEG_INFINITY, f32::INFINITY].repeat(3))];
            while let Some((n, outer)) = stack.pop() {
                let node = &wide.nodes()[n as usize];
                for i in 0..4 {
                    let b: Vec<f32> = (0..6).map(|k| node.bounds[k][i]).collect();
                    match node.child(i) {
                        Child::Empty => {}
                        c => {
                            for a in 0..3 {
                                assert!(
                                    b[2 * a] >= outer[2 * a] && b[2 * a + 1] <= outer[2 * a + 1]
                                );
                            }
                            match c {
                                Child::Node(m) => stack.push((m, b)),
                                Child::Leaf(r) => {
                                    assert!(
                                        r.len() as u32 <= crate::spatial::bvh::MAX_LEAF as u32
                                            || r.len() as u32 <= LEAF
                                    );
                                    for &f in &bvh.primitives()[r] {
                                        seen[f as usize] += 1;
                                        for p in mesh.triangle(f as usize) {
                                            for a in 0..3 {
                                                assert!(
                                                    b[2 * a] as f64 <= p[a]
                                                        && p[a] <= b[2 * a + 1] as f64
                                                );
                                            }
                                        }
                                    }
                                }
                                Child::Empty => unreachable!(),
                            }
                        }
                    }
                }
            }
            assert!(seen.iter().all(|&c| c == 1));
            let per_tri = wide.memory_bytes() as f64 / mesh.n_faces() as f64;
            assert!(per_tri < 24.0, "{per_tri} bytes per triangle");
        }
        Ok(())
    }

    /// Both trees together stay inside the 64 bytes per triangle budget of the spatial layer.
    #[test]
    fn both_trees_within_64_bytes_per_triangle() -> crate::Result<()> {
        assert_eq!(std::mem::size_of::<WideNode>(), 112);
        for mesh in [shapes::icosphere(6)?, shapes::torus(1.0, 0.3, 400, 200)?] {
            let tree = crate::spatial::MeshBvh::new(&mesh);
            let per_tri = tree.memory_bytes() as f64 / mesh.n_faces() as f64;
            assert!(per_tri <= 64.0, "{per_tri} bytes per triangle");
        }
        Ok(())
    }
}
