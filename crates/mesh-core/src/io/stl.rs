//! STL, ascii and binary. Corners are welded on read.
//!
//! Binary is recognised by its size (`84 + 50·n` bytes for the `n` in its header), so a binary
//! file whose 80-byte header starts with `solid` is still read as binary. Welding merges corners
//! whose coordinates are bit-for-bit equal (after mapping `-0.0` to `0.0`); vertices are numbered
//! in order of first appearance, so the result is deterministic. A triangle two of whose corners
//! weld together is an error naming it: STL has no way to say such a triangle was intended.

use std::collections::HashMap;
use std::path::Path;

use nalgebra::Point3;

use super::RawMesh;
use super::source::{parse_f64, show, tokens};
use crate::error::Result;
use crate::mesh::TriMesh;

pub(crate) fn read(bytes: &[u8], path: &Path) -> Result<RawMesh> {
    if bytes.is_empty() {
        return Err(super::parse_err(path, "byte 0", "empty file"));
    }
    if bytes.len() >= 84 {
        let n = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as u64;
        if bytes.len() as u64 == 84 + 50 * n {
            return read_binary(bytes, n as usize, path);
        }
    }
    // An ASCII file may start with a UTF-8 byte-order mark (a binary one is recognised by its
    // size above, whatever its header holds).
    let text = bytes.strip_prefix(super::source::BOM).unwrap_or(bytes);
    let head = &text[..text.len().min(512)];
    let starts_solid = tokens(head).next() == Some(b"solid");
    // Text has no NUL bytes; a binary header that starts with `solid` is followed by binary data.
    if starts_solid && !head.contains(&0) {
        return read_ascii(text, path);
    }
    if bytes.len() < 84 {
        return Err(super::parse_err(
            path,
            format!("byte {}", bytes.len()),
            "binary STL header truncated",
        ));
    }
    let n = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as u64;
    Err(super::parse_err(
        path,
        format!("byte {}", bytes.len()),
        format!(
            "binary STL of {n} triangles needs {} bytes, the file has {}",
            84 + 50 * n,
            bytes.len()
        ),
    ))
}

struct Welder {
    map: HashMap<[u64; 3], u32>,
    positions: Vec<Point3<f64>>,
    faces: Vec<[u32; 3]>,
}

impl Welder {
    fn new(n_tri: usize) -> Self {
        let cap = n_tri.min(1 << 24);
        Self {
            map: HashMap::with_capacity(cap / 2 + 3),
            positions: Vec::with_capacity(cap / 2 + 3),
            faces: Vec::with_capacity(cap),
        }
    }
    fn vertex(&mut self, p: [f64; 3]) -> u32 {
        // Adding 0.0 maps -0.0 to +0.0 so the two zeros weld.
        let key = p.map(|c| (c + 0.0).to_bits());
        let next = self.positions.len() as u32;
        *self.map.entry(key).or_insert_with(|| {
            self.positions.push(Point3::new(p[0], p[1], p[2]));
            next
        })
    }
    fn triangle(&mut self, c: [[f64; 3]; 3], path: &Path) -> Result<()> {
        let t = self.faces.len();
        if let Some(x) = c.iter().flatten().find(|x| !x.is_finite()) {
            return Err(super::parse_err(
                path,
                format!("triangle {t}"),
                format!("non-finite coordinate {x}"),
            ));
        }
        let f = c.map(|p| self.vertex(p));
        if f[0] == f[1] || f[1] == f[2] || f[0] == f[2] {
            return Err(super::parse_err(
                path,
                format!("triangle {t}"),
                "two corners are at the same position (the triangle collapses after welding)",
            ));
        }
        self.faces.push(f);
        Ok(())
    }
    fn finish(self) -> RawMesh {
        RawMesh { positions: self.positions, faces: self.faces, ..RawMesh::default() }
    }
}

fn read_binary(bytes: &[u8], n: usize, path: &Path) -> Result<RawMesh> {
    if n == 0 {
        return Err(super::parse_err(path, "byte 80", "binary STL with no triangles"));
    }
    let mut w = Welder::new(n);
    for rec in bytes[84..].chunks_exact(50) {
        let f =
            |o: usize| f64::from(f32::from_le_bytes([rec[o], rec[o + 1], rec[o + 2], rec[o + 3]]));
        let c = [0, 1, 2].map(|k| {
            let o = 12 + 12 * k;
            [f(o), f(o + 4), f(o + 8)]
        });
        w.triangle(c, path)?;
    }
    Ok(w.finish())
}

fn read_ascii(bytes: &[u8], path: &Path) -> Result<RawMesh> {
    let mut w = Welder::new(bytes.len() / 200);
    let mut corners: Vec<[f64; 3]> = Vec::with_capacity(3);
    let mut in_loop = false;
    for (i, line) in bytes.split(|&b| b == b'\n').enumerate() {
        let err = |m: String| super::parse_err(path, format!("line {}", i + 1), m);
        let mut t = tokens(line);
        match t.next() {
            Some(b"vertex") => {
                if !in_loop {
                    return Err(err("`vertex` outside `outer loop`".into()));
                }
                let mut p = [0.0; 3];
                for c in &mut p {
                    let tok = t.next().ok_or_else(|| err("`vertex` needs 3 numbers".into()))?;
                    *c = parse_f64(tok)
                        .ok_or_else(|| err(format!("expected a number, found {}", show(tok))))?;
                }
                corners.push(p);
            }
            Some(b"outer") => {
                in_loop = true;
                corners.clear();
            }
            Some(b"endloop") => {
                if corners.len() != 3 {
                    return Err(err(format!("a facet has {} vertices, expected 3", corners.len())));
                }
                w.triangle([corners[0], corners[1], corners[2]], path).map_err(|e| match e {
                    crate::error::MeshError::Parse { path, location, message } => {
                        crate::error::MeshError::Parse {
                            path,
                            location: format!("{location} (line {})", i + 1),
                            message,
                        }
                    }
                    e => e,
                })?;
                in_loop = false;
            }
            Some(b"solid" | b"endsolid" | b"facet" | b"endfacet") | None => {}
            Some(other) => return Err(err(format!("unexpected keyword {}", show(other)))),
        }
    }
    if in_loop {
        return Err(super::parse_err(
            path,
            "end of file",
            "the file ends inside a facet (truncated)",
        ));
    }
    if w.faces.is_empty() {
        return Err(super::parse_err(path, "file", "no facets"));
    }
    Ok(w.finish())
}

/// Writes binary STL (`f32` coordinates, face normals from the corners).
pub(crate) fn write(out: &mut Vec<u8>, mesh: &TriMesh) {
    let mut header = [0u8; 80];
    let tag = b"binary STL written by meridian";
    header[..tag.len()].copy_from_slice(tag);
    out.extend_from_slice(&header);
    out.extend_from_slice(&(mesh.n_faces() as u32).to_le_bytes());
    out.reserve(mesh.n_faces() * 50);
    for f in 0..mesh.n_faces() {
        let [a, b, c] = mesh.triangle(f);
        let n = (b - a).cross(&(c - a));
        let n = if n.norm() > 0.0 { n.normalize() } else { n };
        for v in [n.x, n.y, n.z, a.x, a.y, a.z, b.x, b.y, b.z, c.x, c.y, c.z] {
            out.extend_from_slice(&(v as f32).to_le_bytes());
        }
        out.extend_from_slice(&[0, 0]);
    }
}
