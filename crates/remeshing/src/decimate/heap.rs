//! A 4-ary max-heap: the collapse queue.
//!
//! Why not `std::collections::BinaryHeap`: decimating a million faces keeps several million
//! 24-byte entries in the queue, and popping them was over half of the run (perf, 1M faces),
//! spent in cache misses while sifting down 22 levels. Four children per node halve the depth
//! and put the compared siblings next to each other in memory. The order is the same total
//! order as `BinaryHeap`'s, so the collapses, and the output, are the same.

/// A max-heap with four children per node (`pop` returns the greatest element).
#[derive(Clone, Debug)]
pub(crate) struct QuadHeap<T> {
    data: Vec<T>,
}

impl<T> Default for QuadHeap<T> {
    fn default() -> Self {
        Self { data: Vec::new() }
    }
}

impl<T: Ord + Copy> QuadHeap<T> {
    /// Heapifies `data` in O(n).
    pub fn from_vec(data: Vec<T>) -> Self {
        let mut heap = Self { data };
        let n = heap.data.len();
        for i in (0..n.div_ceil(4)).rev() {
            heap.sift_down(i);
        }
        heap
    }

    /// Adds `x`.
    pub fn push(&mut self, x: T) {
        self.data.push(x);
        self.sift_up(self.data.len() - 1);
    }

    /// Removes and returns the greatest element.
    pub fn pop(&mut self) -> Option<T> {
        let last = self.data.pop()?;
        if self.data.is_empty() {
            return Some(last);
        }
        let top = std::mem::replace(&mut self.data[0], last);
        self.sift_down(0);
        Some(top)
    }

    /// Moves the element at `i` up to its place (a hole moves instead of repeated swaps).
    fn sift_up(&mut self, mut i: usize) {
        let x = self.data[i];
        while i > 0 {
            let parent = (i - 1) / 4;
            if self.data[parent] >= x {
                break;
            }
            self.data[i] = self.data[parent];
            i = parent;
        }
        self.data[i] = x;
    }

    /// Moves the element at `i` down to its place.
    fn sift_down(&mut self, mut i: usize) {
        let n = self.data.len();
        let x = self.data[i];
        loop {
            let first = 4 * i + 1;
            if first >= n {
                break;
            }
            let mut best = first;
            for c in first + 1..(first + 4).min(n) {
                if self.data[c] > self.data[best] {
                    best = c;
                }
            }
            if self.data[best] <= x {
                break;
            }
            self.data[i] = self.data[best];
            i = best;
        }
        self.data[i] = x;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn pops_in_the_order_of_a_binary_heap(
            init in proptest::collection::vec(0u32..50, 0..200),
            ops in proptest::collection::vec(proptest::option::of(0u32..50), 0..300),
        ) {
            let mut ours = QuadHeap::from_vec(init.clone());
            let mut std = std::collections::BinaryHeap::from(init);
            for op in ops {
                match op {
                    Some(x) => { ours.push(x); std.push(x); }
                    None => prop_assert_eq!(ours.pop(), std.pop()),
                }
            }
            while let Some(x) = std.pop() {
                prop_assert_eq!(ours.pop(), Some(x));
            }
            prop_assert_eq!(ours.pop(), None);
        }
    }
}
