//! A perceptually ordered colour map (viridis-like) for baking scalars into vertex colours.
//!
//! Values map linearly from a range `[lo, hi]` to `[0, 1]` (clamped), then through a
//! piecewise-linear map over nine control colours sampled from viridis (dark purple → blue →
//! green → yellow). The range is chosen by [`ColorRange`]: by default the 1st to 99th
//! percentile of the finite values, so one outlier does not paint everything else one colour
//! (values beyond it get the end colours and are counted); the full min..max, or a fixed range.
//! A constant field maps to the middle colour; NaN or infinite values get grey. This is the one
//! colour code of the workspace: every GLB with baked values goes through [`bake_range`], and
//! the renderer (`meridian-render`) maps its pixels through [`ColorMap`] and [`value_range`].
//!
//! Signed values (curvatures, differences) read better on a diverging map: [`ColorMap::Diverging`]
//! is Moreland's "cool to warm" (2009; matplotlib's `coolwarm`), nine control colours computed by
//! his Msh interpolation between sRGB (59, 76, 192) and (180, 4, 38) through the neutral
//! (0.865, 0.865, 0.865), with its range made symmetric about zero ([`ColorMap::fit`]) so that
//! zero is always the neutral middle. [`ColorMap::auto`] picks it when a range has both signs.

/// Nine control colours (sRGB in `[0, 1]`), evenly spaced along the map.
const TABLE: [[f32; 3]; 9] = [
    [0.267, 0.005, 0.329],
    [0.283, 0.141, 0.458],
    [0.254, 0.265, 0.530],
    [0.207, 0.372, 0.553],
    [0.164, 0.471, 0.558],
    [0.128, 0.567, 0.551],
    [0.135, 0.659, 0.518],
    [0.478, 0.821, 0.319],
    [0.993, 0.906, 0.144],
];

/// Nine control colours of the diverging map (see the module docs), evenly spaced.
const DIVERGING: [[f32; 3]; 9] = [
    [0.231, 0.298, 0.753],
    [0.384, 0.509, 0.917],
    [0.553, 0.689, 0.995],
    [0.722, 0.814, 0.976],
    [0.865, 0.865, 0.865],
    [0.959, 0.770, 0.678],
    [0.958, 0.603, 0.482],
    [0.870, 0.379, 0.300],
    [0.706, 0.016, 0.149],
];

/// Grey used for non-finite values.
pub const NAN_COLOR: [f32; 4] = [0.5, 0.5, 0.5, 1.0];

/// Green used for non-finite values on the diverging map, whose blue-grey-red has no green
/// (its neutral middle is too close to grey).
pub const DIVERGING_NAN_COLOR: [f32; 4] = [0.2, 0.75, 0.2, 1.0];

/// The colour at `t` in `[0, 1]` (clamped), opaque RGBA.
pub fn viridis(t: f64) -> [f32; 4] {
    table_color(&TABLE, t, NAN_COLOR)
}

/// Piecewise-linear interpolation of `table` at `t` (clamped); `nan` for non-finite `t`.
fn table_color(table: &[[f32; 3]; 9], t: f64, nan: [f32; 4]) -> [f32; 4] {
    let t = if t.is_finite() { t.clamp(0.0, 1.0) } else { return nan };
    let x = t * (table.len() - 1) as f64;
    let i = (x.floor() as usize).min(table.len() - 2);
    let w = (x - i as f64) as f32;
    let (a, b) = (table[i], table[i + 1]);
    [a[0] + w * (b[0] - a[0]), a[1] + w * (b[1] - a[1]), a[2] + w * (b[2] - a[2]), 1.0]
}

/// A colour map of the workspace.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ColorMap {
    /// Perceptually ordered, dark purple to yellow: for values of one sign (distances, areas).
    #[default]
    Viridis,
    /// Cool to warm through a neutral middle at zero: for signed values (curvatures, errors).
    Diverging,
}

impl ColorMap {
    /// The map's name, for summaries.
    pub fn name(self) -> &'static str {
        match self {
            Self::Viridis => MAP_NAME,
            Self::Diverging => "coolwarm",
        }
    }

    /// The colour at `t` in `[0, 1]` (clamped), opaque sRGB; [`Self::nan_color`] for
    /// non-finite `t`.
    pub fn color(self, t: f64) -> [f32; 4] {
        match self {
            Self::Viridis => viridis(t),
            Self::Diverging => table_color(&DIVERGING, t, DIVERGING_NAN_COLOR),
        }
    }

    /// The colour of non-finite values, one the map itself never shows.
    pub fn nan_color(self) -> [f32; 4] {
        match self {
            Self::Viridis => NAN_COLOR,
            Self::Diverging => DIVERGING_NAN_COLOR,
        }
    }

    /// [`Self::Diverging`] when `lo < 0 < hi` (values of both signs), else [`Self::Viridis`].
    pub fn auto(lo: f64, hi: f64) -> Self {
        if lo < 0.0 && hi > 0.0 { Self::Diverging } else { Self::Viridis }
    }

    /// The range this map shows for values in `(lo, hi)`: as given for viridis; symmetric about
    /// zero (`±max(|lo|, |hi|)`) for the diverging map, so zero is its neutral middle.
    pub fn fit(self, lo: f64, hi: f64) -> (f64, f64) {
        match self {
            Self::Viridis => (lo, hi),
            Self::Diverging => {
                let m = lo.abs().max(hi.abs());
                (-m, m)
            }
        }
    }
}

