//! Stanford PLY: our own streaming reader and writer.
//!
//! Reader: `ascii`, `binary_little_endian` and `binary_big_endian`; every scalar type under both
//! naming schemes (`char`/`int8` … `double`/`float64`); `face` elements with any list count and
//! index types (`vertex_indices` or `vertex_index`), triangulated by ear clipping when larger
//! than triangles; `tristrips` with `-1` restarts (alternating winding, degenerate stitching
//! triangles dropped); vertex `nx ny nz`, UVs (`u v`, `s t`, `texture_u texture_v`), colours
//! `red green blue [alpha]` (integers scaled by their type's maximum, floats kept). Other elements
//! and properties are skipped. Binary data are decoded straight into the final arrays.

mod header;
mod write;

use std::io::Read;
use std::path::Path;

use nalgebra::{Point3, Vector3};

use super::RawMesh;
use super::source::{Source, parse_f64, show, tokens};
use crate::error::Result;
use crate::triangulate::triangulate_polygon;
use header::{Element, Encoding, Header, Property, Scalar};

pub(crate) use write::write;
pub use write::{PlyWriteOptions, write_ply, write_ply_cloud};

/// Largest up-front reservation taken from a header count (elements beyond it grow the arrays).
const MAX_RESERVE: usize = 1 << 22;

/// Where a vertex property goes.
#[derive(Clone, Copy, PartialEq)]
enum Slot {
    Pos(usize),
    Normal(usize),
    Uv(usize),
    Color(usize),
    Skip,
}

fn slot_of(name: &str) -> Slot {
    match name {
        "x" => Slot::Pos(0),
        "y" => Slot::Pos(1),
        "z" => Slot::Pos(2),
        "nx" => Slot::Normal(0),
        "ny" => Slot::Normal(1),
        "nz" => Slot::Normal(2),
        "u" | "s" | "texture_u" | "texture_s" => Slot::Uv(0),
        "v" | "t" | "texture_v" | "texture_t" => Slot::Uv(1),
        "red" | "r" => Slot::Color(0),
        "green" | "g" => Slot::Color(1),
        "blue" | "b" => Slot::Color(2),
        "alpha" | "a" => Slot::Color(3),
        _ => Slot::Skip,
    }
}

/// What we collect from the vertex element.
struct VertexSink {
    slots: Vec<Slot>,
    types: Vec<Scalar>,
    has: [bool; 4],
    positions: Vec<Point3<f64>>,
    normals: Vec<Vector3<f64>>,
    uvs: Vec<[f64; 2]>,
    colors: Vec<[f32; 4]>,
}

impl VertexSink {
    fn new(el: &Element, path: &Path) -> Result<Self> {
        let mut slots = Vec::new();
        let mut types = Vec::new();
        let mut has = [false; 4];
        let mut seen_pos = [false; 3];
        for p in &el.props {
            let s = match p {
                Property::Scalar { name, ty } => {
                    types.push(*ty);
                    slot_of(name)
                }
                Property::List { .. } => {
                    types.push(Scalar::U8);
                    Slot::Skip
                }
            };
            match s {
                Slot::Pos(k) => seen_pos[k] = true,
                Slot::Normal(_) => has[1] = true,
                Slot::Uv(_) => has[2] = true,
                Slot::Color(_) => has[3] = true,
                Slot::Skip => {}
            }
            slots.push(s);
        }
        if !seen_pos.iter().all(|&b| b) {
            return Err(super::parse_err(path, "header", "the vertex element lacks x, y or z"));
        }
        // Counts come from the file: cap the reservation so a corrupt count cannot abort us.
        let n = el.count.min(MAX_RESERVE);
        let cap = |b: bool| if b { n } else { 0 };
        Ok(Self {
            slots,
            types,
            has,
            positions: Vec::with_capacity(n),
            normals: Vec::with_capacity(cap(has[1])),
            uvs: Vec::with_capacity(cap(has[2])),
            colors: Vec::with_capacity(cap(has[3])),
        })
    }

    #[inline(always)]
    fn push(&mut self, vals: &[f64; 16]) {
        let mut p = [0.0; 3];
        let mut n = [0.0; 3];
        let mut t = [0.0; 2];
        let mut c = [0.0f32, 0.0, 0.0, 1.0];
        for (k, s) in self.slots.iter().enumerate() {
            match *s {
                Slot::Pos(i) => p[i] = vals[k],
                Slot::Normal(i) => n[i] = vals[k],
                Slot::Uv(i) => t[i] = vals[k],
                Slot::Color(i) => c[i] = color_value(vals[k], self.types[k]),
                Slot::Skip => {}
            }
        }
        self.positions.push(Point3::new(p[0], p[1], p[2]));
        if self.has[1] {
            self.normals.push(Vector3::new(n[0], n[1], n[2]));
        }
        if self.has[2] {
            self.uvs.push(t);
        }
        if self.has[3] {
            self.colors.push(c);
        }
    }
}

