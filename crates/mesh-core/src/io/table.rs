//! Reading per-element values back: the `.txt`, `.csv` and `.npy` files that
//! [`super::values::write_values`] writes (and any file of that shape), as named columns.
//!
//! - `.txt` / `.csv`: one row per element, numbers separated by spaces, tabs or commas; blank
//!   lines skipped; a `#` comment before the first row whose words are as many as the columns
//!   names them (`# gaussian mean k1 k2`), other comments are skipped. `nan` and `inf` are
//!   read as such (a renderer shows them; see `ColorMap::nan_color`);
//! - `.npy`: a 1-D array (one column) or a 2-D one (its columns), any supported dtype.
//!
//! Columns without a name are called `0`, `1`, … . Errors name the file and the line.
//!
//! ```
//! use meridian_mesh_core::io::table::Table;
//! let t = Table::parse_text(b"# distance area\n0 1.5\n2.5, nan\n", "d.txt")?;
//! assert_eq!(t.names(), ["distance", "area"]);
//! assert_eq!(t.column(Some("distance"))?.1, [0.0, 2.5]);
//! assert!(t.column(None)?.1.len() == 2 && t.column(Some("area"))?.1[1].is_nan());
//! # Ok::<(), meridian_mesh_core::MeshError>(())
//! ```

use std::path::Path;

use super::npy::NpyArray;
use super::parse_err;
use super::source::{BOM, parse_f64};
use crate::error::{MeshError, Result};

/// Named columns of equal length.
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    names: Vec<String>,
    columns: Vec<Vec<f64>>,
}

