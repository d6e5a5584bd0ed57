//! A perceptually ordered colour map (viridis-like) for baking scalars into vertex colours.
//!
//! Values map linearly from `[min, max]` of their finite entries to `[0, 1]`, then through a
//! piecewise-linear map over nine control colours sampled from viridis (dark purple → blue →
//! green → yellow). A constant field maps to the middle colour; NaN or infinite values get grey.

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

/// Grey used for non-finite values.
pub const NAN_COLOR: [f32; 4] = [0.5, 0.5, 0.5, 1.0];

/// The colour at `t` in `[0, 1]` (clamped), opaque RGBA.
pub fn viridis(t: f64) -> [f32; 4] {
    let t = if t.is_finite() { t.clamp(0.0, 1.0) } else { return NAN_COLOR };
    let x = t * (TABLE.len() - 1) as f64;
    let i = (x.floor() as usize).min(TABLE.len() - 2);
    let w = (x - i as f64) as f32;
    let (a, b) = (TABLE[i], TABLE[i + 1]);
    [a[0] + w * (b[0] - a[0]), a[1] + w * (b[1] - a[1]), a[2] + w * (b[2] - a[2]), 1.0]
}

/// The range used to normalise `values`: min and max of the finite entries (`None` if none).
pub fn finite_range(values: &[f64]) -> Option<(f64, f64)> {
    values.iter().filter(|v| v.is_finite()).fold(None, |r, &v| match r {
        None => Some((v, v)),
        Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
    })
}

/// Colours for `values` with the linear range mapping described in the module docs.
pub fn bake(values: &[f64]) -> Vec<[f32; 4]> {
    let range = finite_range(values);
    values
        .iter()
        .map(|&v| match range {
            _ if !v.is_finite() => NAN_COLOR,
            Some((lo, hi)) if hi > lo => viridis((v - lo) / (hi - lo)),
            _ => viridis(0.5),
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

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
}
