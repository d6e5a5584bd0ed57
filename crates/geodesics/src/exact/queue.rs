//! A monotone radix heap over `f64` keys.
//!
//! Window propagation is monotone: every key pushed is at least the last key popped (a window's
//! children are never closer than the window; a trimmed window only moves farther), so a radix
//! heap applies: push is O(1) and pop amortised O(log range), with far less memory traffic than a
//! binary heap, which took a third of the run time. Keys below the last popped one (floating-point
//! noise of order 1e-16) are clamped up to it. Non-negative `f64`s order like their bit patterns.

/// Items are `(key bits, tag, generation)`.
#[derive(Clone, Debug)]
pub(crate) struct RadixHeap {
    buckets: Vec<Vec<(u64, u32, u32)>>,
    last: u64,
    len: usize,
}

impl RadixHeap {
    pub fn new() -> Self {
        Self { buckets: (0..65).map(|_| Vec::new()).collect(), last: 0, len: 0 }
    }

    #[inline]
    fn bucket(&self, key: u64) -> usize {
        (64 - (key ^ self.last).leading_zeros()) as usize
    }

    /// Pushes an item; `key` must be non-negative and not NaN.
    #[inline]
    pub fn push(&mut self, key: f64, tag: u32, generation: u32) {
        let k = key.to_bits().max(self.last);
        let b = self.bucket(k);
        self.buckets[b].push((k, tag, generation));
        self.len += 1;
    }

    /// Pops an item of smallest key.
    pub fn pop(&mut self) -> Option<(f64, u32, u32)> {
        if self.len == 0 {
            return None;
        }
        if self.buckets[0].is_empty() {
            let i = self.buckets.iter().position(|b| !b.is_empty())?;
            let items = std::mem::take(&mut self.buckets[i]);
            self.last = items.iter().map(|it| it.0).min()?;
            for &it in &items {
                let b = self.bucket(it.0);
                self.buckets[b].push(it);
            }
            // Give the emptied bucket its buffer back so that it does not reallocate.
            let mut items = items;
            items.clear();
            if self.buckets[i].is_empty() {
                self.buckets[i] = items;
            }
        }
        self.len -= 1;
        self.buckets[0].pop().map(|(k, t, g)| (f64::from_bits(k), t, g))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pops_in_order() {
        let mut h = RadixHeap::new();
        let keys = [3.5, 0.25, 7.0, 0.25, 1e-300, 2.0];
        for (i, &k) in keys.iter().enumerate() {
            h.push(k, i as u32, 0);
        }
        let mut last = 0.0;
        let mut n = 0;
        while let Some((k, _, _)) = h.pop() {
            assert!(k >= last);
            last = k;
            n += 1;
            if n == 3 {
                h.push(5.0, 9, 0);
            }
        }
        assert_eq!(n, keys.len() + 1);
    }
}
