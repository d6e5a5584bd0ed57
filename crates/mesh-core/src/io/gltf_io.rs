//! glTF 2.0 and GLB through the `gltf` crate (reading) and a small writer of our own.
//!
//! Reading takes every primitive of the default scene (or of the first scene when none is marked
//! default) whose mode is triangles, triangle strip or triangle fan, applies the node transforms
//! (normals by the inverse transpose) and concatenates the primitives without welding them.
//! Indexed and non-indexed primitives are both read. Buffers come from the GLB binary chunk, from
//! base64 data URIs or from files next to the `.gltf` (URIs are used as relative paths, without
//! percent-decoding). Normals are kept only when every primitive has them; UVs and colours are not
//! read. Other modes (points, lines) are skipped.
//!
//! Writing produces one mesh, one node, `POSITION` (f32, with the required min/max), `NORMAL`
//! (the mesh's normals or area-weighted ones), `u32` indices and optionally `COLOR_0` (RGBA f32).

use std::borrow::Cow;
use std::fmt::Write as _;
use std::path::Path;

use gltf::mesh::Mode;
use nalgebra::{Matrix3, Matrix4, Point3, Vector3};

use super::{RawMesh, base64, colormap, parse_err};
use crate::error::{MeshError, Result};
use crate::mesh::TriMesh;

pub(crate) fn read(bytes: &[u8], path: &Path) -> Result<RawMesh> {
    if bytes.is_empty() {
        return Err(parse_err(path, "byte 0", "empty file"));
    }
    // The accessor reader of the `gltf` crate does unchecked arithmetic on counts and strides;
    // counts are checked below, and any remaining panic is turned into an error here.
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| read_inner(bytes, path)))
        .unwrap_or_else(|_| Err(parse_err(path, "file", "malformed glTF (the decoder failed)")))
}

fn read_inner(bytes: &[u8], path: &Path) -> Result<RawMesh> {
    let g = gltf::Gltf::from_slice(bytes)
        .map_err(|e| parse_err(path, "file", format!("invalid glTF: {e}")))?;
    let doc = &g.document;
    let mut buffers: Vec<Cow<'_, [u8]>> = Vec::new();
    for b in doc.buffers() {
        let data: Cow<'_, [u8]> = match b.source() {
            gltf::buffer::Source::Bin => Cow::Borrowed(g.blob.as_deref().ok_or_else(|| {
                parse_err(path, format!("buffer {}", b.index()), "GLB has no binary chunk")
            })?),
            gltf::buffer::Source::Uri(uri) => Cow::Owned(load_uri(uri, path, b.index())?),
        };
        if data.len() < b.length() {
            return Err(parse_err(
                path,
                format!("buffer {}", b.index()),
                format!("{} bytes, the file declares {}", data.len(), b.length()),
            ));
        }
        buffers.push(data);
    }
    for a in doc.accessors() {
        if a.count() == 0 || a.count() > u32::MAX as usize {
            return Err(parse_err(
                path,
                format!("accessor {}", a.index()),
                format!("bad count {}", a.count()),
            ));
        }
    }
    let scene = doc
        .default_scene()
        .or_else(|| doc.scenes().next())
        .ok_or_else(|| parse_err(path, "file", "no scene"))?;
    let mut out = RawMesh::default();
    let mut normals = Some(Vec::new());
    let mut stack: Vec<(gltf::Node<'_>, Matrix4<f64>, usize)> =
        scene.nodes().map(|n| (n, Matrix4::identity(), 0)).collect();
    while let Some((node, parent, depth)) = stack.pop() {
        if depth > 64 {
            return Err(parse_err(
                path,
                format!("node {}", node.index()),
                "node hierarchy too deep (a cycle?)",
            ));
        }
        let local: [[f32; 4]; 4] = node.transform().matrix();
        let m = parent * Matrix4::from_fn(|r, c| f64::from(local[c][r]));
        if let Some(mesh) = node.mesh() {
            for prim in mesh.primitives() {
                add_primitive(&prim, &m, &buffers, &mut out, &mut normals, path)?;
            }
        }
        stack.extend(node.children().map(|c| (c, m, depth + 1)));
    }
    out.normals = normals.filter(|n| !n.is_empty() && n.len() == out.positions.len());
    Ok(out)
}