impl Table {
    /// Reads `path` by its extension (`.txt`, `.csv`, `.npy`).
    ///
    /// # Errors
    /// [`MeshError::Io`]; [`MeshError::Parse`] naming the file and line for a malformed file or
    /// one without rows; [`MeshError::UnsupportedFormat`] for another extension.
    pub fn read(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref();
        let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("txt" | "csv") => {
                let bytes = std::fs::read(path)
                    .map_err(|source| MeshError::Io { path: path.to_path_buf(), source })?;
                Self::parse_text(&bytes, path)
            }
            Some("npy") => Self::from_npy(&NpyArray::read(path)?, path),
            _ => Err(MeshError::UnsupportedFormat {
                path: path.to_path_buf(),
                message: "values are read from .txt, .csv or .npy".into(),
            }),
        }
    }

    /// Parses delimited text (see the module docs); `path` names the source in errors.
    ///
    /// # Errors
    /// [`MeshError::Parse`] naming the line: a token that is not a number, a row with another
    /// number of columns than the first, or no rows at all.
    pub fn parse_text(bytes: &[u8], path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref();
        let bytes = bytes.strip_prefix(BOM).unwrap_or(bytes);
        let split = |l: &[u8]| -> Vec<Vec<u8>> {
            l.split(|&b| b == b',' || b.is_ascii_whitespace())
                .filter(|t| !t.is_empty())
                .map(<[u8]>::to_vec)
                .collect()
        };
        let mut header: Option<Vec<Vec<u8>>> = None;
        let mut columns: Vec<Vec<f64>> = Vec::new();
        for (i, line) in bytes.split(|&b| b == b'\n').enumerate() {
            let line = line.strip_suffix(b"\r").unwrap_or(line).trim_ascii();
            if line.is_empty() {
                continue;
            }
            if let Some(comment) = line.strip_prefix(b"#") {
                if columns.is_empty() && header.is_none() {
                    header = Some(split(comment));
                }
                continue;
            }
            let err = |m: String| parse_err(path, format!("line {}", i + 1), m);
            let toks =
                line.split(|&b| b == b',' || b.is_ascii_whitespace()).filter(|t| !t.is_empty());
            let first_row = columns.is_empty();
            let mut k = 0;
            for tok in toks {
                let v = parse_f64(tok).ok_or_else(|| {
                    err(format!("expected a number, found `{}`", String::from_utf8_lossy(tok)))
                })?;
                if first_row {
                    columns.push(Vec::new());
                } else if k == columns.len() {
                    return Err(err(format!(
                        "more than {k} columns, as many as the first row has"
                    )));
                }
                columns[k].push(v);
                k += 1;
            }
            if k != columns.len() {
                return Err(err(format!("{k} columns; the first row has {}", columns.len())));
            }
        }
        if columns.is_empty() {
            return Err(parse_err(path, "file", "no rows of values"));
        }
        let names = match header {
            Some(h) if h.len() == columns.len() => {
                h.iter().map(|w| String::from_utf8_lossy(w).into_owned()).collect()
            }
            _ => (0..columns.len()).map(|k| k.to_string()).collect(),
        };
        Ok(Self { names, columns })
    }

    fn from_npy(a: &NpyArray, path: &Path) -> Result<Self> {
        let data = a.data.to_f64();
        let columns: Vec<Vec<f64>> = match a.shape[..] {
            [n] if n > 0 => vec![data],
            [n, k] if n > 0 && k > 0 => {
                (0..k).map(|j| (0..n).map(|i| data[i * k + j]).collect()).collect()
            }
            _ => {
                return Err(parse_err(
                    path,
                    "header",
                    format!("shape {:?}: expected a non-empty (n,) or (n, k) array", a.shape),
                ));
            }
        };
        let names = (0..columns.len()).map(|k| k.to_string()).collect();
        Ok(Self { names, columns })
    }

    /// The column names, in file order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.columns.first().map_or(0, Vec::len)
    }

    /// The column called `name` (or the first for `None`), with its name.
    ///
    /// # Errors
    /// [`MeshError::InvalidArgument`] naming the columns there are when `name` is not one.
    pub fn column(&self, name: Option<&str>) -> Result<(&str, &[f64])> {
        let k = match name {
            None => 0,
            Some(n) => self.names.iter().position(|m| m == n).ok_or_else(|| {
                MeshError::InvalidArgument(format!(
                    "no column `{n}`; the columns are {}",
                    self.names.join(", ")
                ))
            })?,
        };
        Ok((&self.names[k], &self.columns[k]))
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use crate::io::values::{Column, encode_values};

    #[test]
    fn what_write_values_writes_reads_back() {
        let a = [1.0, -2.5, f64::NAN];
        let b = [0.0, 1e-300, 7.0];
        let cols = [Column { name: "a", values: &a }, Column { name: "b", values: &b }];
        for ext in ["txt", "csv", "npy"] {
            let p = Path::new("v").with_extension(ext);
            let bytes = encode_values(&p, &cols, None).unwrap();
            let t = if ext == "npy" {
                Table::from_npy(&NpyArray::from_bytes(&bytes, &p).unwrap(), &p).unwrap()
            } else {
                Table::parse_text(&bytes, &p).unwrap()
            };
            assert_eq!(t.rows(), 3);
            let (_, got) = t.column(Some(if ext == "npy" { "1" } else { "b" })).unwrap();
            assert_eq!(got, b);
            assert!(t.column(None).unwrap().1[2].is_nan());
        }
    }

    #[test]
    fn malformed_text_names_the_line() {
        let e = Table::parse_text(b"1 2\n3\n", "x.txt").unwrap_err().to_string();
        assert!(e.contains("x.txt") && e.contains("line 2") && e.contains("1 columns"), "{e}");
        let e = Table::parse_text(b"1\n2 3\n", "x.txt").unwrap_err().to_string();
        assert!(e.contains("line 2"), "{e}");
        let e = Table::parse_text(b"1\nabc\n", "x.txt").unwrap_err().to_string();
        assert!(e.contains("line 2") && e.contains("`abc`"), "{e}");
        assert!(Table::parse_text(b"# only a comment\n", "x.txt").is_err());
        let t = Table::parse_text(b"# one two\n1\n", "x.txt").unwrap();
        assert_eq!(t.names(), ["0"]);
        assert!(t.column(Some("two")).unwrap_err().to_string().contains("the columns are 0"));
    }
}