fn color_value(v: f64, ty: Scalar) -> f32 {
    match ty {
        Scalar::F32 | Scalar::F64 => v as f32,
        t => (v / t.max_int()) as f32,
    }
}

/// Face or strip collection.
struct FaceSink {
    strips: bool,
    faces: Vec<[u32; 3]>,
    polys: Vec<(usize, usize, usize, usize)>,
    poly_idx: Vec<u32>,
    n_records: usize,
}

impl FaceSink {
    /// Adds one list record (already range-checked against the vertex count, except `-1` in strips).
    fn push(&mut self, idx: &[i64], n_vertices: usize, path: &Path) -> Result<()> {
        let rec = self.n_records;
        self.n_records += 1;
        let what = if self.strips { "strip" } else { "face" };
        let err = |m: String| super::parse_err(path, format!("{what} {rec}"), m);
        for &i in idx {
            if !(self.strips && i == -1) && (i < 0 || i as usize >= n_vertices) {
                return Err(err(format!("vertex index {i} out of range ({n_vertices} vertices)")));
            }
        }
        if self.strips {
            decode_strip(idx, &mut self.faces);
            return Ok(());
        }
        match idx.len() {
            n if n < 3 => Err(err(format!("a face needs at least 3 vertices, found {n}"))),
            3 => {
                self.faces.push([idx[0] as u32, idx[1] as u32, idx[2] as u32]);
                Ok(())
            }
            n => {
                self.polys.push((self.faces.len(), self.poly_idx.len(), n, rec));
                self.poly_idx.extend(idx.iter().map(|&i| i as u32));
                Ok(())
            }
        }
    }

    fn finish(self, positions: &[Point3<f64>], path: &Path) -> Result<Vec<[u32; 3]>> {
        if self.polys.is_empty() {
            return Ok(self.faces);
        }
        let mut out = Vec::with_capacity(self.faces.len() + self.polys.len() * 2);
        let mut next = 0;
        for &(at, start, n, rec) in &self.polys {
            out.extend_from_slice(&self.faces[next..at]);
            next = at;
            let poly = &self.poly_idx[start..start + n];
            if poly.windows(2).any(|w| w[0] == w[1]) || poly[0] == poly[n - 1] {
                return Err(super::parse_err(
                    path,
                    format!("face {rec}"),
                    "polygon repeats a vertex",
                ));
            }
            triangulate_polygon(positions, poly, rec, &mut out)?;
        }
        out.extend_from_slice(&self.faces[next..]);
        Ok(out)
    }
}

/// Triangle strips: `-1` restarts; odd triangles are flipped so all keep the strip's winding;
/// triangles with a repeated vertex (used to stitch strips) are dropped.
fn decode_strip(idx: &[i64], out: &mut Vec<[u32; 3]>) {
    for run in idx.split(|&i| i == -1) {
        for k in 2..run.len() {
            let (a, b, c) = (run[k - 2] as u32, run[k - 1] as u32, run[k] as u32);
            if a == b || b == c || a == c {
                continue;
            }
            out.push(if k % 2 == 0 { [a, b, c] } else { [b, a, c] });
        }
    }
}

pub(crate) fn read<R: Read>(reader: R, path: &Path) -> Result<RawMesh> {
    let mut src = Source::new(reader, path);
    let header = header::parse(&mut src)?;
    let mut verts: Option<VertexSink> = None;
    let mut faces: Option<FaceSink> = None;
    for el in &header.elements {
        match el.name.as_str() {
            "vertex" if verts.is_none() => {
                let mut sink = VertexSink::new(el, path)?;
                read_vertices(&mut src, &header, el, &mut sink)?;
                verts = Some(sink);
            }
            "face" | "tristrips" if faces.is_none() => {
                let n_vertices = verts.as_ref().map_or(0, |v| v.positions.len());
                let mut sink = FaceSink {
                    strips: el.name == "tristrips",
                    faces: Vec::with_capacity(if el.name == "face" {
                        el.count.min(MAX_RESERVE)
                    } else {
                        0
                    }),
                    polys: Vec::new(),
                    poly_idx: Vec::new(),
                    n_records: 0,
                };
                read_faces(&mut src, &header, el, &mut sink, n_vertices)?;
                faces = Some(sink);
            }
            _ => skip_element(&mut src, &header, el)?,
        }
    }
    if header.encoding == Encoding::Ascii {
        while let Some(line) = src.line()? {
            if tokens(line).next().is_some() {
                return Err(
                    src.err_line("data after the last element (counts in the header too small?)")
                );
            }
        }
    }
    let Some(v) = verts else {
        return Err(super::parse_err(path, "header", "no vertex element"));
    };
    let faces = match faces {
        Some(f) => f.finish(&v.positions, path)?,
        None => Vec::new(),
    };
    let raw = RawMesh {
        normals: v.has[1].then_some(v.normals),
        uvs: v.has[2].then_some(v.uvs),
        colors: v.has[3].then_some(v.colors),
        positions: v.positions,
        faces,
        ..RawMesh::default()
    };
    raw.check_finite(path)?;
    Ok(raw)
}