fn load_uri(uri: &str, path: &Path, index: usize) -> Result<Vec<u8>> {
    let loc = || format!("buffer {index}");
    if let Some(rest) = uri.strip_prefix("data:") {
        let data = rest
            .split_once(";base64,")
            .map(|(_, d)| d)
            .ok_or_else(|| parse_err(path, loc(), "data URI is not base64"))?;
        return base64::decode(data.as_bytes())
            .ok_or_else(|| parse_err(path, loc(), "invalid base64 in data URI"));
    }
    let file = path.parent().unwrap_or(Path::new(".")).join(uri);
    std::fs::read(&file).map_err(|source| MeshError::Io { path: file, source })
}

fn add_primitive(
    prim: &gltf::Primitive<'_>,
    m: &Matrix4<f64>,
    buffers: &[Cow<'_, [u8]>],
    out: &mut RawMesh,
    normals: &mut Option<Vec<Vector3<f64>>>,
    path: &Path,
) -> Result<()> {
    let mode = prim.mode();
    if !matches!(mode, Mode::Triangles | Mode::TriangleStrip | Mode::TriangleFan) {
        return Ok(());
    }
    let loc = || format!("mesh primitive {}", prim.index());
    let reader = prim.reader(|b| buffers.get(b.index()).map(|d| &d[..]));
    let pos = reader
        .read_positions()
        .ok_or_else(|| parse_err(path, loc(), "no readable POSITION accessor"))?;
    let base = out.positions.len();
    let lin: Matrix3<f64> = m.fixed_view::<3, 3>(0, 0).into_owned();
    for p in pos {
        let q = m.transform_point(&Point3::new(f64::from(p[0]), f64::from(p[1]), f64::from(p[2])));
        out.positions.push(q);
    }
    let n_new = out.positions.len() - base;
    if let Some(acc) = normals.as_mut() {
        match reader.read_normals() {
            Some(ns) => {
                let nm = lin.try_inverse().map(|i| i.transpose()).unwrap_or(lin);
                let before = acc.len();
                acc.extend(ns.map(|n| {
                    let v = nm * Vector3::new(f64::from(n[0]), f64::from(n[1]), f64::from(n[2]));
                    let l = v.norm();
                    if l > 0.0 { v / l } else { v }
                }));
                if acc.len() - before != n_new {
                    *normals = None;
                }
            }
            None => *normals = None,
        }
    }
    let idx: Vec<u32> = match reader.read_indices() {
        Some(i) => i.into_u32().collect(),
        None => (0..n_new as u32).collect(),
    };
    if let Some(&bad) = idx.iter().find(|&&i| i as usize >= n_new) {
        return Err(parse_err(path, loc(), format!("index {bad} out of range ({n_new} vertices)")));
    }
    let b = base as u32;
    let flip = lin.determinant() < 0.0;
    let mut push = |t: [u32; 3]| {
        let t = if flip { [t[0], t[2], t[1]] } else { t };
        out.faces.push(t.map(|i| i + b));
    };
    match mode {
        Mode::Triangles => {
            if idx.len() % 3 != 0 {
                return Err(parse_err(
                    path,
                    loc(),
                    format!("{} indices is not a multiple of 3", idx.len()),
                ));
            }
            idx.chunks_exact(3).for_each(|t| push([t[0], t[1], t[2]]));
        }
        Mode::TriangleStrip => {
            for k in 2..idx.len() {
                let (a, bb, c) = (idx[k - 2], idx[k - 1], idx[k]);
                if a != bb && bb != c && a != c {
                    push(if k % 2 == 0 { [a, bb, c] } else { [bb, a, c] });
                }
            }
        }
        _ => {
            for k in 2..idx.len() {
                let (a, bb, c) = (idx[0], idx[k - 1], idx[k]);
                if a != bb && bb != c && a != c {
                    push([a, bb, c]);
                }
            }
        }
    }
    Ok(())
}

/// Writes a GLB, optionally with `values` (one per vertex) baked into `COLOR_0` by
/// [`colormap::bake`] (linear from the values' finite min to max).
///
/// # Errors
/// [`MeshError::InvalidArgument`] when `values` has the wrong length.
pub fn write_glb(mesh: &TriMesh, values: Option<&[f64]>) -> Result<Vec<u8>> {
    write(mesh, values, true)
}

pub(crate) fn write(mesh: &TriMesh, values: Option<&[f64]>, glb: bool) -> Result<Vec<u8>> {
    let n = mesh.n_vertices();
    let colors = match values {
        Some(v) if v.len() != n => {
            return Err(MeshError::InvalidArgument(format!("{} values for {n} vertices", v.len())));
        }
        Some(v) => Some(colormap::bake(v)),
        None => None,
    };
    let normals = mesh.attributes().normals.clone().unwrap_or_else(|| {
        crate::geometry::vertex_normals(mesh, crate::geometry::NormalWeighting::Area)
    });
    let mut bin: Vec<u8> =
        Vec::with_capacity(n * 24 + mesh.n_faces() * 12 + colors.as_ref().map_or(0, |_| n * 16));
    let mut lo = [f32::INFINITY; 3];
    let mut hi = [f32::NEG_INFINITY; 3];
    for p in mesh.positions() {
        for k in 0..3 {
            let c = p[k] as f32;
            lo[k] = lo[k].min(c);
            hi[k] = hi[k].max(c);
            bin.extend_from_slice(&c.to_le_bytes());
        }
    }
    let nrm_off = bin.len();
    for v in &normals {
        for k in 0..3 {
            bin.extend_from_slice(&(v[k] as f32).to_le_bytes());
        }
    }
    let col_off = bin.len();
    if let Some(c) = &colors {
        for c in c {
            for x in c {
                bin.extend_from_slice(&x.to_le_bytes());
            }
        }
    }
    let idx_off = bin.len();
    for f in mesh.faces() {
        for i in f {
            bin.extend_from_slice(&i.to_le_bytes());
        }
    }
    let total = bin.len();
    let uri = if glb {
        String::new()
    } else {
        format!(r#","uri":"data:application/octet-stream;base64,{}""#, base64::encode(&bin))
    };
    let mut j = String::new();
    let _ = write!(
        j,
        r#"{{"asset":{{"version":"2.0","generator":"meridian"}},"scene":0,"scenes":[{{"nodes":[0]}}],"nodes":[{{"mesh":0}}],"#
    );
    let color_attr = if colors.is_some() { r#","COLOR_0":2"# } else { "" };
    let idx_acc = if colors.is_some() { 3 } else { 2 };
    let _ = write!(
        j,
        r#""meshes":[{{"primitives":[{{"attributes":{{"POSITION":0,"NORMAL":1{color_attr}}},"indices":{idx_acc},"mode":4}}]}}],"#
    );
    let _ = write!(j, r#""buffers":[{{"byteLength":{total}{uri}}}],"bufferViews":["#);
    let _ = write!(j, r#"{{"buffer":0,"byteOffset":0,"byteLength":{},"target":34962}},"#, nrm_off);
    let _ = write!(
        j,
        r#"{{"buffer":0,"byteOffset":{nrm_off},"byteLength":{},"target":34962}},"#,
        col_off - nrm_off
    );
    if colors.is_some() {
        let _ = write!(
            j,
            r#"{{"buffer":0,"byteOffset":{col_off},"byteLength":{},"target":34962}},"#,
            idx_off - col_off
        );
    }
    let _ = write!(
        j,
        r#"{{"buffer":0,"byteOffset":{idx_off},"byteLength":{},"target":34963}}],"#,
        total - idx_off
    );
    let f = |x: f32| format!("{x:?}");
    let _ = write!(
        j,
        r#""accessors":[{{"bufferView":0,"componentType":5126,"count":{n},"type":"VEC3","min":[{},{},{}],"max":[{},{},{}]}},"#,
        f(lo[0]),
        f(lo[1]),
        f(lo[2]),
        f(hi[0]),
        f(hi[1]),
        f(hi[2])
    );
    let _ = write!(j, r#"{{"bufferView":1,"componentType":5126,"count":{n},"type":"VEC3"}},"#);
    if colors.is_some() {
        let _ = write!(j, r#"{{"bufferView":2,"componentType":5126,"count":{n},"type":"VEC4"}},"#);
    }
    let _ = write!(
        j,
        r#"{{"bufferView":{idx_acc},"componentType":5125,"count":{},"type":"SCALAR"}}]}}"#,
        mesh.n_faces() * 3
    );
    if !glb {
        return Ok(j.into_bytes());
    }
    let mut json = j.into_bytes();
    while json.len() % 4 != 0 {
        json.push(b' ');
    }
    while bin.len() % 4 != 0 {
        bin.push(0);
    }
    let len = 12 + 8 + json.len() + 8 + bin.len();
    let mut out = Vec::with_capacity(len);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(len as u32).to_le_bytes());
    out.extend_from_slice(&(json.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&json);
    out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(&bin);
    Ok(out)
}
