//! NumPy `.npy` arrays: read v1/v2/v3 headers, `<`/`>`/`|` byte orders, `f4 f8 i4 i8 u4 u8`
//! (and 1-byte `i1 u1 b1`), C or Fortran order, 1-D and 2-D; write v1, little-endian, C order.
//!
//! ```
//! use meridian_mesh_core::io::npy::{NpyArray, NpyData};
//! let a = NpyArray { shape: vec![2, 3], data: NpyData::F64(vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0]) };
//! let bytes = a.to_bytes();
//! assert_eq!(NpyArray::from_bytes(&bytes, "a.npy")?, a);
//! # Ok::<(), meridian_mesh_core::MeshError>(())
//! ```

use std::path::Path;

use super::parse_err;
use crate::error::{MeshError, Result};

/// The elements of an array, in C (row-major) order.
#[derive(Clone, Debug, PartialEq)]
pub enum NpyData {
    /// Floating-point data (`f4` is widened exactly).
    F64(Vec<f64>),
    /// Signed integers (`i1`, `i4`, `i8`, and unsigned ones that fit).
    I64(Vec<i64>),
}

impl NpyData {
    /// Number of elements.
    pub fn len(&self) -> usize {
        match self {
            NpyData::F64(v) => v.len(),
            NpyData::I64(v) => v.len(),
        }
    }
    /// True when there are no elements.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// The data as `f64` (integers above 2^53 lose precision).
    pub fn to_f64(&self) -> Vec<f64> {
        match self {
            NpyData::F64(v) => v.clone(),
            NpyData::I64(v) => v.iter().map(|&x| x as f64).collect(),
        }
    }
}

/// A 1-D or 2-D array.
#[derive(Clone, Debug, PartialEq)]
pub struct NpyArray {
    /// `[n]` or `[rows, cols]`.
    pub shape: Vec<usize>,
    /// Elements in C order.
    pub data: NpyData,
}

impl NpyArray {
    /// Reads an array from a file.
    ///
    /// # Errors
    /// [`MeshError::Io`], or [`MeshError::Parse`] for anything malformed or unsupported.
    pub fn read(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref();
        let bytes = std::fs::read(path)
            .map_err(|source| MeshError::Io { path: path.to_path_buf(), source })?;
        Self::from_bytes(&bytes, path)
    }

    /// Writes the array (v1 header, little-endian `<f8` or `<i8`, C order).
    ///
    /// # Errors
    /// [`MeshError::Io`].
    pub fn write(&self, path: impl AsRef<Path>) -> Result<()> {
        let path = path.as_ref();
        std::fs::write(path, self.to_bytes())
            .map_err(|source| MeshError::Io { path: path.to_path_buf(), source })
    }

    /// Encodes the array as `.npy` bytes.
    pub fn to_bytes(&self) -> Vec<u8> {
        let descr = match self.data {
            NpyData::F64(_) => "<f8",
            NpyData::I64(_) => "<i8",
        };
        let shape = match self.shape.as_slice() {
            [n] => format!("({n},)"),
            s => format!("({})", s.iter().map(usize::to_string).collect::<Vec<_>>().join(", ")),
        };
        let mut header =
            format!("{{'descr': '{descr}', 'fortran_order': False, 'shape': {shape}, }}");
        // Magic (6) + version (2) + length (2) + header + '\n' must be a multiple of 64.
        while (10 + header.len() + 1) % 64 != 0 {
            header.push(' ');
        }
        header.push('\n');
        let mut out = Vec::with_capacity(10 + header.len() + self.data.len() * 8);
        out.extend_from_slice(b"\x93NUMPY\x01\x00");
        out.extend_from_slice(&(header.len() as u16).to_le_bytes());
        out.extend_from_slice(header.as_bytes());
        match &self.data {
            NpyData::F64(v) => v.iter().for_each(|x| out.extend_from_slice(&x.to_le_bytes())),
            NpyData::I64(v) => v.iter().for_each(|x| out.extend_from_slice(&x.to_le_bytes())),
        }
        out
    }

