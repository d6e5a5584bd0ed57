//! Geomview OFF and its prefixed variants (`ST`, `C`, `N`, e.g. `COFF`, `NOFF`, `CNOFF`,
//! `STCNOFF`).
//!
//! Vertex lines are `x y z [nx ny nz] [r g b [a]] [s t]` as the prefixes announce; colours given
//! as integers above 1 are read on the 0–255 scale. A plain `OFF` whose vertex lines carry 3 or 4
//! extra numbers is read as coloured (a common liberty). Face lines are `n i1 … in [colour]`;
//! polygons are triangulated by ear clipping; face colours are accepted and dropped (a
//! [`TriMesh`] has no per-face attributes). `#` starts a comment anywhere. Homogeneous (`4OFF`)
//! and n-dimensional (`nOFF`) files are rejected.

use std::fmt::Write as _;
use std::io::Read;
use std::path::Path;

use nalgebra::{Point3, Vector3};

use super::RawMesh;
use super::source::{Source, parse_f64, parse_i64, show, tokens};
use crate::error::Result;
use crate::mesh::TriMesh;
use crate::triangulate::triangulate_polygon;

/// Next line with content (comments stripped), as owned numbers-or-words.
fn content<R: Read>(src: &mut Source<R>) -> Result<Option<Vec<Vec<u8>>>> {
    while let Some(line) = src.line()? {
        let line = match line.iter().position(|&b| b == b'#') {
            Some(i) => &line[..i],
            None => line,
        };
        let t: Vec<Vec<u8>> = tokens(line).map(<[u8]>::to_vec).collect();
        if !t.is_empty() {
            return Ok(Some(t));
        }
    }
    Ok(None)
}

/// Copies the next line with content (comments stripped) into `buf`; false at the end of input.
fn content_into<R: Read>(src: &mut Source<R>, buf: &mut Vec<u8>) -> Result<bool> {
    while let Some(line) = src.line()? {
        let line = match line.iter().position(|&b| b == b'#') {
            Some(i) => &line[..i],
            None => line,
        };
        if tokens(line).next().is_some() {
            buf.clear();
            buf.extend_from_slice(line);
            return Ok(true);
        }
    }
    Ok(false)
}

