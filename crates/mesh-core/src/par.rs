//! Deterministic parallel reductions.

use rayon::prelude::*;

/// Chunk size of ordered reductions: fixed, so that the association order, and therefore the
/// rounding, does not depend on the thread count.
pub const CHUNK: usize = 4096;

/// Sum of `values`, chunked in order and combined in order: the same bits for any thread count.
pub fn sum_in_order(values: &[f64]) -> f64 {
    let partial: Vec<f64> = values.par_chunks(CHUNK).map(|c| c.iter().sum::<f64>()).collect();
    partial.iter().sum()
}
