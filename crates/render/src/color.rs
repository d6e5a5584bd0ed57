//! sRGB ↔ linear light. Shading and the averaging of supersamples happen in linear light (an
//! average of sRGB values darkens edges); tables keep the conversions out of the per-sample cost.

use std::sync::OnceLock;

/// Entries of the linear → sRGB table (more than 8 bits so dark gradients do not band).
const TO_SRGB_STEPS: usize = 4096;

fn decode(c: f64) -> f64 {
    if c <= 0.04045 { c / 12.92 } else { ((c + 0.055) / 1.055).powf(2.4) }
}

fn encode(c: f64) -> f64 {
    if c <= 0.003_130_8 { 12.92 * c } else { 1.055 * c.powf(1.0 / 2.4) - 0.055 }
}

/// Linear value of an sRGB component in `[0, 1]` (clamped), exact to the 8-bit step.
pub fn to_linear(c: f32) -> f32 {
    static TABLE: OnceLock<[f32; 256]> = OnceLock::new();
    let t = TABLE.get_or_init(|| std::array::from_fn(|i| decode(i as f64 / 255.0) as f32));
    // `+ 0.5` then truncation rounds the non-negative index (faster than `round`).
    t[(c.clamp(0.0, 1.0) * 255.0 + 0.5) as usize]
}

/// The 8-bit sRGB value of a linear component (clamped to `[0, 1]`).
pub fn to_srgb8(c: f32) -> u8 {
    static TABLE: OnceLock<Vec<u8>> = OnceLock::new();
    let t = TABLE.get_or_init(|| {
        (0..TO_SRGB_STEPS)
            .map(|i| (encode(i as f64 / (TO_SRGB_STEPS - 1) as f64) * 255.0).round() as u8)
            .collect()
    });
    t[(c.clamp(0.0, 1.0) * (TO_SRGB_STEPS - 1) as f32 + 0.5) as usize]
}

/// [`to_linear`] of the first three components of an sRGB(A) colour.
pub fn linear_rgb(c: [f32; 4]) -> [f32; 3] {
    [to_linear(c[0]), to_linear(c[1]), to_linear(c[2])]
}

/// An 8-bit sRGB colour from components in `[0, 1]`.
pub fn srgb8(c: [f32; 4]) -> [u8; 3] {
    [0, 1, 2].map(|k| (c[k].clamp(0.0, 1.0) * 255.0).round() as u8)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_is_exact_on_8_bit_values() {
        assert!((0..=255u8).all(|v| to_srgb8(to_linear(f32::from(v) / 255.0)) == v));
        assert_eq!((to_linear(0.0), to_linear(1.0)), (0.0, 1.0));
        // Half linear light is sRGB 188, not 128.
        assert_eq!(to_srgb8(0.5), 188);
    }
}
