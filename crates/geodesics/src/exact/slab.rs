//! Window storage in fixed-size chunks. A growing `Vec` of cache-line-aligned windows reallocates
//! by allocate, copy, free (over-aligned blocks cannot be grown in place), so when it grows the
//! old and the new buffer are both resident: on igea (268k faces) that transient was the peak,
//! 172 MB against 142 MB in chunks. Chunks never move: the storage grows one chunk at a time.

use std::ops::{Index, IndexMut};

/// Elements per chunk (a power of two: an index splits into chunk and offset by a shift and a
/// mask); 4096 windows are 256 KiB.
const CHUNK_BITS: u32 = 12;
const CHUNK: usize = 1 << CHUNK_BITS;

/// A vector of `T` in chunks of [`CHUNK`] elements that never move once allocated.
#[derive(Clone, Debug)]
pub(crate) struct Slab<T> {
    chunks: Vec<Vec<T>>,
    len: usize,
}

impl<T> Default for Slab<T> {
    fn default() -> Self {
        Self { chunks: Vec::new(), len: 0 }
    }
}

impl<T> Slab<T> {
    /// Number of elements.
    #[inline]
    pub fn len(&self) -> usize {
        self.len
    }

    /// Appends `x`; a new chunk is allocated whole (with its final capacity) when the last is full.
    #[inline]
    pub fn push(&mut self, x: T) {
        if self.len % CHUNK == 0 {
            self.chunks.push(Vec::with_capacity(CHUNK));
        }
        if let Some(c) = self.chunks.last_mut() {
            c.push(x);
        }
        self.len += 1;
    }

    /// The element at `i`, if any.
    #[inline]
    pub fn get(&self, i: usize) -> Option<&T> {
        self.chunks.get(i >> CHUNK_BITS)?.get(i & (CHUNK - 1))
    }

    /// Iterates the elements in order.
    pub fn iter(&self) -> impl Iterator<Item = &T> + '_ {
        self.chunks.iter().flatten()
    }
}

impl<T> Index<usize> for Slab<T> {
    type Output = T;

    #[inline]
    fn index(&self, i: usize) -> &T {
        &self.chunks[i >> CHUNK_BITS][i & (CHUNK - 1)]
    }
}

impl<T> IndexMut<usize> for Slab<T> {
    #[inline]
    fn index_mut(&mut self, i: usize) -> &mut T {
        &mut self.chunks[i >> CHUNK_BITS][i & (CHUNK - 1)]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn indexes_across_chunks() {
        let mut s = Slab::default();
        let n = 2 * CHUNK + 5;
        for i in 0..n {
            s.push(i);
        }
        assert_eq!(s.len(), n);
        assert_eq!(s[CHUNK - 1], CHUNK - 1);
        assert_eq!(s[CHUNK], CHUNK);
        s[2 * CHUNK + 4] = 7;
        assert_eq!(s.get(2 * CHUNK + 4), Some(&7));
        assert_eq!(s.get(n), None);
        assert!(s.iter().copied().take(n - 1).eq(0..n - 1));
        // Chunks keep the capacity they were born with: none ever reallocates.
        assert!(s.chunks.iter().all(|c| c.capacity() == CHUNK));
    }
}
