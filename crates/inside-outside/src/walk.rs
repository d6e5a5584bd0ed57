//! Depth-first traversal of a pre-order hierarchy by a packet of queries.
//!
//! The hierarchies are the spatial layer's median-split trees ([`Split::Median`]), at most
//! [`MAX_DEPTH`] deep, read through [`Bvh::flat_nodes`].
//!
//! [`Split::Median`]: meridian_mesh_core::spatial::Split::Median
//! [`Bvh::flat_nodes`]: meridian_mesh_core::spatial::Bvh::flat_nodes
//!
//! Both winding numbers walk their tree the same way: at each node a query either takes the
//! node's far-field value, sums a leaf's elements exactly, or opens the node. A packet of nearby
//! queries (consecutive in Morton order) walks once, carrying the mask of the queries still
//! opening nodes: every query meets its nodes in the same order, and takes the same decisions,
//! as it would alone, so a packet gives the same bits as one walk per query.

use meridian_mesh_core::spatial::bvh::MEDIAN_MAX_DEPTH as MAX_DEPTH;

/// One bit per query lane.
pub(crate) type Mask = u32;

/// Lanes `0..n` set.
#[inline(always)]
pub(crate) fn lanes(n: usize) -> Mask {
    debug_assert!(n <= Mask::BITS as usize);
    if n >= Mask::BITS as usize { Mask::MAX } else { (1 << n) - 1 }
}

/// Walks the tree from the root (node `0`; a node's left child is the next node) for the lanes
/// of `mask`. `visit(index, mask)` handles node `index` for those lanes and returns the lanes
/// that open it, with its right child (ignored when no lane opens it); the left subtree is
/// walked before the right one.
#[inline(always)]
pub(crate) fn walk(mask: Mask, mut visit: impl FnMut(usize, Mask) -> (Mask, u32)) {
    let mut stack = [(0u32, 0 as Mask); MAX_DEPTH + 1];
    let mut top = 0;
    let (mut index, mut mask) = (0usize, mask);
    loop {
        let (open, right) = visit(index, mask);
        if open != 0 {
            stack[top] = (right, open);
            top += 1;
            index += 1;
            mask = open;
        } else if top > 0 {
            top -= 1;
            (index, mask) = (stack[top].0 as usize, stack[top].1);
        } else {
            break;
        }
    }
}

/// The set lanes of `mask`, lowest first.
#[inline(always)]
pub(crate) fn each(mut mask: Mask) -> impl Iterator<Item = usize> {
    std::iter::from_fn(move || {
        if mask == 0 {
            None
        } else {
            let i = mask.trailing_zeros() as usize;
            mask &= mask - 1;
            Some(i)
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lanes_and_each() {
        assert_eq!(lanes(0), 0);
        assert_eq!(lanes(3), 0b111);
        assert_eq!(lanes(32), u32::MAX);
        assert_eq!(each(0b1010_0001).collect::<Vec<_>>(), vec![0, 5, 7]);
    }

    #[test]
    fn walk_visits_in_pre_order_with_narrowing_masks() {
        // Root 0 with children 1 (leaf) and 2 (children 3, 4).
        let right = [2, 0, 4, 0, 0];
        let mut seen = Vec::new();
        walk(0b11, |i, m| {
            seen.push((i, m));
            let open = match i {
                0 => m,
                2 => m & 0b10,
                _ => 0,
            };
            (open, right[i])
        });
        assert_eq!(seen, vec![(0, 0b11), (1, 0b11), (2, 0b11), (3, 0b10), (4, 0b10)]);
    }
}
