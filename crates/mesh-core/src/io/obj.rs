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
//! - `vn`/`vt`: kept per face corner ([`crate::seamed::CornerAttribute`]), so seams survive;
//!   [`super::read_seamed`] returns them, and the welded mesh also gets per-vertex normals/UVs
//!   where a position has one value. A corner without `vt` (or `vn`) in a file that has them
//!   takes its vertex's value at its other corners; when that vertex has none or several, the
//!   attribute cannot be kept and is dropped with a warning. A file without faces (a point cloud) pairs
//!   `vn` with `v` by order when their counts are equal;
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
use crate::seamed::{CornerAttribute, SeamedMesh};
use crate::triangulate::triangulate_polygon;

/// The material name used with a texture.
pub(crate) const MATERIAL: &str = "textured";

/// A corner without a `vt` or `vn` index.
const UNSET: u32 = u32::MAX;

/// The per-corner indices of one attribute as the faces are read: empty until a corner names a
/// value (files without `vt`/`vn` pay nothing), then one triple per triangle, [`UNSET`] where a
/// corner names none.
#[derive(Default)]
struct CornerIndices {
    of_face: Vec<[u32; 3]>,
}

impl CornerIndices {
    /// Records the corners of triangle number `face`.
    fn push(&mut self, face: usize, t: [u32; 3]) {
        if self.of_face.is_empty() {
            if t == [UNSET; 3] {
                return;
            }
            self.of_face.resize(face, [UNSET; 3]);
        }
        self.of_face.push(t);
    }

