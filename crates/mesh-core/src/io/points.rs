//! Point clouds in files: [`read_points`] and [`write_points`] choose the format from the
//! extension ([`PointFormat::from_path`]) and give or take a [`PointCloud`].
//!
//! | extension | read | write |
//! |---|---|---|
//! | `.ply` | the `vertex` element: `x y z`, `nx ny nz`, `red green blue [alpha]`; ascii or binary (any face element is read and ignored) | binary little-endian, `double` positions and normals, `uchar` RGBA; no face element ([`super::ply::write_ply_cloud`] for ascii) |
//! | `.obj` | `v` (with `r g b` colours), `vn`: paired with `v` by order when the file has no faces, else through the faces' `v//vn` | `v` (+ `r g b`), then `vn` in the same order |
//! | `.off`, `.stl`, `.gltf`, `.glb` | the vertices (and their normals and colours when the file has them) | no (a point file has no faces to keep) |
//! | `.xyz`, `.txt`, `.pts` | one point per line: 3 numbers (`x y z`) or 6 (`x y z nx ny nz`), separated by spaces, tabs or commas; `#` comments and blank lines skipped; an optional first line holding only the point count (the `.pts` convention) is checked | space-separated, a `# x y z nx ny nz` comment first (`.pts`: the count first instead) |
//! | `.csv` | as `.xyz` | comma-separated, a `# x,y,z,…` comment first |
//! | `.npy` | an N×3 or N×6 array of any supported dtype | N×3 or N×6 `<f8` |
//!
//! Text and `.npy` files carry no colours: writing a coloured cloud to them drops the colours.
//! A UTF-8 byte-order mark at the start of a text file is skipped. Errors are typed: a
//! [`MeshError::Parse`] names the file and the line (text), row (`.npy`) or vertex (mesh files),
//! and counts read from a file never size an allocation unchecked.
//!
//! ```
//! use meridian_mesh_core::io::points::{PointFormat, read_points_bytes, write_points_bytes};
//! use meridian_mesh_core::{PointCloud, nalgebra::{Point3, Vector3}};
//! let cloud = PointCloud::new(vec![Point3::new(0.5, 1.0, -2.0), Point3::new(3.0, 0.0, 1e-3)])?
//!     .with_normals(vec![Vector3::z(), -Vector3::x()])?;
//! for format in [PointFormat::Ply, PointFormat::Xyz, PointFormat::Npy] {
//!     let bytes = write_points_bytes(&cloud, format)?;
//!     assert_eq!(read_points_bytes(&bytes, format, "cloud")?, cloud);
//! }
//! let parsed = read_points_bytes(b"# x y z\n1, 2, 3\n4\t5\t6\n", PointFormat::Csv, "a.csv")?;
//! assert_eq!(parsed.positions()[1], Point3::new(4.0, 5.0, 6.0));
//! # Ok::<(), meridian_mesh_core::MeshError>(())
//! ```

use std::fmt::Write as _;
use std::path::Path;

use nalgebra::{Point3, Vector3};

use super::npy::{NpyArray, NpyData};
use super::source::{BOM, parse_f64};
use super::{Format, PlyWriteOptions, RawMesh, parse_err};
use crate::error::{MeshError, Result};
use crate::point_cloud::PointCloud;

/// Largest up-front reservation taken from a count in a file.
const MAX_RESERVE: usize = 1 << 22;

/// A point-cloud file format.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum PointFormat {
    /// Stanford PLY (`.ply`), ascii or binary.
    Ply,
    /// Wavefront OBJ (`.obj`).
    Obj,
    /// The vertices of a mesh file in another format (`.off`, `.stl`, `.gltf`, `.glb`); read only.
    Mesh(Format),
    /// Whitespace-separated text rows (`.xyz`, `.txt`).
    Xyz,
    /// Text rows with the point count on the first line (`.pts`).
    Pts,
    /// Comma-separated text rows (`.csv`).
    Csv,
    /// A NumPy array (`.npy`).
    Npy,
}

impl PointFormat {
    /// The format named by a file's extension (case-insensitive).
    ///
    /// # Errors
    /// [`MeshError::UnsupportedFormat`] for any other extension.
    pub fn from_path(path: impl AsRef<Path>) -> Result<PointFormat> {
        let path = path.as_ref();
        let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
        Ok(match ext.as_deref() {
            Some("xyz" | "txt") => PointFormat::Xyz,
            Some("pts") => PointFormat::Pts,
            Some("csv") => PointFormat::Csv,
            Some("npy") => PointFormat::Npy,
            _ => match Format::from_path(path) {
                Ok(Format::Ply) => PointFormat::Ply,
                Ok(Format::Obj) => PointFormat::Obj,
                Ok(f) => PointFormat::Mesh(f),
                Err(_) => {
                    return Err(MeshError::UnsupportedFormat {
                        path: path.to_path_buf(),
                        message: "point clouds are read from .ply .obj .xyz .pts .txt .csv .npy \
                                  (and the vertices of .off .stl .gltf .glb)"
                            .into(),
                    });
                }
            },
        })
    }

