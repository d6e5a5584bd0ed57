//! Minimal reader and writer of numpy `.npy` files (C order, little-endian `f8`/`f4`/`i8`/`i4`/
//! `u4`/`i2`/`u1`/`b1`), enough for the reference dumps.
//!
//! Interim: replaced by `meridian_mesh_core::io::npy` once that lands.

use std::path::Path;

use anyhow::{Context, Result, bail};

/// An n-dimensional array read from a `.npy` file, widened to `f64` (every dump value and index
/// fits exactly).
#[derive(Clone, Debug, PartialEq)]
pub struct Array {
    /// Dimensions, outermost first.
    pub shape: Vec<usize>,
    /// Values in C order.
    pub data: Vec<f64>,
}

impl Array {
    /// Number of rows (first dimension; 1 for a 0-d array).
    pub fn rows(&self) -> usize {
        self.shape.first().copied().unwrap_or(1)
    }

    /// Values per row (product of the trailing dimensions).
    pub fn width(&self) -> usize {
        self.shape.iter().skip(1).product()
    }
}

const MAGIC: &[u8] = b"\x93NUMPY";

/// Reads a `.npy` file.
pub fn read(path: &Path) -> Result<Array> {
    let bytes = std::fs::read(path).with_context(|| format!("{}: cannot read", path.display()))?;
    parse(&bytes).with_context(|| format!("{}: not a readable .npy file", path.display()))
}

/// Parses the bytes of a `.npy` file.
pub fn parse(bytes: &[u8]) -> Result<Array> {
    if bytes.len() < 10 || &bytes[..6] != MAGIC {
        bail!("missing npy magic");
    }
    let (header_len, start) = match bytes[6] {
        1 => (u16::from_le_bytes([bytes[8], bytes[9]]) as usize, 10),
        2 | 3 => {
            if bytes.len() < 12 {
                bail!("truncated header");
            }
            (u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]) as usize, 12)
        }
        v => bail!("unsupported npy version {v}"),
    };
    let header = bytes.get(start..start + header_len).context("truncated header")?;
    let header = std::str::from_utf8(header).context("header is not text")?;
    let descr = dict_value(header, "descr").context("no descr")?;
    let descr = descr
        .strip_prefix('\'')
        .and_then(|d| d.split('\'').next())
        .context("descr is not a quoted string")?;
    if dict_value(header, "fortran_order").is_some_and(|v| v.starts_with("True")) {
        bail!("fortran order is not supported");
    }
    let shape = parse_shape(header)?;
    let n: usize = shape.iter().product();
    let body = &bytes[start + header_len..];
    let (size, conv): (usize, fn(&[u8]) -> f64) = match descr {
        "<f8" => (8, |b| f64::from_le_bytes(b.try_into().unwrap_or([0; 8]))),
        "<f4" => (4, |b| f64::from(f32::from_le_bytes(b.try_into().unwrap_or([0; 4])))),
        "<i8" => (8, |b| i64::from_le_bytes(b.try_into().unwrap_or([0; 8])) as f64),
        "<u8" => (8, |b| u64::from_le_bytes(b.try_into().unwrap_or([0; 8])) as f64),
        "<i4" => (4, |b| f64::from(i32::from_le_bytes(b.try_into().unwrap_or([0; 4])))),
        "<u4" => (4, |b| f64::from(u32::from_le_bytes(b.try_into().unwrap_or([0; 4])))),
        "<i2" => (2, |b| f64::from(i16::from_le_bytes(b.try_into().unwrap_or([0; 2])))),
        "|u1" | "|b1" => (1, |b| f64::from(b[0])),
        other => bail!("unsupported dtype {other}"),
    };
    if body.len() < n * size {
        bail!("truncated data: {} bytes for {n} values of {size} bytes", body.len());
    }
    let data = body[..n * size].chunks_exact(size).map(conv).collect();
    Ok(Array { shape, data })
}

fn dict_value<'a>(header: &'a str, key: &str) -> Option<&'a str> {
    let at = header.find(&format!("'{key}'"))?;
    let rest = &header[at + key.len() + 2..];
    Some(rest.trim_start().strip_prefix(':')?.trim_start())
}