fn read_vertices<R: Read>(
    src: &mut Source<R>,
    header: &Header,
    el: &Element,
    sink: &mut VertexSink,
) -> Result<()> {
    let mut vals = [0.0f64; 16];
    let all_scalar = el.props.iter().all(|p| matches!(p, Property::Scalar { .. }));
    if header.encoding != Encoding::Ascii && all_scalar && el.props.len() <= 16 {
        // Fixed-size records: decode blocks straight from the buffer.
        let offs: Vec<(usize, Scalar)> = {
            let mut o = 0;
            sink.types
                .iter()
                .map(|&t| {
                    let r = (o, t);
                    o += t.size();
                    r
                })
                .collect()
        };
        let rec: usize = sink.types.iter().map(|t| t.size()).sum();
        let big = header.encoding == Encoding::BigEndian;
        let per_block = (1 << 16) / rec.max(1) + 1;
        let mut left = el.count;
        while left > 0 {
            let k = left.min(per_block);
            let bytes = src.take(k * rec, "the vertex data")?;
            for r in bytes.chunks_exact(rec) {
                for (j, &(o, t)) in offs.iter().enumerate() {
                    vals[j] = t.decode(&r[o..], big);
                }
                sink.push(&vals);
            }
            left -= k;
        }
        return Ok(());
    }
    let mut rec = Record::new(header, "vertex");
    for i in 0..el.count {
        rec.start(src, i)?;
        for (j, p) in el.props.iter().enumerate() {
            match p {
                Property::Scalar { ty, .. } => {
                    let v = rec.scalar(src, *ty)?;
                    if j < 16 {
                        vals[j] = v;
                    }
                }
                Property::List { count, item, .. } => {
                    let n = rec.count(src, *count)?;
                    for _ in 0..n {
                        rec.scalar(src, *item)?;
                    }
                }
            }
        }
        rec.end(src)?;
        sink.push(&vals);
    }
    Ok(())
}

fn read_faces<R: Read>(
    src: &mut Source<R>,
    header: &Header,
    el: &Element,
    sink: &mut FaceSink,
    n_vertices: usize,
) -> Result<()> {
    let target = el
        .props
        .iter()
        .position(|p| matches!(p, Property::List { name, .. } if name == "vertex_indices" || name == "vertex_index"));
    let Some(target) = target else {
        return Err(super::parse_err(
            &src.path,
            "header",
            format!("element `{}` has no vertex_indices list", el.name),
        ));
    };
    let path = src.path.clone();
    let mut idx: Vec<i64> = Vec::with_capacity(16);
    // Fast path: the common binary layout `list uchar int|uint vertex_indices` alone, triangles.
    if let (Encoding::LittleEndian | Encoding::BigEndian, [Property::List { count, item, .. }]) =
        (header.encoding, el.props.as_slice())
    {
        let big = header.encoding == Encoding::BigEndian;
        let (cs, is) = (count.size(), item.size());
        let tri = cs + 3 * is;
        let integer_items = !matches!(item, Scalar::F32 | Scalar::F64);
        for _ in 0..el.count {
            // Triangles in one step: read a whole triangle record, keep it when its count is 3.
            if !sink.strips && integer_items && src.has(tri)? {
                let b = src.take(tri, "")?;
                if count.decode(b, big) == 3.0 {
                    let t = [
                        item.decode_int(&b[cs..], big),
                        item.decode_int(&b[cs + is..], big),
                        item.decode_int(&b[cs + 2 * is..], big),
                    ];
                    if t.iter().all(|&i| i >= 0 && (i as usize) < n_vertices) {
                        sink.faces.push([t[0] as u32, t[1] as u32, t[2] as u32]);
                        sink.n_records += 1;
                        continue;
                    }
                }
                src.unread(tri);
            }
            let off = src.offset();
            let c = count.decode(src.take(cs, "a face's vertex count")?, big);
            let n = list_len(c)
                .ok_or_else(|| src.err_at(format!("byte {off}"), format!("bad list count {c}")))?;
            let bytes = src.take(n * is, "a face's indices")?;
            idx.clear();
            idx.extend(bytes.chunks_exact(is).map(|b| item.decode_int(b, big)));
            sink.push(&idx, n_vertices, &path)?;
        }
        return Ok(());
    }
    let mut rec = Record::new(header, &el.name);
    for i in 0..el.count {
        rec.start(src, i)?;
        for (j, p) in el.props.iter().enumerate() {
            match p {
                Property::Scalar { ty, .. } => {
                    rec.scalar(src, *ty)?;
                }
                Property::List { count, item, .. } => {
                    let n = rec.count(src, *count)?;
                    if j == target {
                        idx.clear();
                        for _ in 0..n {
                            let v = rec.scalar(src, *item)?;
                            if v.fract() != 0.0 {
                                return Err(src.err_at(
                                    format!("{} {i}", el.name),
                                    "non-integer vertex index",
                                ));
                            }
                            idx.push(v as i64);
                        }
                    } else {
                        for _ in 0..n {
                            rec.scalar(src, *item)?;
                        }
                    }
                }
            }
        }
        rec.end(src)?;
        sink.push(&idx, n_vertices, &path)?;
    }
    Ok(())
}