    /// The mesh format whose reader parses this format, if any.
    fn mesh_format(self) -> Option<Format> {
        match self {
            PointFormat::Ply => Some(Format::Ply),
            PointFormat::Obj => Some(Format::Obj),
            PointFormat::Mesh(f) => Some(f),
            _ => None,
        }
    }
}

/// Reads a point cloud, choosing the format from the extension.
///
/// # Errors
/// [`MeshError::Io`], [`MeshError::UnsupportedFormat`], [`MeshError::Parse`] (malformed content,
/// no points, non-finite values, zero normals, wrong column counts), each naming the file.
pub fn read_points(path: impl AsRef<Path>) -> Result<PointCloud> {
    let path = path.as_ref();
    let format = PointFormat::from_path(path)?;
    match format.mesh_format() {
        // Streamed through the mesh readers (glTF reads its buffers relative to `path`).
        Some(f) => from_raw(super::read_raw(path, f)?, path),
        None => {
            let bytes = std::fs::read(path)
                .map_err(|source| MeshError::Io { path: path.to_path_buf(), source })?;
            read_points_bytes(&bytes, format, path)
        }
    }
}

/// Reads a point cloud from bytes in memory; `name` stands for the file in error messages.
///
/// # Errors
/// As [`read_points`].
pub fn read_points_bytes(
    bytes: &[u8],
    format: PointFormat,
    name: impl AsRef<Path>,
) -> Result<PointCloud> {
    let path = name.as_ref();
    match format.mesh_format() {
        Some(f) => from_raw(super::read_raw_from(bytes, f, path)?, path),
        None if format == PointFormat::Npy => from_npy(&NpyArray::from_bytes(bytes, path)?, path),
        None => parse_text(bytes, path),
    }
}

/// Writes a point cloud, choosing the format from the extension.
///
/// # Errors
/// [`MeshError::UnsupportedFormat`] for an extension without a point writer, [`MeshError::Io`].
pub fn write_points(path: impl AsRef<Path>, cloud: &PointCloud) -> Result<()> {
    let path = path.as_ref();
    let bytes = match PointFormat::from_path(path)? {
        PointFormat::Mesh(_) => Err(MeshError::UnsupportedFormat {
            path: path.to_path_buf(),
            message: "point clouds are written to .ply .obj .xyz .pts .txt .csv or .npy".into(),
        }),
        format => write_points_bytes(cloud, format),
    }?;
    std::fs::write(path, bytes).map_err(|source| MeshError::Io { path: path.to_path_buf(), source })
}

/// Encodes a point cloud in memory (PLY binary little-endian; see the module table).
///
/// # Errors
/// [`MeshError::InvalidArgument`] for [`PointFormat::Mesh`], which has no point writer.
pub fn write_points_bytes(cloud: &PointCloud, format: PointFormat) -> Result<Vec<u8>> {
    match format {
        PointFormat::Ply => super::ply::write_ply_cloud(cloud, &PlyWriteOptions::default()),
        PointFormat::Obj => {
            let mut out = Vec::new();
            super::obj::write_cloud(&mut out, cloud);
            Ok(out)
        }
        PointFormat::Xyz => Ok(write_text(cloud, " ", false)),
        PointFormat::Pts => Ok(write_text(cloud, " ", true)),
        PointFormat::Csv => Ok(write_text(cloud, ",", false)),
        PointFormat::Npy => Ok(to_npy(cloud).to_bytes()),
        PointFormat::Mesh(f) => Err(MeshError::InvalidArgument(format!(
            "point clouds are not written as .{}; use .ply, .obj, .xyz, .pts, .csv or .npy",
            f.extension()
        ))),
    }
}

/// Validates what a mesh reader produced as a point cloud; invariant violations become
/// [`MeshError::Parse`] errors naming the file and the vertex.
fn from_raw(raw: RawMesh, path: &Path) -> Result<PointCloud> {
    if raw.positions.is_empty() {
        return Err(parse_err(path, "file", "no points"));
    }
    PointCloud::with_attributes(raw.positions, raw.normals, raw.colors)
        .map_err(|e| located(e, path, |i| format!("vertex {i}")))
}

/// A [`MeshError::Parse`] at `at(index)` for the per-point errors of [`PointCloud`]; other
/// errors unchanged.
fn located(e: MeshError, path: &Path, at: impl Fn(usize) -> String) -> MeshError {
    match e {
        MeshError::NonFinitePosition { vertex } => {
            parse_err(path, at(vertex), "non-finite coordinate")
        }
        MeshError::InvalidNormal { index } => {
            parse_err(path, at(index), "zero or non-finite normal")
        }
        MeshError::NonFiniteColor { index } => parse_err(path, at(index), "non-finite colour"),
        MeshError::TooManyVertices { n } => {
            parse_err(path, "file", format!("{n} points do not fit u32 indices"))
        }
        MeshError::OutOfRange { index, magnitude, .. } => parse_err(
            path,
            at(index),
            format!(
                "a coordinate of magnitude {magnitude:e} is beyond the safe range |x| <= 1e75 \
                 (where squared lengths, areas and volumes stay finite); rescale the input"
            ),
        ),
        e @ MeshError::TooSmall { .. } => parse_err(path, "file", e.to_string()),
        other => other,
    }
}