fn parse_shape(header: &str) -> Result<Vec<usize>> {
    let v = dict_value(header, "shape").context("no shape")?;
    let inner = v.strip_prefix('(').context("shape is not a tuple")?;
    let inner = &inner[..inner.find(')').context("shape is not closed")?];
    inner
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(|s| s.parse::<usize>().with_context(|| format!("bad dimension `{s}`")))
        .collect()
}

fn header(descr: &str, shape: &[usize]) -> Vec<u8> {
    let dims: Vec<String> = shape.iter().map(usize::to_string).collect();
    let shape =
        if dims.len() == 1 { format!("({},)", dims[0]) } else { format!("({})", dims.join(", ")) };
    let mut h = format!("{{'descr': '{descr}', 'fortran_order': False, 'shape': {shape}, }}");
    // Magic (6) + version (2) + length (2) + header + '\n' is a multiple of 64.
    while (10 + h.len() + 1) % 64 != 0 {
        h.push(' ');
    }
    h.push('\n');
    let mut out = MAGIC.to_vec();
    out.extend_from_slice(&[1, 0]);
    out.extend_from_slice(&(h.len() as u16).to_le_bytes());
    out.extend_from_slice(h.as_bytes());
    out
}

/// Writes `data` (C order) as a little-endian `f8` array of `shape`.
pub fn write_f64(path: &Path, shape: &[usize], data: &[f64]) -> Result<()> {
    let mut out = header("<f8", shape);
    out.reserve(data.len() * 8);
    data.iter().for_each(|v| out.extend_from_slice(&v.to_le_bytes()));
    std::fs::write(path, out).with_context(|| format!("{}: cannot write", path.display()))
}

/// Writes `data` (C order) as a little-endian `i8` array of `shape` (numpy's default index type).
pub fn write_i64(path: &Path, shape: &[usize], data: &[i64]) -> Result<()> {
    let mut out = header("<i8", shape);
    out.reserve(data.len() * 8);
    data.iter().for_each(|v| out.extend_from_slice(&v.to_le_bytes()));
    std::fs::write(path, out).with_context(|| format!("{}: cannot write", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn f64_round_trip_keeps_shape_and_bits() -> Result<()> {
        let dir = std::env::temp_dir().join(format!("xtask-npy-{}", std::process::id()));
        std::fs::create_dir_all(&dir)?;
        let p = dir.join("a.npy");
        let data = [1.0, -2.5, f64::MIN_POSITIVE, 1e300, 0.1, f64::NAN];
        write_f64(&p, &[2, 3], &data)?;
        let a = read(&p)?;
        assert_eq!(a.shape, vec![2, 3]);
        assert_eq!((a.rows(), a.width()), (2, 3));
        assert!(a.data.iter().zip(&data).all(|(x, y)| x.to_bits() == y.to_bits()));
        let q = dir.join("i.npy");
        write_i64(&q, &[4], &[0, 7, -1, 1 << 40])?;
        assert_eq!(read(&q)?.data, vec![0.0, 7.0, -1.0, (1u64 << 40) as f64]);
        std::fs::remove_dir_all(&dir)?;
        Ok(())
    }

    #[test]
    fn header_is_64_byte_aligned() {
        assert_eq!(header("<f8", &[5]).len() % 64, 0);
        assert_eq!(header("<i8", &[123_456, 3]).len() % 64, 0);
    }

    #[test]
    fn parses_numpy_written_f4_and_scalar_shape() -> Result<()> {
        let mut b = header("<f4", &[]);
        // header() writes "()" for a 0-d array only through the join branch.
        b.extend_from_slice(&1.5f32.to_le_bytes());
        let a = parse(&b)?;
        assert!(a.shape.is_empty());
        assert_eq!(a.data, vec![1.5]);
        Ok(())
    }

    #[test]
    fn rejects_garbage_and_truncation() {
        assert!(parse(b"not npy at all").is_err());
        let mut b = header("<f8", &[3]);
        b.extend_from_slice(&[0; 16]);
        assert!(parse(&b).is_err());
        assert!(parse(&header("<c16", &[1])).is_err());
    }
}