fn skip_element<R: Read>(src: &mut Source<R>, header: &Header, el: &Element) -> Result<()> {
    let mut rec = Record::new(header, &el.name);
    for i in 0..el.count {
        rec.start(src, i)?;
        for p in &el.props {
            match p {
                Property::Scalar { ty, .. } => {
                    rec.scalar(src, *ty)?;
                }
                Property::List { count, item, .. } => {
                    let n = rec.count(src, *count)?;
                    for _ in 0..n {
                        rec.scalar(src, *item)?;
                    }
                }
            }
        }
        rec.end(src)?;
    }
    Ok(())
}

fn list_len(c: f64) -> Option<usize> {
    (c >= 0.0 && c.fract() == 0.0 && c <= 1e6).then_some(c as usize)
}

/// Reads the records of one element, ascii (a line of tokens) or binary; the token buffer is
/// reused from record to record.
struct Record<'n> {
    vals: Vec<f64>,
    k: usize,
    ascii: bool,
    big: bool,
    name: &'n str,
    i: usize,
}

impl<'n> Record<'n> {
    fn new(header: &Header, name: &'n str) -> Self {
        Self {
            vals: Vec::with_capacity(16),
            k: 0,
            ascii: header.encoding == Encoding::Ascii,
            big: header.encoding == Encoding::BigEndian,
            name,
            i: 0,
        }
    }

    fn what(&self) -> String {
        format!("{} {}", self.name, self.i)
    }

    /// Starts record `i` (for ascii: reads its line, skipping blank ones).
    fn start<R: Read>(&mut self, src: &mut Source<R>, i: usize) -> Result<()> {
        self.i = i;
        self.k = 0;
        if !self.ascii {
            return Ok(());
        }
        loop {
            let Some(line) = src.line()? else {
                return Err(src.err_line(format!(
                    "the file ends before {} (fewer elements than the header says)",
                    self.what()
                )));
            };
            self.vals.clear();
            let mut bad = None;
            for t in tokens(line) {
                match parse_f64(t) {
                    Some(v) => self.vals.push(v),
                    None => {
                        bad = Some(show(t));
                        break;
                    }
                }
            }
            if let Some(b) = bad {
                return Err(src.err_line(format!("{}: expected a number, found {b}", self.what())));
            }
            if !self.vals.is_empty() {
                return Ok(());
            }
        }
    }

    fn scalar<R: Read>(&mut self, src: &mut Source<R>, ty: Scalar) -> Result<f64> {
        if self.ascii {
            let v = *self
                .vals
                .get(self.k)
                .ok_or_else(|| src.err_line(format!("{}: too few values", self.what())))?;
            self.k += 1;
            return Ok(v);
        }
        if src.has(ty.size())? {
            Ok(ty.decode(src.take(ty.size(), "")?, self.big))
        } else {
            Err(src.err_byte(format!("the file ends inside {} (truncated)", self.what())))
        }
    }

    fn count<R: Read>(&mut self, src: &mut Source<R>, ty: Scalar) -> Result<usize> {
        let c = self.scalar(src, ty)?;
        list_len(c).ok_or_else(|| src.err_at(self.what(), format!("bad list count {c}")))
    }

    fn end<R: Read>(&self, src: &Source<R>) -> Result<()> {
        if self.ascii && self.k != self.vals.len() {
            return Err(src.err_line(format!(
                "{}: {} values, expected {}",
                self.what(),
                self.vals.len(),
                self.k
            )));
        }
        Ok(())
    }
}
