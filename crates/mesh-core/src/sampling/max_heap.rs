//! An indexed binary max-heap over `(key, id)` with decrease-key, for sample elimination.
//!
//! Elimination lowers the weights of a removed sample's neighbours, a dozen or more per removal.
//! A lazy heap leaves each lowered entry in place and, when it surfaces, sifts it down the whole
//! depth (22 levels for five million candidates, each a cache miss). Lowering a key in place
//! sifts it down from where it is, and most entries of a binary heap sit within a level or two
//! of the leaves, so a decrease costs a few moves on average. Keys are stored in the heap array
//! so that a sift compares children without a lookup elsewhere.

/// Max-heap of ids `0..n` keyed by `(key, id)`: ties go to the higher id, so the order is total
/// and the heap's choices do not depend on how it was built.
pub(crate) struct IndexedMaxHeap {
    /// The heap array: `(key, id)`.
    entries: Vec<(u64, u32)>,
    /// Position of each id in `entries`; `u32::MAX` once popped.
    pos: Vec<u32>,
}

const GONE: u32 = u32::MAX;

impl IndexedMaxHeap {
    /// A heap of ids `0..keys.len()` with these keys, built bottom-up in `O(n)`.
    pub fn new(keys: impl ExactSizeIterator<Item = u64>) -> Self {
        let entries: Vec<(u64, u32)> = keys.enumerate().map(|(i, k)| (k, i as u32)).collect();
        let pos = (0..entries.len() as u32).collect();
        let mut heap = Self { entries, pos };
        for i in (0..heap.entries.len() / 2).rev() {
            heap.sift_down(i);
        }
        heap
    }

    /// The largest `(key, id)`.
    pub fn peek(&self) -> Option<(u64, u32)> {
        self.entries.first().copied()
    }

    /// Removes the largest entry.
    pub fn pop(&mut self) -> Option<(u64, u32)> {
        let last = self.entries.pop()?;
        let Some(top) = self.entries.first_mut().map(|t| std::mem::replace(t, last)) else {
            self.pos[last.1 as usize] = GONE;
            return Some(last);
        };
        self.pos[top.1 as usize] = GONE;
        self.pos[last.1 as usize] = 0;
        self.sift_down(0);
        Some(top)
    }

    /// Lowers the key of `id` (still in the heap) to `key`, which must not exceed its current
    /// key (weights only decrease).
    pub fn decrease(&mut self, id: u32, key: u64) {
        let p = self.pos[id as usize] as usize;
        debug_assert!(p != GONE as usize && key <= self.entries[p].0);
        self.entries[p].0 = key;
        self.sift_down(p);
    }

    fn sift_down(&mut self, mut i: usize) {
        let n = self.entries.len();
        let moving = self.entries[i];
        loop {
            let l = 2 * i + 1;
            if l >= n {
                break;
            }
            let r = l + 1;
            let c = if r < n && self.entries[r] > self.entries[l] { r } else { l };
            if self.entries[c] <= moving {
                break;
            }
            self.entries[i] = self.entries[c];
            self.pos[self.entries[i].1 as usize] = i as u32;
            i = c;
        }
        self.entries[i] = moving;
        self.pos[moving.1 as usize] = i as u32;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Random decreases and pops give the same order as a full scan for the largest.
    #[test]
    fn matches_a_scan_under_decreases() {
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        let n = 500;
        let mut keys: Vec<u64> = (0..n).map(|_| next() % 50).collect();
        let mut alive = vec![true; n];
        let mut heap = IndexedMaxHeap::new(keys.iter().copied());
        for _ in 0..n {
            for _ in 0..5 {
                let j = (next() % n as u64) as usize;
                if alive[j] && keys[j] > 0 {
                    keys[j] -= next() % (keys[j] + 1);
                    heap.decrease(j as u32, keys[j]);
                }
            }
            let want = (0..n).filter(|&i| alive[i]).max_by_key(|&i| (keys[i], i)).unwrap();
            assert_eq!(heap.peek(), Some((keys[want], want as u32)));
            assert_eq!(heap.pop(), Some((keys[want], want as u32)));
            alive[want] = false;
        }
        assert_eq!(heap.pop(), None);
    }
}
