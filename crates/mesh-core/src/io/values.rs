//! Writing per-element results (`--out FILE`), chosen by extension:
//!
//! - `.txt`: one row per element, columns separated by spaces; `.csv`: by commas. The first line
//!   is `# name1 name2 …` (a comment to numpy's `loadtxt`); numbers use shortest round-trip
//!   formatting;
//! - `.npy`: `<f8`, shape `(n,)` for one column, `(n, k)` for k columns;
//! - `.ply`: the mesh with each column as a `double` vertex property (needs per-vertex values);
//! - `.glb`: the mesh with the first column baked into vertex colours by
//!   [`super::colormap::bake_range`] (per-vertex values; by default over the 1st to 99th
//!   percentile, [`write_values_range`] chooses the range and reports it).

use std::fmt::Write as _;
use std::path::Path;

use super::colormap::{Baked, ColorRange};
use super::npy::{NpyArray, NpyData};
use super::ply::{PlyWriteOptions, write_ply};
use crate::error::{MeshError, Result};
use crate::mesh::TriMesh;

/// One named column of per-element values.
#[derive(Clone, Copy, Debug)]
pub struct Column<'a> {
    /// Column name (a PLY property name; no whitespace).
    pub name: &'a str,
    /// One value per element.
    pub values: &'a [f64],
}

/// Writes `columns` (all of one length) to `path`; `mesh` is needed for `.ply` and `.glb`.
///
/// # Errors
/// [`MeshError::InvalidArgument`] for ragged columns, a missing mesh or a length that is not the
/// vertex count; [`MeshError::UnsupportedFormat`]; [`MeshError::Io`].
pub fn write_values(
    path: impl AsRef<Path>,
    columns: &[Column<'_>],
    mesh: Option<&TriMesh>,
) -> Result<()> {
    write_values_range(path, columns, mesh, ColorRange::default()).map(|_| ())
}

/// [`write_values`] with the colour range of a `.glb`; returns what was baked there (`None` for
/// other formats).
///
/// # Errors
/// As [`write_values`], and [`super::colormap::bake_range`]'s for a bad range.
pub fn write_values_range(
    path: impl AsRef<Path>,
    columns: &[Column<'_>],
    mesh: Option<&TriMesh>,
    range: ColorRange,
) -> Result<Option<Baked>> {
    let path = path.as_ref();
    let (bytes, baked) = encode_values_range(path, columns, mesh, range)?;
    std::fs::write(path, bytes)
        .map_err(|source| MeshError::Io { path: path.to_path_buf(), source })?;
    Ok(baked)
}

/// Encodes the values as [`write_values`] would write them to `path`.
///
/// # Errors
/// As [`write_values`], except I/O.
pub fn encode_values(
    path: &Path,
    columns: &[Column<'_>],
    mesh: Option<&TriMesh>,
) -> Result<Vec<u8>> {
    Ok(encode_values_range(path, columns, mesh, ColorRange::default())?.0)
}

/// [`encode_values`] with the colour range of a `.glb`, and what was baked.
///
/// # Errors
/// As [`write_values_range`], except I/O.
pub fn encode_values_range(
    path: &Path,
    columns: &[Column<'_>],
    mesh: Option<&TriMesh>,
    range: ColorRange,
) -> Result<(Vec<u8>, Option<Baked>)> {
    let Some(first) = columns.first() else {
        return Err(MeshError::InvalidArgument("no columns to write".into()));
    };
    let n = first.values.len();
    if let Some(c) = columns.iter().find(|c| c.values.len() != n) {
        return Err(MeshError::InvalidArgument(format!(
            "column `{}` has {} values, `{}` has {n}",
            c.name,
            c.values.len(),
            first.name
        )));
    }
    let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    let per_vertex = || -> Result<&TriMesh> {
        let m = mesh.ok_or_else(|| {
            MeshError::InvalidArgument(format!("{}: needs a mesh", path.display()))
        })?;
        if m.n_vertices() != n {
            return Err(MeshError::LengthMismatch {
                what: "values (one per vertex)",
                expected: m.n_vertices(),
                got: n,
            });
        }
        Ok(m)
    };
    match ext.as_deref() {
        Some(e @ ("txt" | "csv")) => {
            let sep = if e == "csv" { "," } else { " " };
            let mut s = String::with_capacity(n * columns.len() * 20);
            s.push_str("# ");
            s.push_str(&columns.iter().map(|c| c.name).collect::<Vec<_>>().join(sep));
            s.push('\n');
            for i in 0..n {
                for (k, c) in columns.iter().enumerate() {
                    if k > 0 {
                        s.push_str(sep);
                    }
                    let _ = write!(s, "{}", c.values[i]);
                }
                s.push('\n');
            }
            Ok((s.into_bytes(), None))
        }
        Some("npy") => {
            let k = columns.len();
            let shape = if k == 1 { vec![n] } else { vec![n, k] };
            let data = (0..n * k).map(|i| columns[i % k].values[i / k]).collect();
            Ok((NpyArray { shape, data: NpyData::F64(data) }.to_bytes(), None))
        }
        Some("ply") => {
            let m = per_vertex()?;
            let extra = columns.iter().map(|c| (c.name.to_string(), c.values.to_vec())).collect();
            let opt = PlyWriteOptions { ascii: false, extra, ..Default::default() };
            Ok((write_ply(m, &opt)?, None))
        }
        Some("glb") => super::write_glb_range(per_vertex()?, Some(first.values), range),
        _ => Err(MeshError::UnsupportedFormat {
            path: path.to_path_buf(),
            message: "values go to .txt .csv .npy .ply or .glb".into(),
        }),
    }
}