    /// Decodes `.npy` bytes; `name` stands for the file in errors.
    ///
    /// # Errors
    /// [`MeshError::Parse`].
    pub fn from_bytes(bytes: &[u8], name: impl AsRef<Path>) -> Result<Self> {
        let path = name.as_ref();
        let err = |loc: &str, m: String| parse_err(path, loc, m);
        if bytes.len() < 10 || &bytes[..6] != b"\x93NUMPY" {
            return Err(err("byte 0", "not a .npy file (bad magic)".into()));
        }
        let (hlen, start): (usize, usize) = match bytes[6] {
            1 => (usize::from(u16::from_le_bytes([bytes[8], bytes[9]])), 10),
            2 | 3 if bytes.len() >= 12 => {
                (u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]) as usize, 12)
            }
            v => return Err(err("byte 6", format!("unsupported .npy version {v}"))),
        };
        let header = bytes
            .get(start..start.saturating_add(hlen))
            .ok_or_else(|| err("header", "truncated header".into()))?;
        let header =
            std::str::from_utf8(header).map_err(|_| err("header", "header is not text".into()))?;
        let descr = dict_str(header, "descr").ok_or_else(|| err("header", "no 'descr'".into()))?;
        let fortran = match dict_raw(header, "fortran_order") {
            Some(v) if v.starts_with("True") => true,
            Some(v) if v.starts_with("False") => false,
            _ => return Err(err("header", "no 'fortran_order'".into())),
        };
        let shape = parse_shape(header).ok_or_else(|| err("header", "bad 'shape'".into()))?;
        if shape.len() > 2 {
            return Err(err(
                "header",
                format!("{}-D arrays are not supported (1-D or 2-D only)", shape.len()),
            ));
        }
        let n = shape
            .iter()
            .try_fold(1usize, |a, &b| a.checked_mul(b))
            .ok_or_else(|| err("header", "shape overflows".into()))?;
        let (order, kind, size) = parse_descr(descr)
            .ok_or_else(|| err("header", format!("unsupported dtype '{descr}'")))?;
        let body = &bytes[start + hlen..];
        let need = n.checked_mul(size).ok_or_else(|| err("header", "shape overflows".into()))?;
        if body.len() < need {
            return Err(err(
                &format!("byte {}", bytes.len()),
                format!("data truncated: {} bytes for {n} elements of {size} bytes", body.len()),
            ));
        }
        let big = order == b'>';
        let word = |c: &[u8]| -> u64 {
            let mut a = [0u8; 8];
            if big {
                a[8 - size..].copy_from_slice(c);
                u64::from_be_bytes(a)
            } else {
                a[..size].copy_from_slice(c);
                u64::from_le_bytes(a)
            }
        };
        let chunks = body[..need].chunks_exact(size);
        let mut data = match (kind, size) {
            (b'f', 4) => {
                NpyData::F64(chunks.map(|c| f64::from(f32::from_bits(word(c) as u32))).collect())
            }
            (b'f', 8) => NpyData::F64(chunks.map(|c| f64::from_bits(word(c))).collect()),
            (b'i', _) => {
                let shift = 64 - 8 * size as u32;
                NpyData::I64(chunks.map(|c| ((word(c) << shift) as i64) >> shift).collect())
            }
            (b'u' | b'b', _) => {
                let v: Vec<u64> = chunks.map(word).collect();
                if let Some(k) = v.iter().position(|&x| x > i64::MAX as u64) {
                    return Err(err(
                        &format!("element {k}"),
                        "unsigned value does not fit i64".into(),
                    ));
                }
                NpyData::I64(v.into_iter().map(|x| x as i64).collect())
            }
            _ => return Err(err("header", format!("unsupported dtype '{descr}'"))),
        };
        if fortran && shape.len() == 2 {
            let (r, c) = (shape[0], shape[1]);
            let tr = |i: usize| (i % c) * r + i / c;
            data = match data {
                NpyData::F64(v) => NpyData::F64((0..n).map(|i| v[tr(i)]).collect()),
                NpyData::I64(v) => NpyData::I64((0..n).map(|i| v[tr(i)]).collect()),
            };
        }
        Ok(NpyArray { shape, data })
    }
}

fn dict_raw<'a>(h: &'a str, key: &str) -> Option<&'a str> {
    let k = h.find(&format!("'{key}'")).or_else(|| h.find(&format!("\"{key}\"")))?;
    let rest = &h[k + key.len() + 2..];
    let colon = rest.find(':')?;
    Some(rest[colon + 1..].trim_start())
}

