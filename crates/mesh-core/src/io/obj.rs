//! Wavefront OBJ: a streaming reader and a writer.
//!
//! The reader keeps the file's vertex numbering (vertex `i` of the file is vertex `i - 1` of the
//! mesh, unreferenced vertices included), as libigl and trimesh (`process=False`) do, so results
//! compare element by element. `tobj` was measured and not used on this path: it renumbers vertices
//! in first-use order per object, drops unreferenced ones and duplicates vertices shared between
//! `o`/`g` groups (see the crate's benchmark notes).
//!
//! - `v x y z [w]` and `v x y z r g b` (colours kept when every vertex has them);
//! - `f` with `v`, `v/vt`, `v//vn`, `v/vt/vn`, negative (relative) indices; polygons are
//!   triangulated by ear clipping in their best-fit plane, in file order;
//! - `vn`/`vt`: a position gets the normal/UV of the corners that use it. When one position is
//!   used with two different values (a seam) the whole attribute is dropped rather than keeping an
//!   arbitrary one: a mesh with wrong UVs at seams would be silently wrong. Split the seams
//!   upstream if you need them. The attribute is also dropped when a face refers to a vertex
//!   defined later in the file (a forward reference, allowed for positions). A file without
//!   faces (a point cloud) pairs `vn` with `v` by order when their counts are equal;
//! - `l`, `p`, `o`, `g`, `s`, `usemtl`, `mtllib` and unknown keywords are ignored; line
//!   continuations (`\`) are not supported.

use std::fmt::Write as _;
use std::io::Read;
use std::path::Path;

use nalgebra::{Point3, Vector3};

use super::RawMesh;
use super::source::{Source, parse_f64, parse_i64, show, tokens};
use crate::error::Result;
use crate::mesh::TriMesh;
use crate::point_cloud::PointCloud;
use crate::triangulate::triangulate_polygon;

const UNSET: u32 = u32::MAX;
const SEAM: u32 = u32::MAX - 1;

/// Per-position attribute index, with seam detection by value.
struct AttrMap {
    of_pos: Vec<u32>,
    seam: bool,
    used: bool,
}

impl AttrMap {
    fn new() -> Self {
        Self { of_pos: Vec::new(), seam: false, used: false }
    }
    fn set<T: PartialEq>(&mut self, pos: usize, idx: u32, values: &[T], n_positions: usize) {
        self.used = true;
        if pos >= n_positions {
            // A forward reference to a vertex not read yet: give up on the attribute rather than
            // growing the table to an index that may be out of range.
            self.seam = true;
            return;
        }
        if self.of_pos.len() <= pos {
            self.of_pos.resize(pos + 1, UNSET);
        }
        let cur = self.of_pos[pos];
        if cur == UNSET {
            self.of_pos[pos] = idx;
        } else if cur != idx && cur != SEAM && values[cur as usize] != values[idx as usize] {
            self.of_pos[pos] = SEAM;
            self.seam = true;
        }
    }
    /// The attribute per position when every used position has one consistent value.
    fn resolve<T: Copy>(self, values: &[T], n: usize, default: T) -> Option<Vec<T>> {
        if !self.used || self.seam {
            return None;
        }
        let mut out = vec![default; n];
        for (p, &i) in self.of_pos.iter().enumerate() {
            if i != UNSET && p < n {
                out[p] = values[i as usize];
            }
        }
        Some(out)
    }
}