/// The range used to normalise `values`: min and max of the finite entries (`None` if none).
pub fn finite_range(values: &[f64]) -> Option<(f64, f64)> {
    values.iter().filter(|v| v.is_finite()).fold(None, |r, &v| match r {
        None => Some((v, v)),
        Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
    })
}

/// The name of the colour map, for summaries.
pub const MAP_NAME: &str = "viridis";

/// Which values map onto the two ends of the colour map.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ColorRange {
    /// The finite minimum and maximum.
    Full,
    /// The `p`-th and `(100 − p)`-th percentiles of the finite values (linear interpolation
    /// between ranks, numpy's default), `p` in `[0, 50)`.
    Clip(f64),
    /// A fixed `(lo, hi)`, `lo < hi`.
    Fixed(f64, f64),
}

impl Default for ColorRange {
    /// The 1st to 99th percentile.
    fn default() -> Self {
        Self::Clip(1.0)
    }
}

/// Colours baked by [`bake_range`] and what they mean.
#[derive(Clone, Debug, PartialEq)]
pub struct Baked {
    /// One colour per value.
    pub colors: Vec<[f32; 4]>,
    /// The values at the two ends of the map (`None` without finite values).
    pub range: Option<(f64, f64)>,
    /// Finite values below and above the range (drawn in the end colours).
    pub below: usize,
    /// See `below`.
    pub above: usize,
}

/// The `p`-th percentile (`0 ≤ p ≤ 100`) of ascending `sorted` values by linear interpolation
/// between ranks (numpy's default); `None` when empty.
pub fn percentile(sorted: &[f64], p: f64) -> Option<f64> {
    let n = sorted.len();
    if n == 0 {
        return None;
    }
    let x = (p / 100.0).clamp(0.0, 1.0) * (n - 1) as f64;
    let i = (x.floor() as usize).min(n - 1);
    let j = (i + 1).min(n - 1);
    Some(sorted[i] + (x - i as f64) * (sorted[j] - sorted[i]))
}

/// Colours for `values` over the range `range` chooses (see the module docs).
///
/// # Errors
/// [`MeshError::InvalidArgument`] for a clip percentage outside `[0, 50)` or a fixed range that
/// is not finite with `lo < hi`.
pub fn bake_range(values: &[f64], range: ColorRange) -> Result<Baked> {
    let Some((lo, hi)) = value_range(values, range)? else {
        return Ok(unranged(values));
    };
    let colors = values
        .iter()
        .map(|&v| match v {
            _ if !v.is_finite() => NAN_COLOR,
            _ if hi > lo => viridis((v - lo) / (hi - lo)),
            _ => viridis(0.5),
        })
        .collect();
    let (below, above) = count_outside(values, lo, hi);
    Ok(Baked { colors, range: Some((lo, hi)), below, above })
}

/// The values `range` chooses for the two ends of a map over `values` (see the module docs);
/// `None` when no value is finite. `lo == hi` for a constant field.
///
/// # Errors
/// [`MeshError::InvalidArgument`] for a clip percentage outside `[0, 50)` or a fixed range that
/// is not finite with `lo < hi`.
pub fn value_range(values: &[f64], range: ColorRange) -> Result<Option<(f64, f64)>> {
    Ok(match range {
        ColorRange::Full => finite_range(values),
        ColorRange::Clip(p) => {
            if !(0.0..50.0).contains(&p) {
                return Err(MeshError::InvalidArgument(format!(
                    "colour clip {p}%: give a percentage in [0, 50) cut from each end"
                )));
            }
            let mut sorted: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
            sorted.sort_unstable_by(f64::total_cmp);
            percentile(&sorted, p).zip(percentile(&sorted, 100.0 - p))
        }
        ColorRange::Fixed(lo, hi) => {
            if !(lo.is_finite() && hi.is_finite() && lo < hi) {
                return Err(MeshError::InvalidArgument(format!(
                    "colour range {lo},{hi}: give finite MIN,MAX with MIN < MAX"
                )));
            }
            Some((lo, hi))
        }
    })
}

/// The finite values below `lo` and above `hi` (drawn in the end colours).
pub fn count_outside(values: &[f64], lo: f64, hi: f64) -> (usize, usize) {
    let finite = || values.iter().filter(|v| v.is_finite());
    (finite().filter(|&&v| v < lo).count(), finite().filter(|&&v| v > hi).count())
}

