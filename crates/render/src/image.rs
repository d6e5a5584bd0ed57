//! An RGB image: PNG in and out, side-by-side grids, and a tolerant comparison for tests.

use std::path::Path;

use crate::error::{RenderError, Result};

/// Largest width or height, in pixels, of an image (16k).
pub const MAX_SIZE: u32 = 16_384;

/// An 8-bit sRGB image, rows top to bottom.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Image {
    width: u32,
    height: u32,
    rgb: Vec<u8>,
}

/// How two images of one size differ ([`Image::difference`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Difference {
    /// Mean absolute difference per channel, in `[0, 255]`.
    pub mean: f64,
    /// Largest absolute difference of a channel.
    pub max: u8,
    /// Fraction of pixels where some channel differs by more than 64 (a visibly other colour).
    pub changed: f64,
}

impl Image {
    /// A `width × height` image filled with `color`.
    ///
    /// # Errors
    /// [`RenderError::InvalidSize`] for a zero side or one beyond [`MAX_SIZE`].
    pub fn filled(width: u32, height: u32, color: [u8; 3]) -> Result<Self> {
        check_size(width, height)?;
        let rgb =
            color.iter().copied().cycle().take(3 * width as usize * height as usize).collect();
        Ok(Self { width, height, rgb })
    }

    /// An image from `3 · width · height` bytes of RGB rows.
    ///
    /// # Errors
    /// [`RenderError::InvalidSize`] for a bad size or a buffer of another length.
    pub fn from_rgb(width: u32, height: u32, rgb: Vec<u8>) -> Result<Self> {
        check_size(width, height)?;
        if rgb.len() != 3 * width as usize * height as usize {
            return Err(RenderError::InvalidSize {
                width,
                height,
                reason: format!("{} bytes of RGB for {} pixels", rgb.len(), width * height),
            });
        }
        Ok(Self { width, height, rgb })
    }

    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// The RGB bytes, rows top to bottom.
    pub fn rgb(&self) -> &[u8] {
        &self.rgb
    }

    /// The pixel at column `x`, row `y` (panics outside the image, like slice indexing).
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 3] {
        let i = 3 * (y as usize * self.width as usize + x as usize);
        [self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]]
    }

    /// Sets the pixel at `(x, y)`; outside the image nothing happens (drawing may overhang).
    pub fn set(&mut self, x: i64, y: i64, c: [u8; 3]) {
        if x >= 0 && y >= 0 && x < i64::from(self.width) && y < i64::from(self.height) {
            let i = 3 * (y as usize * self.width as usize + x as usize);
            self.rgb[i..i + 3].copy_from_slice(&c);
        }
    }

    pub(crate) fn rows_mut(&mut self) -> &mut [u8] {
        &mut self.rgb
    }

    /// The PNG bytes (8-bit RGB, fast deflate).
    ///
    /// # Errors
    /// [`RenderError::Png`] if the encoder fails (not expected for valid images).
    pub fn to_png(&self) -> Result<Vec<u8>> {
        let mut out = Vec::new();
        let mut encoder = png::Encoder::new(&mut out, self.width, self.height);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        encoder.set_compression(png::Compression::Fast);
        let png_err = |e: png::EncodingError| RenderError::Png(e.to_string());
        encoder.write_header().map_err(png_err)?.write_image_data(&self.rgb).map_err(png_err)?;
        Ok(out)
    }

    /// Writes [`Self::to_png`] to `path`.
    ///
    /// # Errors
    /// [`RenderError::Png`]; [`RenderError::Mesh`] wrapping the I/O error with the path.
    pub fn write_png(&self, path: impl AsRef<Path>) -> Result<()> {
        let path = path.as_ref();
        std::fs::write(path, self.to_png()?).map_err(|source| {
            RenderError::Mesh(meridian_mesh_core::MeshError::Io {
                path: path.to_path_buf(),
                source,
            })
        })
    }

    /// Decodes an 8-bit RGB or RGBA PNG (alpha dropped), e.g. a stored reference render.
    ///
    /// # Errors
    /// [`RenderError::Png`] for malformed data or another pixel format; [`RenderError::InvalidSize`]
    /// for a size beyond [`MAX_SIZE`].
    pub fn from_png(bytes: &[u8]) -> Result<Self> {
        let png_err = |e: png::DecodingError| RenderError::Png(e.to_string());
        let mut decoder = png::Decoder::new(std::io::Cursor::new(bytes));
        decoder.set_transformations(png::Transformations::EXPAND);
        let mut reader = decoder.read_info().map_err(png_err)?;
        let (width, height) = (reader.info().width, reader.info().height);
        check_size(width, height)?;
        let mut buf = vec![0; reader.output_buffer_size()];
        let frame = reader.next_frame(&mut buf).map_err(png_err)?;
        let channels = match (frame.color_type, frame.bit_depth) {
            (png::ColorType::Rgb, png::BitDepth::Eight) => 3,
            (png::ColorType::Rgba, png::BitDepth::Eight) => 4,
            (c, d) => return Err(RenderError::Png(format!("{c:?} {d:?}: expected 8-bit RGB"))),
        };
        let rgb = buf[..frame.buffer_size()]
            .chunks_exact(channels)
            .flat_map(|p| [p[0], p[1], p[2]])
            .collect();
        Self::from_rgb(width, height, rgb)
    }

    /// `images` side by side, `columns` per row, rows top to bottom, each cell the size of the
    /// largest image (smaller ones centred on `background`).
    ///
    /// # Errors
    /// [`RenderError::InvalidParameter`] for no images or zero columns;
    /// [`RenderError::InvalidSize`] when the grid would exceed [`MAX_SIZE`].
    pub fn grid(images: &[Image], columns: usize, background: [u8; 3]) -> Result<Self> {
        if images.is_empty() || columns == 0 {
            return Err(RenderError::InvalidParameter {
                name: "grid",
                reason: "give at least one image and one column".into(),
            });
        }
        let columns = columns.min(images.len());
        let rows = images.len().div_ceil(columns);
        let cw = images.iter().map(Image::width).max().unwrap_or(1);
        let ch = images.iter().map(Image::height).max().unwrap_or(1);
        let size = |cells: usize, side: u32| {
            u32::try_from(cells as u64 * u64::from(side)).unwrap_or(u32::MAX)
        };
        let (width, height) = (size(columns, cw), size(rows, ch));
        let mut out = Self::filled(width, height, background)?;
        for (k, img) in images.iter().enumerate() {
            let x0 = (k % columns) as u32 * cw + (cw - img.width) / 2;
            let y0 = (k / columns) as u32 * ch + (ch - img.height) / 2;
            for y in 0..img.height {
                let src = 3 * (y * img.width) as usize;
                let dst = 3 * ((y0 + y) as usize * width as usize + x0 as usize);
                let n = 3 * img.width as usize;
                out.rgb[dst..dst + n].copy_from_slice(&img.rgb[src..src + n]);
            }
        }
        Ok(out)
    }

    /// How `self` differs from `other` (see [`Difference`]): the tolerant comparison of
    /// renders with stored pictures, which ignores rounding and anti-aliasing noise but not a
    /// shifted camera or another colour.
    ///
    /// # Errors
    /// [`RenderError::InvalidSize`] when the sizes differ.
    pub fn difference(&self, other: &Image) -> Result<Difference> {
        if (self.width, self.height) != (other.width, other.height) {
            return Err(RenderError::InvalidSize {
                width: other.width,
                height: other.height,
                reason: format!("compared with an image of {}x{}", self.width, self.height),
            });
        }
        let (mut sum, mut max, mut changed) = (0u64, 0u8, 0usize);
        for (a, b) in self.rgb.chunks_exact(3).zip(other.rgb.chunks_exact(3)) {
            let d = [0, 1, 2].map(|k| a[k].abs_diff(b[k]));
            sum += d.iter().map(|&x| u64::from(x)).sum::<u64>();
            max = max.max(d[0]).max(d[1]).max(d[2]);
            changed += usize::from(d.iter().any(|&x| x > 64));
        }
        let pixels = (self.width as usize * self.height as usize) as f64;
        Ok(Difference { mean: sum as f64 / (3.0 * pixels), max, changed: changed as f64 / pixels })
    }
}

