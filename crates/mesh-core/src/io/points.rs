//! Point sets: N×3 positions (and normals when the file carries them) from mesh files' vertices,
//! plain text, CSV or `.npy`.
//!
//! - `.ply`, `.obj`, `.off`: the vertices (faces are not needed; `nx ny nz`/`vn` give normals
//!   when present per vertex);
//! - `.txt`, `.csv`, `.xyz`: one point per line, numbers separated by spaces, tabs or commas;
//!   lines starting with `#` and blank lines are skipped; 3 columns, or 6 for positions and
//!   normals; every row must have the same count;
//! - `.npy`: an N×3 or N×6 array of any supported dtype.

use std::path::Path;

use nalgebra::{Point3, Vector3};

use super::npy::NpyArray;
use super::{Format, parse_err, source::parse_f64};
use crate::error::{MeshError, Result};

/// A point set with optional normals.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PointSet {
    /// Positions.
    pub points: Vec<Point3<f64>>,
    /// One normal per point, when the input has them.
    pub normals: Option<Vec<Vector3<f64>>>,
}

/// Reads a point set, choosing the reader from the extension.
///
/// # Errors
/// [`MeshError::Io`], [`MeshError::UnsupportedFormat`], [`MeshError::Parse`] (including empty
/// input and non-finite values).
pub fn read_points(path: impl AsRef<Path>) -> Result<PointSet> {
    let path = path.as_ref();
    let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    let set = match ext.as_deref() {
        Some("ply" | "obj" | "off") => {
            let raw = super::read_raw(path, Format::from_path(path)?)?;
            raw.check_finite(path)?;
            PointSet { points: raw.positions, normals: raw.normals }
        }
        Some("txt" | "csv" | "xyz") => {
            let bytes = std::fs::read(path)
                .map_err(|source| MeshError::Io { path: path.to_path_buf(), source })?;
            parse_text(&bytes, path)?
        }
        Some("npy") => from_npy(&NpyArray::read(path)?, path)?,
        _ => {
            return Err(MeshError::UnsupportedFormat {
                path: path.to_path_buf(),
                message: "points come from .ply .obj .off .txt .csv .xyz or .npy".into(),
            });
        }
    };
    if set.points.is_empty() {
        return Err(parse_err(path, "file", "no points"));
    }
    Ok(set)
}

/// Parses delimited text rows of 3 or 6 numbers.
///
/// # Errors
/// [`MeshError::Parse`] naming the line.
pub fn parse_text(bytes: &[u8], path: &Path) -> Result<PointSet> {
    let mut points = Vec::new();
    let mut normals = Vec::new();
    let mut cols = None;
    let mut row = Vec::with_capacity(6);
    for (i, line) in bytes.split(|&b| b == b'\n').enumerate() {
        let err = |m: String| parse_err(path, format!("line {}", i + 1), m);
        let line = line.strip_suffix(b"\r").unwrap_or(line);
        let trimmed = line.trim_ascii_start();
        if trimmed.is_empty() || trimmed[0] == b'#' {
            continue;
        }
        row.clear();
        for tok in line.split(|&b| b == b',' || b.is_ascii_whitespace()).filter(|t| !t.is_empty()) {
            let v = parse_f64(tok).ok_or_else(|| {
                err(format!("expected a number, found `{}`", String::from_utf8_lossy(tok)))
            })?;
            if !v.is_finite() {
                return Err(err("non-finite value".into()));
            }
            row.push(v);
        }
        match (cols, row.len()) {
            (None, 3 | 6) => cols = Some(row.len()),
            (None, n) => {
                return Err(err(format!("{n} columns; expected 3 (x y z) or 6 (x y z nx ny nz)")));
            }
            (Some(c), n) if c != n => {
                return Err(err(format!("{n} columns; earlier rows have {c}")));
            }
            _ => {}
        }
        points.push(Point3::new(row[0], row[1], row[2]));
        if row.len() == 6 {
            normals.push(Vector3::new(row[3], row[4], row[5]));
        }
    }
    Ok(PointSet { points, normals: (cols == Some(6)).then_some(normals) })
}

fn from_npy(a: &NpyArray, path: &Path) -> Result<PointSet> {
    let [n, c] = a.shape[..] else {
        return Err(parse_err(path, "header", format!("shape {:?}; expected N×3 or N×6", a.shape)));
    };
    if c != 3 && c != 6 {
        return Err(parse_err(path, "header", format!("{c} columns; expected 3 or 6")));
    }
    let v = a.data.to_f64();
    if let Some(k) = v.iter().position(|x| !x.is_finite()) {
        return Err(parse_err(path, format!("row {}", k / c), "non-finite value"));
    }
    let points = (0..n).map(|i| Point3::new(v[i * c], v[i * c + 1], v[i * c + 2])).collect();
    let normals = (c == 6)
        .then(|| (0..n).map(|i| Vector3::new(v[i * c + 3], v[i * c + 4], v[i * c + 5])).collect());
    Ok(PointSet { points, normals })
}
