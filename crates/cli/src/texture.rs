//! The checkerboard texture `meridian param --texture` writes next to a mesh with UVs: equal
//! squares show the parameterisation's angle and area distortion at a glance.

use std::path::Path;

use crate::error::{CliError, CliResult};

/// Writes a `size × size` RGB PNG of `checks × checks` squares (light grey and dark blue).
///
/// # Errors
/// [`CliError::Usage`] when `checks` is 0 or larger than `size`; [`CliError::Io`] when the file
/// cannot be written.
pub fn write_checkerboard(path: &Path, size: u32, checks: u32) -> CliResult {
    std::fs::write(path, checkerboard_png(size, checks)?).map_err(CliError::io(path))
}

/// The PNG bytes of [`write_checkerboard`].
///
/// # Errors
/// As [`write_checkerboard`].
pub fn checkerboard_png(size: u32, checks: u32) -> CliResult<Vec<u8>> {
    if checks == 0 || checks > size {
        return Err(CliError::Usage(format!(
            "--checks {checks}: give between 1 and {size} squares per side"
        )));
    }
    // The renderer's checkerboard colours, so a textured mesh and its render look alike.
    let [light, dark] =
        meridian_render::CHECKER.map(|c| [0, 1, 2].map(|k| (c[k] * 255.0).round() as u8));
    let mut pixels = Vec::with_capacity((size * size * 3) as usize);
    for y in 0..size {
        for x in 0..size {
            let (cx, cy) = (x * checks / size, y * checks / size);
            pixels.extend_from_slice(if (cx + cy) % 2 == 0 { &light } else { &dark });
        }
    }
    let mut out = Vec::new();
    let encode = |out: &mut Vec<u8>| -> Result<(), png::EncodingError> {
        let mut encoder = png::Encoder::new(out, size, size);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        encoder.write_header()?.write_image_data(&pixels)
    };
    encode(&mut out).map_err(|e| CliError::Usage(format!("encoding the checkerboard PNG: {e}")))?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    #[test]
    fn checkerboard_decodes_to_alternating_squares() {
        let bytes = checkerboard_png(64, 4).unwrap();
        let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
        let mut reader = decoder.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!((info.width, info.height), (64, 64));
        let px = |x: usize, y: usize| &buf[(y * 64 + x) * 3..(y * 64 + x) * 3 + 3];
        // 16-pixel squares: the colour flips between neighbouring squares and repeats diagonally.
        assert_eq!(px(0, 0), px(16, 16));
        assert_ne!(px(0, 0), px(16, 0));
        assert_eq!(px(15, 15), px(0, 0));
        assert!(checkerboard_png(8, 0).is_err() && checkerboard_png(8, 9).is_err());
    }
}