pub(crate) fn read<R: Read>(reader: R, path: &Path) -> Result<RawMesh> {
    let mut src = Source::new(reader, path);
    let mut positions: Vec<Point3<f64>> = Vec::new();
    let mut colors: Vec<[f32; 4]> = Vec::new();
    let mut normals: Vec<Vector3<f64>> = Vec::new();
    let mut uvs: Vec<[f64; 2]> = Vec::new();
    let mut faces: Vec<[u32; 3]> = Vec::new();
    // Polygons with more than three corners: (insert position in `faces`, range in `poly_idx`, line).
    let mut polys: Vec<(usize, usize, usize, usize)> = Vec::new();
    let mut poly_idx: Vec<u32> = Vec::new();
    let mut n_map = AttrMap::new();
    let mut t_map = AttrMap::new();
    let mut corner: Vec<u32> = Vec::with_capacity(8);
    let mut all_colored = true;
    let mut max_index: i64 = 0;
    let mut max_index_line = 0;

    loop {
        let line_no = src.line_no + 1;
        let Some(line) = src.line()? else { break };
        let mut toks = tokens(line);
        let Some(key) = toks.next() else { continue };
        let err = |m: String| super::parse_err(path, format!("line {line_no}"), m);
        match key {
            b"v" => {
                let mut c = [0.0f64; 7];
                let mut k = 0;
                for t in toks {
                    if k == 7 {
                        return Err(err("too many numbers on a `v` line".into()));
                    }
                    c[k] = parse_f64(t)
                        .ok_or_else(|| err(format!("expected a number, found {}", show(t))))?;
                    k += 1;
                }
                if k < 3 {
                    return Err(err(format!("a vertex needs 3 coordinates, found {k}")));
                }
                if !c[..k].iter().all(|x| x.is_finite()) {
                    return Err(err("non-finite vertex coordinate".into()));
                }
                positions.push(Point3::new(c[0], c[1], c[2]));
                if k == 6 || k == 7 {
                    colors.push([c[3] as f32, c[4] as f32, c[5] as f32, 1.0]);
                } else {
                    all_colored = false;
                }
            }
            b"vn" => {
                let v = read3(&mut toks).map_err(err)?;
                normals.push(Vector3::new(v[0], v[1], v[2]));
            }
            b"vt" => {
                let a = toks.next().and_then(parse_f64);
                let b = toks.next().map_or(Some(0.0), parse_f64);
                match (a, b) {
                    (Some(u), Some(v)) if u.is_finite() && v.is_finite() => uvs.push([u, v]),
                    _ => return Err(err("malformed `vt` line".into())),
                }
            }
            b"f" => {
                corner.clear();
                for t in toks {
                    let mut parts = t.split(|&b| b == b'/');
                    let pv = parts.next().unwrap_or_default();
                    let pi = resolve(pv, positions.len(), true)
                        .map_err(|m| err(format!("vertex {}: {m}", show(pv))))?;
                    if let Some(tv) = parts.next().filter(|s| !s.is_empty()) {
                        let ti = resolve(tv, uvs.len(), false)
                            .map_err(|m| err(format!("texture index {}: {m}", show(tv))))?;
                        t_map.set(pi as usize, ti, &uvs, positions.len());
                    }
                    if let Some(nv) = parts.next().filter(|s| !s.is_empty()) {
                        let ni = resolve(nv, normals.len(), false)
                            .map_err(|m| err(format!("normal index {}: {m}", show(nv))))?;
                        n_map.set(pi as usize, ni, &normals, positions.len());
                    }
                    if i64::from(pi) >= max_index {
                        max_index = i64::from(pi) + 1;
                        max_index_line = line_no;
                    }
                    corner.push(pi);
                }
                match corner.len() {
                    n if n < 3 => {
                        return Err(err(format!("a face needs at least 3 vertices, found {n}")));
                    }
                    3 => faces.push([corner[0], corner[1], corner[2]]),
                    n => {
                        polys.push((faces.len(), poly_idx.len(), n, line_no));
                        poly_idx.extend_from_slice(&corner);
                    }
                }
            }
            _ => {}
        }
    }
    if max_index as usize > positions.len() {
        return Err(super::parse_err(
            path,
            format!("line {max_index_line}"),
            format!("vertex index {max_index} out of range ({} vertices)", positions.len()),
        ));
    }
    if !polys.is_empty() {
        faces = merge_polygons(path, &positions, faces, &polys, &poly_idx)?;
    }
    let n = positions.len();
    let colors = (all_colored && !colors.is_empty()).then_some(colors);
    // A file without faces (a point cloud) pairs `vn` with `v` by order when the counts match,
    // as the point-cloud writers of CloudCompare, Open3D and ours do.
    let normals = if faces.is_empty() && !n_map.used && n > 0 && normals.len() == n {
        Some(normals)
    } else {
        n_map.resolve(&normals, n, Vector3::zeros())
    };
    Ok(RawMesh { normals, uvs: t_map.resolve(&uvs, n, [0.0, 0.0]), colors, positions, faces })
}

fn read3<'a>(toks: &mut impl Iterator<Item = &'a [u8]>) -> std::result::Result<[f64; 3], String> {
    let mut v = [0.0; 3];
    for x in &mut v {
        let t = toks.next().ok_or("expected 3 numbers")?;
        *x = parse_f64(t)
            .filter(|x| x.is_finite())
            .ok_or_else(|| format!("expected a finite number, found {}", show(t)))?;
    }
    Ok(v)
}