pub(crate) fn read<R: Read>(reader: R, path: &Path) -> Result<RawMesh> {
    let mut src = Source::new(reader, path);
    let Some(mut first) = content(&mut src)? else {
        return Err(src.err_line("empty file"));
    };
    let key = String::from_utf8_lossy(&first[0]).into_owned();
    let Some(prefix) = key.strip_suffix("OFF") else {
        return Err(src.err_line(format!("not an OFF file (starts with {})", show(&first[0]))));
    };
    let (mut st, mut c, mut n) = (false, false, false);
    let mut rest = prefix;
    if let Some(r) = rest.strip_prefix("ST") {
        st = true;
        rest = r;
    }
    if let Some(r) = rest.strip_prefix('C') {
        c = true;
        rest = r;
    }
    if let Some(r) = rest.strip_prefix('N') {
        n = true;
        rest = r;
    }
    if !rest.is_empty() {
        return Err(src.err_line(format!("unsupported OFF variant `{key}`")));
    }
    first.remove(0);
    let counts = if first.is_empty() {
        content(&mut src)?.ok_or_else(|| src.err_line("missing vertex/face counts"))?
    } else {
        first
    };
    let count = |t: Option<&Vec<u8>>| {
        t.and_then(|t| parse_i64(t)).filter(|&v| (0..=u32::MAX as i64).contains(&v))
    };
    let (Some(nv), Some(nf)) = (count(counts.first()), count(counts.get(1))) else {
        return Err(src.err_line("expected `vertices faces [edges]` counts"));
    };
    let (nv, nf) = (nv as usize, nf as usize);
    let cap = |k: usize| k.min(1 << 22);
    let mut positions = Vec::with_capacity(cap(nv));
    let mut normals = Vec::with_capacity(if n { cap(nv) } else { 0 });
    let mut uvs = Vec::with_capacity(if st { cap(nv) } else { 0 });
    let mut colors: Vec<[f32; 4]> = Vec::new();
    let mut vals: Vec<f64> = Vec::with_capacity(12);
    let mut all_colored = true;
    let mut line: Vec<u8> = Vec::with_capacity(128);
    for i in 0..nv {
        if !content_into(&mut src, &mut line)? {
            return Err(src.err_line(format!("the file ends at vertex {i}; the header says {nv}")));
        }
        vals.clear();
        for tok in tokens(&line) {
            let v = parse_f64(tok)
                .ok_or_else(|| src.err_line(format!("expected a number, found {}", show(tok))))?;
            if !v.is_finite() {
                return Err(src.err_line(format!("vertex {i}: non-finite value")));
            }
            vals.push(v);
        }
        if vals.len() < 3 {
            return Err(
                src.err_line(format!("vertex {i} has {} coordinates, expected 3", vals.len()))
            );
        }
        positions.push(Point3::new(vals[0], vals[1], vals[2]));
        let mut k = 3;
        if n {
            let v = vals
                .get(k..k + 3)
                .ok_or_else(|| src.err_line(format!("vertex {i}: missing normal")))?;
            normals.push(Vector3::new(v[0], v[1], v[2]));
            k += 3;
        }
        let tail = vals.len() - k - if st { 2 } else { 0 };
        if c || (!st && !n && (tail == 3 || tail == 4)) {
            if tail != 3 && tail != 4 {
                return Err(src.err_line(format!("vertex {i}: expected an r g b [a] colour")));
            }
            let mut col = [1.0f32; 4];
            let ints = vals[k..k + tail].iter().any(|&x| x > 1.0);
            for (j, &x) in vals[k..k + tail].iter().enumerate() {
                col[j] = if ints { (x / 255.0) as f32 } else { x as f32 };
            }
            colors.push(col);
            k += tail;
        } else {
            all_colored = false;
        }
        if st {
            let v = vals
                .get(k..k + 2)
                .ok_or_else(|| src.err_line(format!("vertex {i}: missing texture coordinates")))?;
            uvs.push([v[0], v[1]]);
        }
    }
    let mut faces: Vec<[u32; 3]> = Vec::with_capacity(cap(nf));
    let mut poly: Vec<u32> = Vec::with_capacity(8);
    for f in 0..nf {
        if !content_into(&mut src, &mut line)? {
            return Err(src.err_line(format!("the file ends at face {f}; the header says {nf}")));
        }
        let mut t = tokens(&line);
        let first = t.next().unwrap_or_default();
        let k = parse_i64(first)
            .ok_or_else(|| src.err_line(format!("face {f}: bad vertex count {}", show(first))))?;
        if k < 3 {
            return Err(src.err_line(format!("face {f} has {k} vertices; a face needs at least 3")));
        }
        let k = k as usize;
        poly.clear();
        for _ in 0..k {
            let Some(tok) = t.next() else {
                return Err(src.err_line(format!("face {f}: {} indices, expected {k}", poly.len())));
            };
            let i = parse_i64(tok)
                .ok_or_else(|| src.err_line(format!("face {f}: bad index {}", show(tok))))?;
            if i < 0 || i as usize >= nv {
                return Err(src
                    .err_line(format!("face {f}: vertex index {i} out of range ({nv} vertices)")));
            }
            poly.push(i as u32);
        }
        if k > 3 && (poly.windows(2).any(|w| w[0] == w[1]) || poly[0] == poly[k - 1]) {
            return Err(src.err_line(format!("face {f}: polygon repeats a vertex")));
        }
        triangulate_polygon(&positions, &poly, f, &mut faces)?;
    }
    if content(&mut src)?.is_some() {
        return Err(src.err_line("data after the last face (counts in the header too small?)"));
    }
    Ok(RawMesh {
        colors: (all_colored && !colors.is_empty()).then_some(colors),
        normals: n.then_some(normals),
        uvs: st.then_some(uvs),
        positions,
        faces,
        ..RawMesh::default()
    })
}

/// Writes `OFF` (or `COFF` with `r g b a` floats when the mesh has colours).
pub(crate) fn write(out: &mut Vec<u8>, mesh: &TriMesh) {
    let colors = mesh.attributes().colors.as_ref();
    let mut s = String::with_capacity(mesh.n_vertices() * 40 + mesh.n_faces() * 20);
    s.push_str(if colors.is_some() { "COFF\n" } else { "OFF\n" });
    let _ = writeln!(s, "{} {} 0", mesh.n_vertices(), mesh.n_faces());
    for (i, p) in mesh.positions().iter().enumerate() {
        let _ = write!(s, "{} {} {}", p.x, p.y, p.z);
        if let Some(c) = colors {
            let c = c[i];
            let _ = write!(s, " {} {} {} {}", c[0], c[1], c[2], c[3]);
        }
        s.push('\n');
    }
    for f in mesh.faces() {
        let _ = writeln!(s, "3 {} {} {}", f[0], f[1], f[2]);
    }
    out.extend_from_slice(s.as_bytes());
}
