//! A monotone radix heap over `f64` keys, with byte digits.
//!
//! Window propagation is monotone: every key pushed is at least the last key popped (a window's
//! children are never closer than the window; a trimmed window only moves farther), so a radix
//! heap applies: push is O(1) and an item is moved at most once per byte of its key, with far
//! less memory traffic than a binary heap, which took a third of the run time. Keys below the
//! last popped one (floating-point noise of order 1e-16) are clamped up to it. Non-negative
//! `f64`s order like their bit patterns.
//!
//! An item whose key first differs from the last popped key in byte `l` (counted from the
//! least significant, 1-based) sits in bucket `(l, that byte of its key)`; keys equal to the last
//! one sit in bucket 0. The front's keys agree in their leading bytes and spread over the next
//! ones, so an item is typically moved two or three times, where the one-bucket-per-bit heap
//! moved it once per bit of the spread (a dozen or more).

/// Levels of byte digits of a `u64` key.
const LEVELS: usize = 8;

/// Largest bucket buffer (in items) kept for reuse once its bucket is emptied: 2 KiB, so that the
/// buffers kept total at most 4 MiB whatever the run.
const KEEP_CAPACITY: usize = 128;

/// Items are `(key bits, tag, generation)`.
#[derive(Clone, Debug)]
pub(crate) struct RadixHeap {
    /// Bucket 0, then `LEVELS × 256` buckets, level-major.
    buckets: Vec<Vec<(u64, u32, u32)>>,
    /// Per level, a bitmap of its non-empty buckets.
    full: [[u64; 4]; LEVELS],
    last: u64,
    len: usize,
}

impl RadixHeap {
    pub fn new() -> Self {
        Self {
            buckets: (0..1 + LEVELS * 256).map(|_| Vec::new()).collect(),
            full: [[0; 4]; LEVELS],
            last: 0,
            len: 0,
        }
    }

    /// Bucket index of `key` (`key >= last`).
    #[inline]
    fn bucket(&self, key: u64) -> usize {
        let x = key ^ self.last;
        if x == 0 {
            return 0;
        }
        let level = (63 - x.leading_zeros() as usize) / 8;
        let digit = ((key >> (8 * level)) & 255) as usize;
        1 + level * 256 + digit
    }

    #[inline]
    fn place(&mut self, item: (u64, u32, u32)) {
        let b = self.bucket(item.0);
        if b > 0 {
            let (level, digit) = ((b - 1) / 256, (b - 1) % 256);
            self.full[level][digit / 64] |= 1 << (digit % 64);
        }
        self.buckets[b].push(item);
    }

    /// Pushes an item; `key` must be non-negative and not NaN.
    #[inline]
    pub fn push(&mut self, key: f64, tag: u32, generation: u32) {
        let k = key.to_bits().max(self.last);
        self.place((k, tag, generation));
        self.len += 1;
    }

    /// A guess of the tag the next [`RadixHeap::pop`] returns if nothing is pushed meanwhile:
    /// exact when the smallest key's bucket holds one item or equal keys (the common case),
    /// otherwise one of the candidates. The caller reads ahead with it (a cache hint only).
    #[inline]
    pub fn peek_tag(&self) -> Option<u32> {
        if let Some(it) = self.buckets[0].last() {
            return Some(it.1);
        }
        let level = self.full.iter().position(|m| m.iter().any(|&w| w != 0))?;
        let word = self.full[level].iter().position(|&w| w != 0)?;
        let digit = word * 64 + self.full[level][word].trailing_zeros() as usize;
        self.buckets[1 + level * 256 + digit].last().map(|it| it.1)
    }

    /// Pops an item of smallest key.
    pub fn pop(&mut self) -> Option<(f64, u32, u32)> {
        if self.len == 0 {
            return None;
        }
        if self.buckets[0].is_empty() {
            // The lowest non-empty level's smallest digit holds the smallest keys; every other
            // bucket stays valid for the new last key, which agrees with the old one above that
            // level and is below all other digits of it.
            let level = self.full.iter().position(|m| m.iter().any(|&w| w != 0))?;
            let word = self.full[level].iter().position(|&w| w != 0)?;
            let digit = word * 64 + self.full[level][word].trailing_zeros() as usize;
            self.full[level][word] &= !(1 << (digit % 64));
            let i = 1 + level * 256 + digit;
            let mut items = std::mem::take(&mut self.buckets[i]);
            self.last = items.iter().map(|it| it.0).min()?;
            for &it in &items {
                self.place(it);
            }
            // Give the emptied bucket its buffer back so that it does not reallocate, unless it is
            // large: every bucket kept its largest buffer ever, and over a whole propagation the
            // 2,049 of them held ~90 times the most items queued at once (29 MB against 0.3 MB
            // on icosphere(6)). Large buffers are rare, and regrowing one is cheap next to
            // filling it.
            items.clear();
            if items.capacity() <= KEEP_CAPACITY && self.buckets[i].is_empty() {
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

    #[test]
    fn emptied_buckets_keep_only_small_buffers() {
        // Large batches that land in one bucket and are then spread: every big buffer must be
        // released once its bucket is emptied.
        let mut h = RadixHeap::new();
        for round in 0..4u32 {
            for i in 0..20_000u32 {
                h.push(f64::from(round) + 1.0 + f64::from(i) * 1e-6, i, 0);
            }
            for _ in 0..20_000 {
                assert!(h.pop().is_some());
            }
        }
        assert!(h.pop().is_none());
        // Bucket 0 holds only keys equal to the last popped one; every other bucket is emptied by
        // spreading it, and must not hold on to a large buffer afterwards.
        let largest = h.buckets[1..].iter().map(Vec::capacity).max().unwrap_or(0);
        assert!(largest <= KEEP_CAPACITY, "a bucket kept {largest} items of buffer");
    }

    #[test]
    fn peek_names_the_next_item_when_it_is_alone() {
        let mut h = RadixHeap::new();
        h.push(2.0, 7, 0);
        h.push(1.0, 3, 0);
        assert_eq!(h.peek_tag(), Some(3));
        assert_eq!(h.pop().map(|it| it.1), Some(3));
        assert_eq!(h.peek_tag(), Some(7));
        assert_eq!(h.pop().map(|it| it.1), Some(7));
        assert_eq!(h.peek_tag(), None);
    }

    #[test]
    fn matches_a_sort_under_monotone_pushes() {
        // A deterministic mix of clustered and spread keys, with pushes above the last pop.
        let mut h = RadixHeap::new();
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        let mut rand = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut pending: Vec<f64> = Vec::new();
        for i in 0..200 {
            let k = 1.0 + rand() * if i % 3 == 0 { 1e-9 } else { 0.5 };
            h.push(k, i, 0);
            pending.push(k);
        }
        let mut last = 0.0;
        let mut popped = 0;
        while let Some((k, _, _)) = h.pop() {
            assert!(k >= last);
            let min = pending.iter().copied().fold(f64::INFINITY, f64::min);
            assert_eq!(k, min);
            let at = pending.iter().position(|&x| x == k).unwrap_or(0);
            pending.swap_remove(at);
            last = k;
            popped += 1;
            if popped % 4 == 0 && popped < 400 {
                let nk = k + rand() * 1e-3;
                h.push(nk, popped, 0);
                pending.push(nk);
            }
        }
        assert!(pending.is_empty());
        assert!(popped > 200);
    }
}
