//! The progressive-mesh file: little-endian, fixed-width records.
//!
//! ```text
//! magic    8 bytes  "MERIDPM\0"
//! version  u32      1
//! n_vertices u32, n_faces u32, n_splits u32      (base mesh)
//! positions n_vertices × 3 f64
//! faces     n_faces × 3 u32
//! splits    n_splits × { vs u32, n_new u8 (1 or 2), n_moved u32,
//!                        vs_coarse 3 f64, vs_fine 3 f64, vt 3 f64,
//!                        new faces n_new × 3 u32, moved faces n_moved × u32 }
//! ```
//!
//! The reader checks every count against the bytes left before allocating for it, so a hostile
//! file costs no more memory than its own size, and then checks every index as
//! [`ProgressiveMesh::new`] does.

use std::path::Path;

use meridian_mesh_core::MeshError;
use meridian_mesh_core::nalgebra::Point3;

use super::{ProgressiveMesh, VertexSplit};
use crate::error::{RemeshError, Result};

/// The first eight bytes of a progressive-mesh file.
pub const MAGIC: [u8; 8] = *b"MERIDPM\0";
/// The format version this crate writes and reads.
pub const VERSION: u32 = 1;

/// Bytes of a split record without its faces.
const SPLIT_HEAD: usize = 4 + 1 + 4 + 72;

/// The file's bytes.
pub fn write_bytes(pm: &ProgressiveMesh) -> Vec<u8> {
    let moved: usize = pm.splits.iter().map(|s| s.moved.len()).sum();
    let mut out = Vec::with_capacity(
        24 + 24 * pm.base_positions.len()
            + 12 * pm.base_faces.len()
            + (SPLIT_HEAD + 24) * pm.splits.len()
            + 4 * moved,
    );
    out.extend_from_slice(&MAGIC);
    let u32s = |out: &mut Vec<u8>, x: u32| out.extend_from_slice(&x.to_le_bytes());
    let point = |out: &mut Vec<u8>, p: &Point3<f64>| {
        for c in p.iter() {
            out.extend_from_slice(&c.to_le_bytes());
        }
    };
    u32s(&mut out, VERSION);
    // Counts fit in u32: mesh-core limits vertices, and faces follow from them.
    u32s(&mut out, pm.base_positions.len() as u32);
    u32s(&mut out, pm.base_faces.len() as u32);
    u32s(&mut out, pm.splits.len() as u32);
    for p in &pm.base_positions {
        point(&mut out, p);
    }
    for t in &pm.base_faces {
        t.iter().for_each(|&i| u32s(&mut out, i));
    }
    for s in &pm.splits {
        u32s(&mut out, s.vs);
        out.push(s.new_faces.len() as u8);
        u32s(&mut out, s.moved.len() as u32);
        for p in [&s.vs_coarse, &s.vs_fine, &s.vt] {
            point(&mut out, p);
        }
        for t in &s.new_faces {
            t.iter().for_each(|&i| u32s(&mut out, i));
        }
        s.moved.iter().for_each(|&f| u32s(&mut out, f));
    }
    out
}

/// Writes `pm` to `path`.
///
/// # Errors
/// [`RemeshError::Mesh`] with [`MeshError::Io`].
pub fn write(path: impl AsRef<Path>, pm: &ProgressiveMesh) -> Result<()> {
    let path = path.as_ref();
    std::fs::write(path, write_bytes(pm))
        .map_err(|source| MeshError::Io { path: path.to_path_buf(), source }.into())
}

/// Reads a progressive mesh from `path`.
///
/// # Errors
/// [`MeshError::Io`], or [`MeshError::Parse`] naming the byte offset and the problem.
pub fn read(path: impl AsRef<Path>) -> Result<ProgressiveMesh> {
    let path = path.as_ref();
    let bytes = std::fs::read(path)
        .map_err(|source| RemeshError::from(MeshError::Io { path: path.to_path_buf(), source }))?;
    read_bytes(&bytes, path)
}