/// Parses delimited text rows of 3 or 6 numbers (see the module docs).
///
/// # Errors
/// [`MeshError::Parse`] naming the file and the line.
pub fn parse_text(bytes: &[u8], path: &Path) -> Result<PointCloud> {
    let bytes = bytes.strip_prefix(BOM).unwrap_or(bytes);
    let mut points = Vec::new();
    let mut normals = Vec::new();
    let mut cols = None;
    // The count of a `.pts` first line, with its line number.
    let mut declared: Option<(usize, usize)> = None;
    let mut row = Vec::with_capacity(6);
    // Line number of every data row, for errors found after parsing (zero normals).
    let mut lines: Vec<u32> = Vec::new();
    for (i, line) in bytes.split(|&b| b == b'\n').enumerate() {
        let err = |m: String| parse_err(path, format!("line {}", i + 1), m);
        let line = line.strip_suffix(b"\r").unwrap_or(line);
        let trimmed = line.trim_ascii_start();
        if trimmed.is_empty() || trimmed[0] == b'#' {
            continue;
        }
        row.clear();
        let mut toks =
            line.split(|&b| b == b',' || b.is_ascii_whitespace()).filter(|t| !t.is_empty());
        if cols.is_none() && declared.is_none() && points.is_empty() {
            if let (Some(t), None) = (toks.clone().next(), toks.clone().nth(1)) {
                if let Some(n) = std::str::from_utf8(t).ok().and_then(|s| s.parse::<usize>().ok()) {
                    declared = Some((n, i + 1));
                    points.reserve(n.min(MAX_RESERVE));
                    continue;
                }
            }
        }
        for tok in &mut toks {
            if row.len() == 6 {
                return Err(err(
                    "more than 6 columns; expected 3 (x y z) or 6 (x y z nx ny nz)".into()
                ));
            }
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
        lines.push(u32::try_from(i + 1).unwrap_or(u32::MAX));
    }
    if let Some((n, line)) = declared {
        if n != points.len() {
            return Err(parse_err(
                path,
                format!("line {line}"),
                format!("the count line says {n} points, the file has {}", points.len()),
            ));
        }
    }
    if points.is_empty() {
        return Err(parse_err(path, "file", "no points"));
    }
    let normals = (cols == Some(6)).then_some(normals);
    PointCloud::with_attributes(points, normals, None)
        .map_err(|e| located(e, path, |k| format!("line {}", lines[k])))
}

fn write_text(cloud: &PointCloud, sep: &str, count_line: bool) -> Vec<u8> {
    let normals = cloud.normals();
    let mut s = String::with_capacity(cloud.len() * if normals.is_some() { 120 } else { 60 });
    if count_line {
        let _ = writeln!(s, "{}", cloud.len());
    } else {
        let names: &[&str] =
            if normals.is_some() { &["x", "y", "z", "nx", "ny", "nz"] } else { &["x", "y", "z"] };
        let _ = writeln!(s, "# {}", names.join(sep));
    }
    for (i, p) in cloud.positions().iter().enumerate() {
        let _ = write!(s, "{}{sep}{}{sep}{}", p.x, p.y, p.z);
        if let Some(n) = normals {
            let _ = write!(s, "{sep}{}{sep}{}{sep}{}", n[i].x, n[i].y, n[i].z);
        }
        s.push('\n');
    }
    s.into_bytes()
}

fn from_npy(a: &NpyArray, path: &Path) -> Result<PointCloud> {
    let [n, c] = a.shape[..] else {
        return Err(parse_err(path, "header", format!("shape {:?}; expected N×3 or N×6", a.shape)));
    };
    if c != 3 && c != 6 {
        return Err(parse_err(path, "header", format!("{c} columns; expected 3 or 6")));
    }
    if n == 0 {
        return Err(parse_err(path, "header", "no points (shape (0, 3))"));
    }
    let v = a.data.to_f64();
    if let Some(k) = v.iter().position(|x| !x.is_finite()) {
        return Err(parse_err(path, format!("row {}", k / c), "non-finite value"));
    }
    let points = (0..n).map(|i| Point3::new(v[i * c], v[i * c + 1], v[i * c + 2])).collect();
    let normals = (c == 6)
        .then(|| (0..n).map(|i| Vector3::new(v[i * c + 3], v[i * c + 4], v[i * c + 5])).collect());
    PointCloud::with_attributes(points, normals, None)
        .map_err(|e| located(e, path, |i| format!("row {i}")))
}

fn to_npy(cloud: &PointCloud) -> NpyArray {
    let c = if cloud.normals().is_some() { 6 } else { 3 };
    let mut data = Vec::with_capacity(cloud.len() * c);
    for (i, p) in cloud.positions().iter().enumerate() {
        data.extend_from_slice(&[p.x, p.y, p.z]);
        if let Some(n) = cloud.normals() {
            data.extend_from_slice(&[n[i].x, n[i].y, n[i].z]);
        }
    }
    NpyArray { shape: vec![cloud.len(), c], data: NpyData::F64(data) }
}