/// A 1-based or negative (relative) OBJ index as a 0-based index. Positive position indices may
/// point forward (checked once the file is read); attribute indices must already be defined.
fn resolve(tok: &[u8], count: usize, forward_ok: bool) -> std::result::Result<u32, String> {
    let i = parse_i64(tok).ok_or("not an integer")?;
    let idx = match i {
        0 => return Err("index 0 (OBJ indices start at 1)".into()),
        i if i > 0 => i - 1,
        i => count as i64 + i,
    };
    if idx < 0 || (!forward_ok && idx as usize >= count) || idx >= i64::from(u32::MAX - 1) {
        return Err(format!("out of range ({count} defined so far)"));
    }
    Ok(idx as u32)
}

fn merge_polygons(
    path: &Path,
    positions: &[Point3<f64>],
    tris: Vec<[u32; 3]>,
    polys: &[(usize, usize, usize, usize)],
    idx: &[u32],
) -> Result<Vec<[u32; 3]>> {
    let extra: usize = polys.iter().map(|p| p.2 - 2).sum();
    let mut out = Vec::with_capacity(tris.len() + extra);
    let mut next = 0;
    for (k, &(at, start, n, line)) in polys.iter().enumerate() {
        out.extend_from_slice(&tris[next..at]);
        next = at;
        let poly = &idx[start..start + n];
        if let Some(w) = poly.windows(2).position(|w| w[0] == w[1]) {
            return Err(super::parse_err(
                path,
                format!("line {line}"),
                format!("polygon repeats vertex {} at corner {w}", poly[w] + 1),
            ));
        }
        triangulate_polygon(positions, poly, k, &mut out)?;
    }
    out.extend_from_slice(&tris[next..]);
    Ok(out)
}

/// Writes a point cloud: `v x y z` rows (`v x y z r g b` with colours; alpha is not stored),
/// then one `vn` per point in the same order when it has normals, and no faces.
pub(crate) fn write_cloud(out: &mut Vec<u8>, cloud: &PointCloud) {
    let mut s = String::with_capacity(cloud.len() * 80);
    s.push_str("# point cloud written by meridian\n");
    for (i, p) in cloud.positions().iter().enumerate() {
        let _ = write!(s, "v {} {} {}", p.x, p.y, p.z);
        if let Some(c) = cloud.colors() {
            let _ = write!(s, " {} {} {}", c[i][0], c[i][1], c[i][2]);
        }
        s.push('\n');
    }
    for v in cloud.normals().unwrap_or_default() {
        let _ = writeln!(s, "vn {} {} {}", v.x, v.y, v.z);
    }
    out.extend_from_slice(s.as_bytes());
}

/// Writes positions, triangles and, when present, `vn`/`vt` (one per vertex, same index).
/// Numbers use Rust's shortest round-trip formatting, so reading gives back the same `f64`s.
pub(crate) fn write(out: &mut Vec<u8>, mesh: &TriMesh) {
    let mut s = String::with_capacity(mesh.n_vertices() * 40 + mesh.n_faces() * 24);
    let a = mesh.attributes();
    s.push_str("# written by meridian\n");
    for p in mesh.positions() {
        let _ = write!(s, "v {} {} {}", p.x, p.y, p.z);
        s.push('\n');
    }
    if let Some(n) = &a.normals {
        for v in n {
            let _ = writeln!(s, "vn {} {} {}", v.x, v.y, v.z);
        }
    }
    if let Some(t) = &a.uvs {
        for v in t {
            let _ = writeln!(s, "vt {} {}", v[0], v[1]);
        }
    }
    let (hn, ht) = (a.normals.is_some(), a.uvs.is_some());
    for f in mesh.faces() {
        let [i, j, k] = f.map(|x| x + 1);
        let _ = match (ht, hn) {
            (false, false) => writeln!(s, "f {i} {j} {k}"),
            (true, false) => writeln!(s, "f {i}/{i} {j}/{j} {k}/{k}"),
            (false, true) => writeln!(s, "f {i}//{i} {j}//{j} {k}//{k}"),
            (true, true) => writeln!(s, "f {i}/{i}/{i} {j}/{j}/{j} {k}/{k}/{k}"),
        };
    }
    out.extend_from_slice(s.as_bytes());
}