/// A cursor that fails, instead of panicking, past the end.
struct Cursor<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl Cursor<'_> {
    fn left(&self) -> usize {
        self.bytes.len() - self.at
    }

    fn take<const N: usize>(&mut self) -> std::result::Result<[u8; N], String> {
        let end = self.at.checked_add(N).filter(|&e| e <= self.bytes.len());
        let end = end.ok_or_else(|| "the file ends inside a record".to_string())?;
        let mut out = [0u8; N];
        out.copy_from_slice(&self.bytes[self.at..end]);
        self.at = end;
        Ok(out)
    }

    fn u32(&mut self) -> std::result::Result<u32, String> {
        self.take::<4>().map(u32::from_le_bytes)
    }

    fn point(&mut self) -> std::result::Result<Point3<f64>, String> {
        let mut c = [0.0; 3];
        for x in &mut c {
            *x = f64::from_le_bytes(self.take::<8>()?);
        }
        Ok(Point3::from(c))
    }

    fn face(&mut self) -> std::result::Result<[u32; 3], String> {
        Ok([self.u32()?, self.u32()?, self.u32()?])
    }

    /// Fails unless `count` records of `size` bytes fit in what is left.
    fn room(&self, count: usize, size: usize, what: &str) -> std::result::Result<(), String> {
        match count.checked_mul(size) {
            Some(n) if n <= self.left() => Ok(()),
            _ => Err(format!(
                "{count} {what} need more bytes than the {} left in the file",
                self.left()
            )),
        }
    }
}

/// Parses the bytes of a progressive-mesh file (`path` names it in errors).
///
/// # Errors
/// [`MeshError::Parse`] naming the byte offset and the problem.
pub fn read_bytes(bytes: &[u8], path: &Path) -> Result<ProgressiveMesh> {
    let mut c = Cursor { bytes, at: 0 };
    let parse = |at: usize, message: String| {
        RemeshError::from(MeshError::Parse {
            path: path.to_path_buf(),
            location: format!("byte {at}"),
            message,
        })
    };
    let magic = c.take::<8>().map_err(|_| parse(0, "not a progressive mesh (too short)".into()))?;
    if magic != MAGIC {
        return Err(parse(0, "not a progressive mesh (wrong magic bytes)".into()));
    }
    let pm = body(&mut c).map_err(|m| parse(c.at, m))?;
    pm.validate().map_err(|m| parse(bytes.len(), m))?;
    Ok(pm)
}

fn body(c: &mut Cursor<'_>) -> std::result::Result<ProgressiveMesh, String> {
    let version = c.u32()?;
    if version != VERSION {
        return Err(format!("version {version}; this reader reads version {VERSION}"));
    }
    let nv = c.u32()? as usize;
    let nf = c.u32()? as usize;
    let ns = c.u32()? as usize;
    c.room(nv, 24, "base vertices")?;
    let base_positions = (0..nv).map(|_| c.point()).collect::<std::result::Result<_, _>>()?;
    c.room(nf, 12, "base faces")?;
    let base_faces = (0..nf).map(|_| c.face()).collect::<std::result::Result<_, _>>()?;
    c.room(ns, SPLIT_HEAD + 12, "vertex splits")?;
    let mut splits = Vec::with_capacity(ns);
    for _ in 0..ns {
        let vs = c.u32()?;
        let [n_new] = c.take::<1>()?;
        if !(1..=2).contains(&n_new) {
            return Err(format!("a split adds {n_new} faces; it adds one or two"));
        }
        let n_moved = c.u32()? as usize;
        let (vs_coarse, vs_fine, vt) = (c.point()?, c.point()?, c.point()?);
        let new_faces = (0..n_new).map(|_| c.face()).collect::<std::result::Result<_, _>>()?;
        c.room(n_moved, 4, "moved faces")?;
        let moved = (0..n_moved).map(|_| c.u32()).collect::<std::result::Result<_, _>>()?;
        splits.push(VertexSplit { vs, vs_coarse, vs_fine, vt, new_faces, moved });
    }
    if c.left() != 0 {
        return Err(format!("{} bytes after the last split", c.left()));
    }
    Ok(ProgressiveMesh { base_positions, base_faces, splits })
}