/// No finite value: everything grey.
fn unranged(values: &[f64]) -> Baked {
    Baked { colors: vec![NAN_COLOR; values.len()], range: None, below: 0, above: 0 }
}

/// Colours for `values` over their full finite min..max ([`ColorRange::Full`]).
pub fn bake(values: &[f64]) -> Vec<[f32; 4]> {
    bake_range(values, ColorRange::Full).map(|b| b.colors).unwrap_or_default()
}

use crate::error::{MeshError, Result};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentiles_and_clipping_ignore_one_outlier() {
        // 0, 1, …, 100: the 1st and 99th percentiles are exactly 1 and 99.
        let mut v: Vec<f64> = (0..=100).map(f64::from).collect();
        let sorted = v.clone();
        assert_eq!((percentile(&sorted, 1.0), percentile(&sorted, 99.0)), (Some(1.0), Some(99.0)));
        assert_eq!(percentile(&sorted, 50.0), Some(50.0));
        assert_eq!(percentile(&[], 50.0), None);
        v.push(1e9);
        let clipped = bake_range(&v, ColorRange::default()).unwrap();
        let (lo, hi) = clipped.range.unwrap();
        assert!((lo - 1.01).abs() < 1e-9 && (hi - 99.99).abs() < 1e-9, "{lo} {hi}");
        assert_eq!((clipped.below, clipped.above), (2, 2));
        // Clipped, the middle value is mid-map; with the full range it is at the dark end.
        assert_eq!(clipped.colors[50], viridis((50.0 - lo) / (hi - lo)));
        let full = bake_range(&v, ColorRange::Full).unwrap();
        assert_eq!(full.range, Some((0.0, 1e9)));
        assert!(full.colors[50][1] < viridis(0.01)[1]);
        let fixed = bake_range(&v, ColorRange::Fixed(0.0, 10.0)).unwrap();
        assert_eq!((fixed.below, fixed.above), (0, 91));
        assert!(bake_range(&v, ColorRange::Clip(50.0)).is_err());
        assert!(bake_range(&v, ColorRange::Fixed(1.0, 1.0)).is_err());
        assert!(bake_range(&[f64::NAN], ColorRange::default()).unwrap().range.is_none());
    }

    #[test]
    fn ends_and_ordering() {
        assert_eq!(viridis(0.0)[..3], TABLE[0]);
        assert_eq!(viridis(1.0)[..3], TABLE[8]);
        assert_eq!(viridis(-3.0), viridis(0.0));
        let c = bake(&[0.0, 1.0, f64::NAN, 0.5]);
        assert_eq!(c[0], viridis(0.0));
        assert_eq!(c[1], viridis(1.0));
        assert_eq!(c[2], NAN_COLOR);
        assert_eq!(bake(&[2.0, 2.0])[0], viridis(0.5));
        // Brightness (green channel) increases along the map.
        assert!((0..10).all(|k| viridis(k as f64 / 10.0)[1] < viridis((k + 1) as f64 / 10.0)[1]));
    }

    #[test]
    fn diverging_map_is_neutral_at_zero_and_symmetric() {
        let d = ColorMap::Diverging;
        assert_eq!(ColorMap::auto(-1.0, 3.0), d);
        assert_eq!(ColorMap::auto(0.0, 3.0), ColorMap::Viridis);
        assert_eq!(d.fit(-1.0, 3.0), (-3.0, 3.0));
        assert_eq!(ColorMap::Viridis.fit(-1.0, 3.0), (-1.0, 3.0));
        // Zero maps to the neutral grey; the ends are blue and red.
        let mid = d.color(0.5);
        assert!((mid[0] - mid[1]).abs() < 1e-6 && (mid[1] - mid[2]).abs() < 1e-6);
        assert!(d.color(0.0)[2] > d.color(0.0)[0] && d.color(1.0)[0] > d.color(1.0)[2]);
        // Lightness falls from the middle towards both ends (Rec. 709 luma as a proxy).
        let luma = |c: [f32; 4]| 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
        assert!(
            (0..4).all(|k| luma(d.color(k as f64 / 8.0)) < luma(d.color((k + 1) as f64 / 8.0)))
        );
        assert!(
            (4..8).all(|k| luma(d.color(k as f64 / 8.0)) > luma(d.color((k + 1) as f64 / 8.0)))
        );
        // The NaN colour is none of the map's colours.
        let far = |c: [f32; 4]| {
            (0..=64).all(|k| {
                let m = d.color(k as f64 / 64.0);
                (0..3).map(|i| (m[i] - c[i]).abs()).sum::<f32>() > 0.3
            })
        };
        assert!(far(d.nan_color()) && d.color(f64::NAN) == d.nan_color());
        assert_eq!(value_range(&[f64::NAN], ColorRange::Full).unwrap(), None);
        assert_eq!(count_outside(&[0.0, 5.0, f64::NAN, -2.0], -1.0, 1.0), (1, 1));
    }
}
