//! Morton (Z-curve) order of points: a processing order that keeps spatial neighbours together,
//! so that batched queries walking a tree find its nodes and leaves still cached.
//!
//! Two forms: [`morton_order`] gives the indices (for callers that gather by them), and
//! [`morton_points`] gives the points themselves with their indices. The packet walks of the
//! winding numbers read a million queries in sequence, and gathering them through a sorted index
//! array costs a cache (and TLB) miss per point, so there the points travel with their keys. Its
//! first pass, in parallel over fixed chunks of the input, counts each chunk's points into the
//! `BUCKET_BITS` leading bits of the key (coarse cells of the box) and copies them out grouped
//! by cell; a second, in parallel over the cells, gathers each cell's pieces (one contiguous run
//! per chunk) and sorts them, small enough to stay in cache. Its grid is coarser (2¹⁰ per axis,
//! a `u32` key: the record stays 32 bytes), which is all a packet of a few dozen queries needs.
//!
//! ```
//! use meridian_mesh_core::{nalgebra::Point3, spatial::{MortonGrid, morton_order}};
//! let pts = [Point3::new(1.0, 1.0, 0.0), Point3::new(0.0, 0.0, 0.0), Point3::new(1.0, 0.0, 0.0)];
//! assert_eq!(morton_order(&pts, MortonGrid::PerAxis), vec![1, 2, 0]);
//! ```

use nalgebra::Point3;
use rayon::prelude::*;

/// Largest cell coordinate of the 2²¹-per-axis grid.
const MAX_CELL: u64 = (1 << 21) - 1;

/// How [`morton_order`] lays its 2²¹ × 2²¹ × 2²¹ grid of cells over the points' bounding box.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MortonGrid {
    /// 2²¹ cells along every side of the box: the finest split of every axis.
    PerAxis,
    /// Cubic cells, 2²¹ along the longest side: a run of codes stays compact in space whatever
    /// the box's aspect ratio.
    Cubic,
}

/// Point indices sorted by the Morton code of their cell in `grid` over the points' bounding
/// box, ties by index: a total order, hence the same for any thread count. Non-finite
/// coordinates land in the grid's first or last cell (callers check their inputs).
pub fn morton_order(points: &[Point3<f64>], grid: MortonGrid) -> Vec<u32> {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in points {
        for d in 0..3 {
            lo[d] = lo[d].min(p[d]);
            hi[d] = hi[d].max(p[d]);
        }
    }
    let per_axis = |d: usize| if hi[d] > lo[d] { MAX_CELL as f64 / (hi[d] - lo[d]) } else { 0.0 };
    let scale = match grid {
        MortonGrid::PerAxis => [0, 1, 2].map(per_axis),
        MortonGrid::Cubic => {
            let extent = (0..3).map(|d| hi[d] - lo[d]).fold(0.0, f64::max);
            [if extent > 0.0 { MAX_CELL as f64 / extent } else { 0.0 }; 3]
        }
    };
    let mut keyed: Vec<(u64, u32)> = points
        .par_iter()
        .enumerate()
        .map(|(i, p)| {
            // `as` saturates: NaN goes to 0, overflow to the last cell.
            let c = [0, 1, 2].map(|d| (((p[d] - lo[d]) * scale[d]) as u64).min(MAX_CELL));
            (spread(c[0]) | spread(c[1]) << 1 | spread(c[2]) << 2, i as u32)
        })
        .collect();
    keyed.par_sort_unstable();
    keyed.into_iter().map(|(_, i)| i).collect()
}

/// Bits of [`morton_points`]' cell coordinate per axis.
const POINT_BITS: u32 = 10;
/// Leading key bits that pick a coarse cell of [`morton_points`]' first pass (`2^12` cells of
/// `16³`).
const BUCKET_BITS: u32 = 12;
/// Input points per chunk of [`morton_points`]' first pass (fixed, so that the pieces do not
/// depend on the thread count).
const CHUNK: usize = 1 << 16;

/// A point of [`morton_points`]: its Morton key, its index in the input, its coordinates.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MortonPoint {
    /// The Morton code of its cell in the `2^10`-per-axis grid over the points' box.
    pub key: u32,
    /// Index of the point in the input.
    pub index: u32,
    /// Coordinates.
    pub p: [f64; 3],
}

