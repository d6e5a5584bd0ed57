//! The colour bar beside a scalar render: the map from the low value (bottom) to the high one
//! (top) with their labels, zero marked on the diverging map, and a swatch of the NaN colour
//! with the NaN count when there are any. Labels use the built-in 5×7 pixel font
//! (`font`), scaled by whole pixels; [`draw_text`] is public for captions under pictures.

use meridian_mesh_core::io::colormap::ColorMap;

use crate::color::srgb8;
use crate::font::glyph;
use crate::image::Image;

/// Width of a character cell in font pixels (5 plus a gap).
const ADVANCE: i64 = 6;

/// Characters of the longest label (`-1.23e-300`).
const LABEL_CHARS: i64 = 10;

/// Draws `text` with its top-left corner at `(x, y)`, each font pixel `scale` pixels square;
/// characters without a glyph are drawn as blanks.
pub fn draw_text(img: &mut Image, x: i64, y: i64, scale: i64, text: &str, color: [u8; 3]) {
    for (n, c) in text.chars().enumerate() {
        let rows = glyph(c).unwrap_or([0; 7]);
        for (r, bits) in rows.iter().enumerate() {
            for col in 0..5 {
                if bits & (0x10 >> col) != 0 {
                    for dy in 0..scale {
                        for dx in 0..scale {
                            let px = x + (n as i64 * ADVANCE + col) * scale + dx;
                            img.set(px, y + r as i64 * scale + dy, color);
                        }
                    }
                }
            }
        }
    }
}

/// A value in at most [`LABEL_CHARS`] characters: three significant digits, plain between
/// 0.001 and 10⁵, else with an exponent (`1.23e-5`).
pub fn label(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return if v == 0.0 { "0".into() } else { "NaN".into() };
    }
    let mag = v.abs().log10().floor() as i32;
    if (-3..5).contains(&mag) {
        let decimals = (2 - mag).max(0) as usize;
        format!("{v:.decimals$}")
    } else {
        let s = format!("{v:.2e}");
        s.replace("e-0", "e-").replace("e0", "e")
    }
}

/// Font scale for an image `height` pixels tall (1 below 300 pixels).
pub fn scale(height: u32) -> i64 {
    i64::from(height / 300).clamp(1, 8)
}

/// Width in pixels the colour bar needs in an image `height` pixels tall.
pub fn width(height: u32) -> u32 {
    let s = scale(height);
    // Margin, bar, gap, labels, margin.
    ((3 + 6 + 2 + ADVANCE * LABEL_CHARS + 2) * s) as u32
}

/// What the bar shows.
pub struct Legend {
    /// The map.
    pub map: ColorMap,
    /// Values at the bottom and the top.
    pub range: (f64, f64),
    /// Non-finite values (a NaN swatch and count are drawn when positive).
    pub nan: usize,
}

/// Draws the bar in the `width(height)` columns starting at `x0` (the image's right side).
pub fn draw(img: &mut Image, x0: u32, legend: &Legend) {
    let s = scale(img.height());
    let h = i64::from(img.height());
    let text = [40, 40, 40];
    let (x_bar, bar_w) = (i64::from(x0) + 3 * s, 6 * s);
    let x_text = x_bar + bar_w + 2 * s;
    let (top, bottom) = (h / 10, h - h / 10 - if legend.nan > 0 { 12 * s } else { 0 });
    let span = (bottom - top).max(1);
    for y in top..=bottom {
        let t = (bottom - y) as f64 / span as f64;
        let c = srgb8(legend.map.color(t));
        for x in x_bar..x_bar + bar_w {
            img.set(x, y, c);
        }
    }
    let glyph_h = 7 * s;
    let (lo, hi) = legend.range;
    draw_text(img, x_text, top, s, &label(hi), text);
    draw_text(img, x_text, bottom - glyph_h + 1, s, &label(lo), text);
    if legend.map == ColorMap::Diverging && lo < 0.0 && hi > 0.0 {
        let y0 = bottom - ((0.0 - lo) / (hi - lo) * span as f64).round() as i64;
        // A dark line across the bar at zero.
        for x in x_bar..x_bar + bar_w {
            for dy in 0..s {
                img.set(x, y0 + dy - s / 2, text);
            }
        }
        draw_text(img, x_text, y0 - glyph_h / 2, s, "0", text);
    }
    if legend.nan > 0 {
        let y = bottom + 4 * s;
        let c = srgb8(legend.map.nan_color());
        for yy in y..y + 7 * s {
            for x in x_bar..x_bar + bar_w {
                img.set(x, yy, c);
            }
        }
        draw_text(img, x_text, y, s, &format!("NaN {}", legend.nan), text);
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    #[test]
    fn labels_fit_and_read_back() {
        for v in [0.0, 1.0, -1.0, 0.001234, 12345.6, -98765.4, 1e-300, -1.5e-7, 2.71, 99999.0] {
            let l = label(v);
            assert!(l.len() as i64 <= LABEL_CHARS && l.chars().all(|c| glyph(c).is_some()), "{l}");
            let back: f64 = l.parse().unwrap();
            assert!((back - v).abs() <= 0.006 * v.abs(), "{v} -> {l}");
        }
        assert_eq!(
            (label(0.5), label(-12.0), label(2.5e-5)),
            ("0.500".into(), "-12.0".into(), "2.50e-5".into())
        );
    }

    #[test]
    fn the_bar_runs_from_low_to_high_colour() {
        let mut img = Image::filled(200, 120, [255; 3]).unwrap();
        let legend = Legend { map: ColorMap::Viridis, range: (0.0, 1.0), nan: 3 };
        draw(&mut img, 200 - width(120), &legend);
        let x = 200 - width(120) + 5;
        assert_eq!(img.pixel(x, 12), srgb8(ColorMap::Viridis.color(1.0)));
        let nan_y = (120 - 12 - 12 + 4 + 2) as u32;
        assert_eq!(img.pixel(x, nan_y), srgb8(ColorMap::Viridis.nan_color()));
        // Some label pixels are drawn in the text colour.
        assert!((0..120).any(|y| (x + 8..200).any(|x| img.pixel(x, y) == [40, 40, 40])));
    }
}
