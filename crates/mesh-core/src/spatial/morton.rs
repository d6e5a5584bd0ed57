//! Morton (Z-curve) order of points: a processing order that keeps spatial neighbours together,
//! so that batched queries walking a tree find its nodes and leaves still cached.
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

    #[test]
    fn ties_and_degenerate_boxes_keep_input_order() {
        let pts = vec![Point3::new(2.0, 2.0, 2.0); 5];
        for grid in [MortonGrid::PerAxis, MortonGrid::Cubic] {
            assert_eq!(morton_order(&pts, grid), vec![0, 1, 2, 3, 4]);
            assert!(morton_order(&[], grid).is_empty());
        }
    }
}
