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

/// Dot product of `a` and `b` (truncated to the shorter), chunked and combined in order like
/// [`sum_in_order`]: the same bits for any thread count (rayon's own `sum` splits by the work
/// stealing, so its rounding depends on the threads).
pub fn dot_in_order(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let partial: Vec<f64> = a[..n]
        .par_chunks(CHUNK)
        .zip(b[..n].par_chunks(CHUNK))
        .map(|(x, y)| x.iter().zip(y).map(|(p, q)| p * q).sum::<f64>())
        .collect();
    partial.iter().sum()
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    #[test]
    fn ordered_reductions_give_the_same_bits_for_any_thread_count() {
        let a: Vec<f64> = (0..20_000).map(|i| (i as f64 * 0.37).sin() * 1e3).collect();
        let b: Vec<f64> = (0..20_000).map(|i| (i as f64 * 0.11).cos()).collect();
        let on = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            pool.install(|| (sum_in_order(&a), dot_in_order(&a, &b)))
        };
        let (s1, d1) = on(1);
        for threads in [2, 3, 7] {
            let (s, d) = on(threads);
            assert_eq!((s.to_bits(), d.to_bits()), (s1.to_bits(), d1.to_bits()));
        }
        let exact = a.iter().zip(&b).map(|(x, y)| x * y).sum::<f64>();
        assert!((d1 - exact).abs() <= 1e-9 * exact.abs().max(1.0));
        assert_eq!(
            dot_in_order(&a[..3], &b),
            a[..3].iter().zip(&b).map(|(x, y)| x * y).sum::<f64>()
        );
    }
}