/// The points in Morton order over their bounding box (a `2^10` grid per axis, the
/// [`MortonGrid::PerAxis`] layout), ties by index: the total order of `(key, index)`, hence the
/// same for any thread count. Coordinates must be finite (callers check them).
///
/// ```
/// use meridian_mesh_core::{nalgebra::Point3, spatial::morton_points};
/// let pts = [Point3::new(1.0, 1.0, 0.0), Point3::new(0.0, 0.0, 0.0), Point3::new(1.0, 0.0, 0.0)];
/// let sorted = morton_points(&pts);
/// assert_eq!(sorted.iter().map(|k| k.index).collect::<Vec<_>>(), vec![1, 2, 0]);
/// assert_eq!(sorted[0].p, [0.0, 0.0, 0.0]);
/// ```
pub fn morton_points(points: &[Point3<f64>]) -> Vec<MortonPoint> {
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
    let cells = f64::from((1u32 << POINT_BITS) - 1);
    let scale = [0, 1, 2].map(|d| if hi[d] > lo[d] { cells / (hi[d] - lo[d]) } else { 0.0 });
    let key = |p: &Point3<f64>| {
        // `as` saturates, and the top cell takes the box's upper face; ten bits spread into 30.
        let c = [0, 1, 2].map(|d| (((p[d] - lo[d]) * scale[d]) as u64).min(cells as u64));
        (spread(c[0]) | spread(c[1]) << 1 | spread(c[2]) << 2) as u32
    };
    let shift = 3 * POINT_BITS - BUCKET_BITS;
    let buckets = 1usize << BUCKET_BITS;
    // First pass: every chunk grouped by cell, with its per-cell starts.
    let pieces: Vec<(Vec<MortonPoint>, Vec<u32>)> = points
        .par_chunks(CHUNK)
        .enumerate()
        .map(|(c, chunk)| {
            let keyed: Vec<MortonPoint> = chunk
                .iter()
                .enumerate()
                .map(|(j, p)| MortonPoint {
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
            let mut grouped = vec![MortonPoint::default(); keyed.len()];
            for k in keyed {
                let b = (k.key >> shift) as usize;
                grouped[next[b] as usize] = k;
                next[b] += 1;
            }
            (grouped, start)
        })
        .collect();
    // Second pass: every cell's output slice, filled from its pieces and sorted.
    let mut out = vec![MortonPoint::default(); points.len()];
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

/// The 21 low bits of `x`, two zero bits between each.
fn spread(mut x: u64) -> u64 {
    x &= MAX_CELL;
    x = (x | x << 32) & 0x001f_0000_0000_ffff;
    x = (x | x << 16) & 0x001f_0000_ff00_00ff;
    x = (x | x << 8) & 0x100f_00f0_0f00_f00f;
    x = (x | x << 4) & 0x10c3_0c30_c30c_30c3;
    x = (x | x << 2) & 0x1249_2492_4924_9249;
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spread_interleaves() {
        assert_eq!(spread(0b111), 0b1001001);
        assert_eq!(spread(MAX_CELL).count_ones(), 21);
    }

    #[test]
    fn grid_comes_out_in_z_order() {
        // A 4×4×4 grid listed x-fastest: the Z-curve visits each 2×2×2 octant before the next.
        let pts: Vec<_> = (0..64)
            .map(|i| Point3::new(f64::from(i % 4), f64::from((i / 4) % 4), f64::from(i / 16)))
            .collect();
        let order = morton_order(&pts, MortonGrid::PerAxis);
        assert_eq!(order, morton_order(&pts, MortonGrid::Cubic), "a cube: both grids agree");
        let mut seen = order.clone();
        seen.sort_unstable();
        assert_eq!(seen, (0..64).collect::<Vec<u32>>());
        for octant in order.chunks(8) {
            let first = pts[octant[0] as usize].map(|x| (x / 2.0).floor());
            assert!(octant.iter().all(|&i| pts[i as usize].map(|x| (x / 2.0).floor()) == first));
        }
        assert_eq!(order[..2], [0, 1]);
    }

    /// The two passes give the plain sort by `(key, index)`, whatever the thread count.
    #[test]
    fn morton_points_are_the_order_of_a_plain_sort() {
        let mut s = 7u64;
        let mut next = || {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        // More than one chunk, duplicates and a flat axis.
        let mut pts: Vec<Point3<f64>> =
            (0..CHUNK + 5000).map(|_| Point3::new(next(), 3.0 * next(), 0.5)).collect();
        pts[17] = pts[CHUNK + 3];
        let got = morton_points(&pts);
        let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().expect("pool");
        assert_eq!(one.install(|| morton_points(&pts)), got);
        let mut want = got.clone();
        want.sort_by_key(|k| k.index);
        for (i, k) in want.iter().enumerate() {
            assert_eq!(k.index as usize, i);
            assert_eq!(k.p, [pts[i].x, pts[i].y, pts[i].z]);
        }
        want.sort_by_key(|k| (k.key, k.index));
        assert_eq!(want, got);
        // Keys follow the Z-curve: a coarse cell's points come together.
        let cell = |k: &MortonPoint| k.key >> (3 * POINT_BITS - 3);
        let changes = got.windows(2).filter(|w| cell(&w[0]) != cell(&w[1])).count();
        assert!(changes <= 7, "{changes}");
        assert!(morton_points(&[]).is_empty());
        let one = morton_points(&[Point3::new(1.0, 2.0, 3.0)]);
        assert_eq!((one[0].index, one[0].p, one[0].key), (0, [1.0, 2.0, 3.0], 0));
    }

    #[test]
    fn ties_and_degenerate_boxes_keep_input_order() {
        let pts = vec![Point3::new(2.0, 2.0, 2.0); 5];
        for grid in [MortonGrid::PerAxis, MortonGrid::Cubic] {
            assert_eq!(morton_order(&pts, grid), vec![0, 1, 2, 3, 4]);
            assert!(morton_order(&[], grid).is_empty());
        }
    }
}
