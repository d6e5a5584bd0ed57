//! Deterministic parallel reductions of small accumulators (sums of 3×3 and 6×6 moments).
//!
//! Like [`meridian_mesh_core::par::sum_in_order`]: fixed chunks of
//! [`meridian_mesh_core::par::CHUNK`] items reduced in parallel, the partial results combined in
//! chunk order, so the rounding, and every registration result, is the same for any thread count.

use meridian_mesh_core::par::CHUNK;
use rayon::prelude::*;

/// An accumulator that can absorb an item and another accumulator.
pub trait Accumulate: Send + Default {
    /// Adds `other` (the partial sum of the next chunk) to `self`.
    fn merge(&mut self, other: &Self);
}

/// Reduces `0..n` with `add(acc, i)` per index, in fixed chunks combined in order.
pub fn reduce_in_order<A: Accumulate>(n: usize, add: impl Fn(&mut A, usize) + Sync) -> A {
    let chunks = n.div_ceil(CHUNK);
    let partial: Vec<A> = (0..chunks)
        .into_par_iter()
        .map(|c| {
            let mut acc = A::default();
            for i in c * CHUNK..((c + 1) * CHUNK).min(n) {
                add(&mut acc, i);
            }
            acc
        })
        .collect();
    let mut total = A::default();
    for p in &partial {
        total.merge(p);
    }
    total
}