fn dict_str<'a>(h: &'a str, key: &str) -> Option<&'a str> {
    let v = dict_raw(h, key)?;
    let q = v.chars().next()?;
    if q != '\'' && q != '"' {
        return None;
    }
    let end = v[1..].find(q)?;
    Some(&v[1..1 + end])
}

fn parse_shape(h: &str) -> Option<Vec<usize>> {
    let v = dict_raw(h, "shape")?.strip_prefix('(')?;
    let inner = &v[..v.find(')')?];
    inner.split(',').map(str::trim).filter(|s| !s.is_empty()).map(|s| s.parse().ok()).collect()
}

fn parse_descr(d: &str) -> Option<(u8, u8, usize)> {
    let b = d.as_bytes();
    let (order, rest) = match b.first()? {
        o @ (b'<' | b'>' | b'|' | b'=') => (*o, &b[1..]),
        _ => (b'<', b),
    };
    let (&kind, size) = rest.split_first()?;
    let size: usize = std::str::from_utf8(size).ok()?.parse().ok()?;
    let ok = matches!((kind, size), (b'f', 4 | 8) | (b'i' | b'u', 1 | 2 | 4 | 8) | (b'b', 1));
    ok.then_some((if order == b'>' && size > 1 { b'>' } else { b'<' }, kind, size))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn header(descr: &str, fortran: bool, shape: &str, v2: bool) -> Vec<u8> {
        let h = format!(
            "{{'descr': '{descr}', 'fortran_order': {}, 'shape': {shape}, }}\n",
            if fortran { "True" } else { "False" }
        );
        let mut out = b"\x93NUMPY".to_vec();
        if v2 {
            out.extend_from_slice(&[2, 0]);
            out.extend_from_slice(&(h.len() as u32).to_le_bytes());
        } else {
            out.extend_from_slice(&[1, 0]);
            out.extend_from_slice(&(h.len() as u16).to_le_bytes());
        }
        out.extend_from_slice(h.as_bytes());
        out
    }

    #[test]
    fn dtypes_orders_and_layouts() {
        // 2x3 big-endian i4 in Fortran order: columns (1,4) (2,5) (3,6).
        let mut b = header(">i4", true, "(2, 3)", true);
        for x in [1i32, 4, 2, 5, 3, 6] {
            b.extend_from_slice(&x.to_be_bytes());
        }
        let a = NpyArray::from_bytes(&b, "t.npy").unwrap();
        assert_eq!(a.shape, vec![2, 3]);
        assert_eq!(a.data, NpyData::I64(vec![1, 2, 3, 4, 5, 6]));
        let mut b = header("<f4", false, "(3,)", false);
        for x in [0.5f32, -1.25, 3.0] {
            b.extend_from_slice(&x.to_le_bytes());
        }
        assert_eq!(
            NpyArray::from_bytes(&b, "t.npy").unwrap().data,
            NpyData::F64(vec![0.5, -1.25, 3.0])
        );
        let mut b = header("<u8", false, "(2,)", false);
        for x in [7u64, u64::MAX] {
            b.extend_from_slice(&x.to_le_bytes());
        }
        assert!(NpyArray::from_bytes(&b, "t.npy").is_err());
        let mut b = header("<i8", false, "(1,)", false);
        b.extend_from_slice(&(-5i64).to_le_bytes());
        assert_eq!(NpyArray::from_bytes(&b, "t.npy").unwrap().data, NpyData::I64(vec![-5]));
        let mut b = header("<f8", false, "(4,)", false);
        b.extend_from_slice(&[0; 8]);
        assert!(matches!(NpyArray::from_bytes(&b, "t.npy"), Err(MeshError::Parse { .. })));
    }

    #[test]
    fn round_trip_is_exact_and_aligned() {
        let a = NpyArray { shape: vec![3], data: NpyData::I64(vec![-1, 0, i64::MAX]) };
        let bytes = a.to_bytes();
        assert_eq!((10 + usize::from(u16::from_le_bytes([bytes[8], bytes[9]]))) % 64, 0);
        assert_eq!(NpyArray::from_bytes(&bytes, "x").unwrap(), a);
        let f = NpyArray { shape: vec![1, 2], data: NpyData::F64(vec![0.1, f64::MIN_POSITIVE]) };
        assert_eq!(NpyArray::from_bytes(&f.to_bytes(), "x").unwrap(), f);
    }
}