    /// The attribute, or `None` when no corner names a value. A corner without a value takes the
    /// one its vertex has at its other corners (files that give `vt` on some faces only); when
    /// its vertex has none or several, the attribute cannot be kept: `None` and a warning.
    fn resolve<T: Copy + PartialEq>(
        mut self,
        values: Vec<T>,
        what: &str,
        faces: &[[u32; 3]],
        n_vertices: usize,
        warnings: &mut Vec<String>,
    ) -> Option<CornerAttribute<T>> {
        if self.of_face.is_empty() {
            return None;
        }
        if self.of_face.iter().flatten().any(|&i| i == UNSET) {
            // The value of each vertex at its named corners; SEAM when they disagree.
            const SEAM: u32 = UNSET - 1;
            let mut of_vertex = vec![UNSET; n_vertices];
            for (t, c) in faces.iter().zip(&self.of_face) {
                for (&v, &i) in t.iter().zip(c).filter(|(_, i)| **i != UNSET) {
                    let slot = &mut of_vertex[v as usize];
                    if *slot == UNSET {
                        *slot = i;
                    } else if *slot != SEAM && values[*slot as usize] != values[i as usize] {
                        *slot = SEAM;
                    }
                }
            }
            let mut unresolved = 0;
            for (t, c) in faces.iter().zip(&mut self.of_face) {
                for (&v, i) in t.iter().zip(c.iter_mut()).filter(|(_, i)| **i == UNSET) {
                    match of_vertex[v as usize] {
                        UNSET | SEAM => unresolved += 1,
                        value => *i = value,
                    }
                }
            }
            if unresolved > 0 {
                warnings.push(format!(
                    "{unresolved} of {} face corners have no `{what}` index and no single value at their vertex: `{what}` dropped",
                    self.of_face.len() * 3
                ));
                return None;
            }
        }
        // In range: `resolve` checked every index against the values defined so far.
        CornerAttribute::new(values, self.of_face).ok()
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
    // Corners of those polygons: (vertex, `vt`, `vn`).
    let mut poly_idx: Vec<[u32; 3]> = Vec::new();
    let mut t_corners = CornerIndices::default();
    let mut n_corners = CornerIndices::default();
    let mut corner: Vec<[u32; 3]> = Vec::with_capacity(8);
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
                    let mut ti = UNSET;
                    if let Some(tv) = parts.next().filter(|s| !s.is_empty()) {
                        ti = resolve(tv, uvs.len(), false)
                            .map_err(|m| err(format!("texture index {}: {m}", show(tv))))?;
                    }
                    let mut ni = UNSET;
                    if let Some(nv) = parts.next().filter(|s| !s.is_empty()) {
                        ni = resolve(nv, normals.len(), false)
                            .map_err(|m| err(format!("normal index {}: {m}", show(nv))))?;
                    }
                    if i64::from(pi) >= max_index {
                        max_index = i64::from(pi) + 1;
                        max_index_line = line_no;
                    }
                    corner.push([pi, ti, ni]);
                }
                match corner.len() {
                    n if n < 3 => {
                        return Err(err(format!("a face needs at least 3 vertices, found {n}")));
                    }
                    3 => {
                        let [a, b, c] = [corner[0], corner[1], corner[2]];
                        t_corners.push(faces.len(), [a[1], b[1], c[1]]);
                        n_corners.push(faces.len(), [a[2], b[2], c[2]]);
                        faces.push([a[0], b[0], c[0]]);
                    }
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
        // An attribute named only at polygon corners starts its table here.
        for (a, c) in [&mut t_corners, &mut n_corners].into_iter().enumerate() {
            if c.of_face.is_empty() && poly_idx.iter().any(|p| p[a + 1] != UNSET) {
                c.of_face.resize(faces.len(), [UNSET; 3]);
            }
        }
        [faces, t_corners.of_face, n_corners.of_face] = merge_polygons(
            path,
            &positions,
            [faces, t_corners.of_face, n_corners.of_face],
            &polys,
            &poly_idx,
        )?;
    }
    let n = positions.len();
    let colors = (all_colored && !colors.is_empty()).then_some(colors);
    let mut warnings = Vec::new();
    // A file without faces (a point cloud) pairs `vn` with `v` by order when the counts match,
    // as the point-cloud writers of CloudCompare, Open3D and ours do.
    let (normals, corner_normals) = if faces.is_empty() && n > 0 && normals.len() == n {
        (Some(normals), None)
    } else {
        (None, n_corners.resolve(normals, "vn", &faces, n, &mut warnings))
    };
    let corner_uvs = t_corners.resolve(uvs, "vt", &faces, n, &mut warnings);
    // Per-vertex values where a position has one (what `io::read` and point readers use); the
    // positions are in range, checked above.
    let normals =
        normals.or_else(|| corner_normals.as_ref()?.to_per_vertex(&faces, n, Vector3::zeros()));
    let uvs = corner_uvs.as_ref().and_then(|c| c.to_per_vertex(&faces, n, [0.0, 0.0]));
    Ok(RawMesh { normals, uvs, colors, positions, faces, corner_uvs, corner_normals, warnings })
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

/// Triangulates the polygons and puts their triangles where they stood in the file, with the
/// corner indices of `vt` and `vn` (`tris[1]`, `tris[2]`) following the vertices (`tris[0]`);
/// an empty corner array (an attribute no corner names) stays empty.
fn merge_polygons(
    path: &Path,
    positions: &[Point3<f64>],
    tris: [Vec<[u32; 3]>; 3],
    polys: &[(usize, usize, usize, usize)],
    idx: &[[u32; 3]],
) -> Result<[Vec<[u32; 3]>; 3]> {
    let extra: usize = polys.iter().map(|p| p.2 - 2).sum();
    let mut out: [Vec<[u32; 3]>; 3] =
        std::array::from_fn(|_| Vec::with_capacity(tris[0].len() + extra));
    let keep = [true, !tris[1].is_empty(), !tris[2].is_empty()];
    let mut local_positions = Vec::new();
    let mut local_tris = Vec::new();
    let mut next = 0;
    for (k, &(at, start, n, line)) in polys.iter().enumerate() {
        for (a, (o, t)) in out.iter_mut().zip(&tris).enumerate() {
            if keep[a] {
                o.extend_from_slice(&t[next..at]);
            }
        }
        next = at;
        let poly = &idx[start..start + n];
        if let Some(w) = poly.windows(2).position(|w| w[0][0] == w[1][0]) {
            return Err(super::parse_err(
                path,
                format!("line {line}"),
                format!("polygon repeats vertex {} at corner {w}", poly[w][0] + 1),
            ));
        }
        // Triangulate over the polygon's own corners, so each triangle corner brings its `vt`
        // and `vn` along. Positions are in range: they were checked before merging.
        local_positions.clear();
        local_positions.extend(poly.iter().map(|c| positions[c[0] as usize]));
        let local: Vec<u32> = (0..n as u32).collect();
        local_tris.clear();
        triangulate_polygon(&local_positions, &local, k, &mut local_tris)?;
        for t in &local_tris {
            for (a, o) in out.iter_mut().enumerate() {
                if keep[a] {
                    o.push(t.map(|c| poly[c as usize][a]));
                }
            }
        }
    }
    for (a, (o, t)) in out.iter_mut().zip(&tris).enumerate() {
        if keep[a] {
            o.extend_from_slice(&t[next..]);
        }
    }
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

/// Writes positions (`v x y z r g b` with colours; alpha is not stored), triangles and, when
/// present, `vn`/`vt` (one per vertex, same index).
pub(crate) fn write(out: &mut Vec<u8>, mesh: &TriMesh) {
    write_seamed(out, &SeamedMesh::from_mesh(mesh.clone()), None);
}

/// Writes positions, the corner tables `vt` and `vn` as they are, and faces naming each corner's
/// `v/vt/vn`: seams are kept as the file had them. Numbers use Rust's shortest round-trip
/// formatting, so reading gives back the same `f64`s. `mtllib` names a material library whose
/// material `textured` every face uses.
pub(crate) fn write_seamed(out: &mut Vec<u8>, seamed: &SeamedMesh, mtllib: Option<&str>) {
    let mesh = seamed.mesh();
    let mut s = String::with_capacity(mesh.n_vertices() * 40 + mesh.n_faces() * 24);
    s.push_str("# written by meridian\n");
    let colors = mesh.attributes().colors.as_deref();
    for (i, p) in mesh.positions().iter().enumerate() {
        let _ = write!(s, "v {} {} {}", p.x, p.y, p.z);
        if let Some(c) = colors {
            let _ = write!(s, " {} {} {}", c[i][0], c[i][1], c[i][2]);
        }
        s.push('\n');
    }
    let (uvs, normals) = (seamed.uvs(), seamed.normals());
    for v in normals.map(CornerAttribute::values).unwrap_or_default() {
        let _ = writeln!(s, "vn {} {} {}", v.x, v.y, v.z);
    }
    for v in uvs.map(CornerAttribute::values).unwrap_or_default() {
        let _ = writeln!(s, "vt {} {}", v[0], v[1]);
    }
    if let Some(lib) = mtllib {
        let _ = writeln!(s, "mtllib {lib}\nusemtl {MATERIAL}");
    }
    for (f, face) in mesh.faces().iter().enumerate() {
        s.push('f');
        for (k, v) in face.iter().enumerate() {
            let _ = write!(s, " {}", v + 1);
            match (uvs, normals) {
                (None, None) => {}
                (Some(t), None) => {
                    let _ = write!(s, "/{}", t.indices()[f][k] + 1);
                }
                (None, Some(n)) => {
                    let _ = write!(s, "//{}", n.indices()[f][k] + 1);
                }
                (Some(t), Some(n)) => {
                    let _ = write!(s, "/{}/{}", t.indices()[f][k] + 1, n.indices()[f][k] + 1);
                }
            }
        }
        s.push('\n');
    }
    out.extend_from_slice(s.as_bytes());
}
