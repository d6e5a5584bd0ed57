//! Query points sorted along the Z-curve, carried with their indices.
//!
//! The packet walks want consecutive queries close in space, and they want to read them in
//! sequence: gathering a million points by a sorted index array costs a cache (and TLB) miss per
//! point. So the points travel with their keys. A first pass, in parallel over fixed chunks of
//! the input, counts each chunk's points into the [`BUCKET_BITS`] leading bits of the key (coarse
//! cells of the box) and copies them out grouped by cell; a second, in parallel over the cells,
//! gathers each cell's pieces (one contiguous run per chunk) and sorts them, small enough to stay
//! in cache. The order is the total order of `(key, index)`, so it is the same for any thread
//! count.

use nalgebra::Point3;
use rayon::prelude::*;

/// Bits of the cell coordinate per axis.
const BITS: u32 = 10;
/// Leading key bits that pick a coarse cell of the first pass (`2^12` cells of `16³`).
const BUCKET_BITS: u32 = 12;
/// Input points per chunk of the first pass (fixed, so the pieces do not depend on threads).
const CHUNK: usize = 1 << 16;

/// One query: its Z-order key, its index in the input, its coordinates.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Keyed {
    key: u32,
    /// Index of the query in the input.
    pub index: u32,
    /// Coordinates.
    pub p: [f64; 3],
}

/// The `BITS` low bits of `x`, two zero bits between each.
#[inline]
fn spread(x: u32) -> u32 {
    let mut x = x & ((1 << BITS) - 1);
    x = (x | x << 16) & 0x0300_00ff;
    x = (x | x << 8) & 0x0300_f00f;
    x = (x | x << 4) & 0x030c_30c3;
    x = (x | x << 2) & 0x0924_9249;
    x
}

/// The points in Z-order over their bounding box (a `2^10` grid per axis, ties by index).
/// Coordinates must be finite (callers check them).
pub(crate) fn z_order(points: &[Point3<f64>]) -> Vec<Keyed> {
    let (lo, hi) = points
        .par_chunks(CHUNK)
        .map(|c| {
            c.iter().fold(([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]), |(mut lo, mut hi), p| {
                for d in 0..3 {
                    lo[d] = lo[d].min(p[d]);
                    hi[d] = hi[d].max(p[d]);
                }
                (lo, hi)
            })
        })
        .reduce(
            || ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]),
            |a, b| ([0, 1, 2].map(|d| a.0[d].min(b.0[d])), [0, 1, 2].map(|d| a.1[d].max(b.1[d]))),
        );
    let cells = f64::from((1u32 << BITS) - 1);
    let scale = [0, 1, 2].map(|d| if hi[d] > lo[d] { cells / (hi[d] - lo[d]) } else { 0.0 });
    let key = |p: &Point3<f64>| {
        // `as` saturates, and the top cell takes the box's upper face.
        let c = [0, 1, 2].map(|d| ((p[d] - lo[d]) * scale[d]) as u32);
        spread(c[0]) | spread(c[1]) << 1 | spread(c[2]) << 2
    };
    let shift = 3 * BITS - BUCKET_BITS;
    let buckets = 1usize << BUCKET_BITS;
    // First pass: every chunk grouped by cell, with its per-cell starts.
    let pieces: Vec<(Vec<Keyed>, Vec<u32>)> = points
        .par_chunks(CHUNK)
        .enumerate()
        .map(|(c, chunk)| {
            let keyed: Vec<Keyed> = chunk
                .iter()
                .enumerate()
                .map(|(j, p)| Keyed {
                    key: key(p),
                    index: (c * CHUNK + j) as u32,
                    p: [p.x, p.y, p.z],
                })
                .collect();
            let mut start = vec![0u32; buckets + 1];
            for k in &keyed {
                start[(k.key >> shift) as usize + 1] += 1;
            }
            for b in 0..buckets {
                start[b + 1] += start[b];
            }
            let mut next = start.clone();
            let mut grouped = vec![Keyed::default(); keyed.len()];
            for k in keyed {
                let b = (k.key >> shift) as usize;
                grouped[next[b] as usize] = k;
                next[b] += 1;
            }
            (grouped, start)
        })
        .collect();
    // Second pass: every cell's output slice, filled from its pieces and sorted.
    let mut out = vec![Keyed::default(); points.len()];
    let mut slices = Vec::with_capacity(buckets);
    let mut rest = &mut out[..];
    for b in 0..buckets {
        let n: u32 = pieces.iter().map(|(_, s)| s[b + 1] - s[b]).sum();
        let (head, tail) = rest.split_at_mut(n as usize);
        slices.push((b, head));
        rest = tail;
    }
    slices.into_par_iter().for_each(|(b, slice)| {
        let mut at = 0;
        for (grouped, start) in &pieces {
            let piece = &grouped[start[b] as usize..start[b + 1] as usize];
            slice[at..at + piece.len()].copy_from_slice(piece);
            at += piece.len();
        }
        slice.sort_unstable_by_key(|k| (k.key, k.index));
    });
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spread_interleaves() {
        assert_eq!(spread(0b111), 0b1001001);
        assert_eq!(spread((1 << BITS) - 1).count_ones(), BITS);
        assert_eq!(spread((1 << BITS) - 1) << 2 >> (3 * BITS - 1), 1);
    }

    /// The two passes give the plain sort by `(key, index)`, whatever the thread count.
    #[test]
    fn the_order_of_a_plain_sort() {
        let mut s = 7u64;
        let mut next = || {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        // More than one chunk, duplicates and a flat axis.
        let mut pts: Vec<Point3<f64>> =
            (0..CHUNK + 5000).map(|_| Point3::new(next(), 3.0 * next(), 0.5)).collect();
        pts[17] = pts[CHUNK + 3];
        let got = z_order(&pts);
        let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().expect("pool");
        assert_eq!(one.install(|| z_order(&pts)), got);
        let mut want = got.clone();
        want.sort_by_key(|k| k.index);
        for (i, k) in want.iter().enumerate() {
            assert_eq!(k.index as usize, i);
            assert_eq!(k.p, [pts[i].x, pts[i].y, pts[i].z]);
        }
        want.sort_by_key(|k| (k.key, k.index));
        assert_eq!(want, got);
        // Keys follow the Z-curve: a coarse cell's points come together.
        let cell = |k: &Keyed| k.key >> (3 * BITS - 3);
        let changes = got.windows(2).filter(|w| cell(&w[0]) != cell(&w[1])).count();
        assert!(changes <= 7, "{changes}");
    }

    #[test]
    fn empty_and_single() {
        assert!(z_order(&[]).is_empty());
        let one = z_order(&[Point3::new(1.0, 2.0, 3.0)]);
        assert_eq!((one[0].index, one[0].p, one[0].key), (0, [1.0, 2.0, 3.0], 0));
    }
}