/// Checks a requested image size: both sides in `1..=MAX_SIZE`.
///
/// # Errors
/// [`RenderError::InvalidSize`] naming the allowed range.
pub fn check_size(width: u32, height: u32) -> Result<()> {
    if width == 0 || height == 0 || width > MAX_SIZE || height > MAX_SIZE {
        return Err(RenderError::InvalidSize {
            width,
            height,
            reason: format!("give a width and a height between 1 and {MAX_SIZE} pixels"),
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    #[test]
    fn png_round_trip_grid_and_difference() {
        let mut a = Image::filled(4, 3, [10, 20, 30]).unwrap();
        a.set(1, 2, [255, 0, 0]);
        a.set(-1, 7, [0, 0, 0]);
        let back = Image::from_png(&a.to_png().unwrap()).unwrap();
        assert_eq!(back, a);
        let b = Image::filled(2, 2, [0, 0, 0]).unwrap();
        let g = Image::grid(&[a.clone(), b.clone(), b], 2, [255, 255, 255]).unwrap();
        assert_eq!((g.width(), g.height()), (8, 6));
        assert_eq!(g.pixel(1, 2), [255, 0, 0]);
        // The small image is centred in its 4x3 cell; the empty cell is background.
        assert_eq!((g.pixel(4, 0), g.pixel(5, 1), g.pixel(5, 4)), ([255; 3], [0; 3], [255; 3]));
        let d = a.difference(&back).unwrap();
        assert_eq!((d.mean, d.max, d.changed), (0.0, 0, 0.0));
        let mut c = a.clone();
        c.set(0, 0, [10, 20, 130]);
        let d = a.difference(&c).unwrap();
        assert_eq!((d.max, d.changed), (100, 1.0 / 12.0));
        assert!(a.difference(&Image::filled(3, 3, [0; 3]).unwrap()).is_err());
        assert!(
            Image::filled(0, 3, [0; 3]).is_err() && Image::filled(3, MAX_SIZE + 1, [0; 3]).is_err()
        );
    }
}
