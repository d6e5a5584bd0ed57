//! glTF 2.0 and GLB through the `gltf` crate (reading) and a small writer of our own.
//!
//! Reading takes every primitive of the default scene (or of the first scene when none is marked
//! default) whose mode is triangles, triangle strip or triangle fan, applies the node transforms
//! (normals by the inverse transpose) and concatenates the primitives without welding them.
//! Indexed and non-indexed primitives are both read. Buffers come from the GLB binary chunk, from
//! base64 data URIs or from files next to the `.gltf` (URIs are used as relative paths, without
//! percent-decoding). `NORMAL`, `TEXCOORD_0` (v flipped to OBJ's bottom-left origin) and
//! `COLOR_0` are kept when every primitive has them, and dropped with a warning when only some
//! do. glTF vertices are not welded: a file split at its seams reads as a mesh cut along them.
//! Other modes (points, lines) are skipped.
//!
//! Writing produces one mesh, one node, `POSITION` (f32, with the required min/max), `NORMAL`
//! (the mesh's normals or area-weighted ones), `TEXCOORD_0` when the mesh has UVs, `COLOR_0`
//! (RGBA f32: baked values or the mesh's colours) and `u32` indices. A [`SeamedMesh`] is split
//! at its seams first. With a texture image (a URI relative to the file), the primitive gets a
//! material whose base colour texture is that image.

use std::borrow::Cow;
use std::fmt::Write as _;
use std::path::Path;

use gltf::mesh::Mode;
use nalgebra::{Matrix3, Matrix4, Point3, Vector3};

use super::{RawMesh, base64, colormap, parse_err};
use crate::error::{MeshError, Result};
use crate::mesh::{TriMesh, VertexAttributes};
use crate::seamed::SeamedMesh;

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
    let mut attrs = PerVertex {
        normals: Some(Vec::new()),
        uvs: Some(Vec::new()),
        colors: Some(Vec::new()),
        seen: [false; 3],
    };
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
                add_primitive(&prim, &m, &buffers, &mut out, &mut attrs, path)?;
            }
        }
        stack.extend(node.children().map(|c| (c, m, depth + 1)));
    }
    let n = out.positions.len();
    let PerVertex { normals, uvs, colors, seen } = attrs;
    let mut partial = |name: &str, had_some: bool, kept: bool| {
        if had_some && !kept {
            out.warnings.push(format!(
                "{name} is on some primitives only: dropped (it must be on every primitive)"
            ));
        }
    };
    partial("NORMAL", seen[0], normals.as_ref().is_some_and(|v| v.len() == n));
    partial("TEXCOORD_0", seen[1], uvs.as_ref().is_some_and(|v| v.len() == n));
    partial("COLOR_0", seen[2], colors.as_ref().is_some_and(|v| v.len() == n));
    out.normals = normals.filter(|v| !v.is_empty() && v.len() == n);
    out.uvs = uvs.filter(|v| !v.is_empty() && v.len() == n);
    out.colors = colors.filter(|v| !v.is_empty() && v.len() == n);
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

/// Per-vertex attributes gathered over the primitives: an entry becomes `None` as soon as one
/// primitive lacks it; `seen` says which were on at least one primitive (for the warning).
struct PerVertex {
    normals: Option<Vec<Vector3<f64>>>,
    uvs: Option<Vec<[f64; 2]>>,
    colors: Option<Vec<[f32; 4]>>,
    seen: [bool; 3],
}

fn add_primitive(
    prim: &gltf::Primitive<'_>,
    m: &Matrix4<f64>,
    buffers: &[Cow<'_, [u8]>],
    out: &mut RawMesh,
    attrs: &mut PerVertex,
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
    let nm = lin.try_inverse().map(|i| i.transpose()).unwrap_or(lin);
    let normals = reader.read_normals().map(|ns| {
        ns.map(|n| {
            let v = nm * Vector3::new(f64::from(n[0]), f64::from(n[1]), f64::from(n[2]));
            let l = v.norm();
            if l > 0.0 { v / l } else { v }
        })
        .collect::<Vec<_>>()
    });
    // glTF's UV origin is the image's top-left corner, ours (OBJ's) the bottom-left.
    let uvs = reader
        .read_tex_coords(0)
        .map(|t| t.into_f32().map(|[u, v]| [f64::from(u), 1.0 - f64::from(v)]).collect::<Vec<_>>());
    let colors = reader.read_colors(0).map(|c| c.into_rgba_f32().collect::<Vec<_>>());
    attrs.seen[0] |= normals.is_some();
    attrs.seen[1] |= uvs.is_some();
    attrs.seen[2] |= colors.is_some();
    append(&mut attrs.normals, normals, n_new);
    append(&mut attrs.uvs, uvs, n_new);
    append(&mut attrs.colors, colors, n_new);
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

/// `s` as a JSON string literal (quotes, backslashes and control characters escaped).
fn json_string(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if u32::from(c) < 0x20 => {
                let _ = write!(out, "\\u{:04x}", u32::from(c));
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// Appends one primitive's values of an attribute, or gives the attribute up when the primitive
/// lacks it (or has the wrong count).
fn append<T>(acc: &mut Option<Vec<T>>, values: Option<Vec<T>>, n_new: usize) {
    match (acc.as_mut(), values) {
        (Some(acc), Some(v)) if v.len() == n_new => acc.extend(v),
        _ => *acc = None,
    }
}

/// Writes a GLB, optionally with `values` (one per vertex) baked into `COLOR_0` over the
/// default [`colormap::ColorRange`] (1st to 99th percentile).
///
/// # Errors
/// [`MeshError::InvalidArgument`] when `values` has the wrong length.
pub fn write_glb(mesh: &TriMesh, values: Option<&[f64]>) -> Result<Vec<u8>> {
    Ok(write_glb_range(mesh, values, colormap::ColorRange::default())?.0)
}

/// [`write_glb`] over a chosen colour range; also returns what was baked (range, clipped
/// counts) for the caller to report.
///
/// # Errors
/// As [`write_glb`], and [`colormap::bake_range`]'s for a bad range.
pub fn write_glb_range(
    mesh: &TriMesh,
    values: Option<&[f64]>,
    range: colormap::ColorRange,
) -> Result<(Vec<u8>, Option<colormap::Baked>)> {
    let n = mesh.n_vertices();
    let baked = match values {
        Some(v) if v.len() != n => {
            return Err(MeshError::LengthMismatch {
                what: "values (one per vertex)",
                expected: n,
                got: v.len(),
            });
        }
        Some(v) => Some(colormap::bake_range(v, range)?),
        None => None,
    };
    let colors = baked.as_ref().map(|b| b.colors.clone());
    let glb = write_colored(mesh, colors, true, None)?;
    Ok((glb, baked))
}

/// Writes a seamed mesh: its vertices split at the seams ([`SeamedMesh::split`]), because glTF
/// stores one UV and one normal per vertex. Without corner normals, the normals are the welded
/// mesh's (area-weighted), copied to every split vertex, so shading stays smooth across UV seams.
pub(crate) fn write_seamed(
    seamed: &SeamedMesh,
    glb: bool,
    texture: Option<&str>,
) -> Result<Vec<u8>> {
    let split = seamed.split()?;
    let mesh = if split.mesh.attributes().normals.is_some() {
        split.mesh
    } else {
        let welded =
            crate::geometry::vertex_normals(seamed.mesh(), crate::geometry::NormalWeighting::Area);
        let normals = split.original.iter().map(|&o| welded[o as usize]).collect();
        let attributes =
            VertexAttributes { normals: Some(normals), ..split.mesh.attributes().clone() };
        split.mesh.with_vertex_attributes(attributes)?
    };
    write(&mesh, glb, texture)
}

/// One vertex attribute of the written primitive: its glTF name, type, packed `f32` data.
struct Attribute {
    name: &'static str,
    kind: &'static str,
    data: Vec<f32>,
}

pub(crate) fn write(mesh: &TriMesh, glb: bool, texture: Option<&str>) -> Result<Vec<u8>> {
    write_colored(mesh, None, glb, texture)
}

/// Writes the mesh with `colors` (baked values) instead of its own colours when given.
fn write_colored(
    mesh: &TriMesh,
    colors: Option<Vec<[f32; 4]>>,
    glb: bool,
    texture: Option<&str>,
) -> Result<Vec<u8>> {
    let n = mesh.n_vertices();
    let a = mesh.attributes();
    let colors = colors.or_else(|| a.colors.clone());
    let normals = a.normals.clone().unwrap_or_else(|| {
        crate::geometry::vertex_normals(mesh, crate::geometry::NormalWeighting::Area)
    });
    let mut attributes = vec![
        Attribute {
            name: "POSITION",
            kind: "VEC3",
            data: mesh
                .positions()
                .iter()
                .flat_map(|p| [p.x as f32, p.y as f32, p.z as f32])
                .collect(),
        },
        Attribute {
            name: "NORMAL",
            kind: "VEC3",
            data: normals.iter().flat_map(|v| [v.x as f32, v.y as f32, v.z as f32]).collect(),
        },
    ];
    if let Some(uv) = &a.uvs {
        // glTF's UV origin is the top-left corner of the image, OBJ's (ours) the bottom-left.
        let data = uv.iter().flat_map(|t| [t[0] as f32, (1.0 - t[1]) as f32]).collect();
        attributes.push(Attribute { name: "TEXCOORD_0", kind: "VEC2", data });
    }
    if let Some(c) = &colors {
        attributes.push(Attribute {
            name: "COLOR_0",
            kind: "VEC4",
            data: c.iter().flatten().copied().collect(),
        });
    }
    let mut lo = [f32::INFINITY; 3];
    let mut hi = [f32::NEG_INFINITY; 3];
    for p in attributes[0].data.chunks_exact(3) {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    let float_bytes: usize = attributes.iter().map(|x| x.data.len() * 4).sum();
    let mut bin: Vec<u8> = Vec::with_capacity(float_bytes + mesh.n_faces() * 12);
    let mut views = String::new();
    let mut accessors = String::new();
    let mut names = String::new();
    for (k, attr) in attributes.iter().enumerate() {
        let offset = bin.len();
        for x in &attr.data {
            bin.extend_from_slice(&x.to_le_bytes());
        }
        let sep = if k == 0 { "" } else { "," };
        let _ = write!(
            views,
            r#"{sep}{{"buffer":0,"byteOffset":{offset},"byteLength":{},"target":34962}}"#,
            bin.len() - offset
        );
        let bounds = if k == 0 {
            let f = |x: f32| format!("{x:?}");
            format!(
                r#","min":[{},{},{}],"max":[{},{},{}]"#,
                f(lo[0]),
                f(lo[1]),
                f(lo[2]),
                f(hi[0]),
                f(hi[1]),
                f(hi[2])
            )
        } else {
            String::new()
        };
        let _ = write!(
            accessors,
            r#"{sep}{{"bufferView":{k},"componentType":5126,"count":{n},"type":"{}"{bounds}}}"#,
            attr.kind
        );
        let _ = write!(names, r#"{sep}"{}":{k}"#, attr.name);
    }
    let idx_off = bin.len();
    for f in mesh.faces() {
        for i in f {
            bin.extend_from_slice(&i.to_le_bytes());
        }
    }
    let total = bin.len();
    let idx = attributes.len();
    let _ = write!(
        views,
        r#",{{"buffer":0,"byteOffset":{idx_off},"byteLength":{},"target":34963}}"#,
        total - idx_off
    );
    let _ = write!(
        accessors,
        r#",{{"bufferView":{idx},"componentType":5125,"count":{},"type":"SCALAR"}}"#,
        mesh.n_faces() * 3
    );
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
    let material = match texture {
        Some(uri) => {
            let uri = json_string(uri);
            let _ = write!(
                j,
                r#""materials":[{{"pbrMetallicRoughness":{{"baseColorTexture":{{"index":0}},"metallicFactor":0.0}}}}],"textures":[{{"source":0}}],"images":[{{"uri":{uri}}}],"#
            );
            r#","material":0"#
        }
        None => "",
    };
    let _ = write!(
        j,
        r#""meshes":[{{"primitives":[{{"attributes":{{{names}}},"indices":{idx},"mode":4{material}}}]}}],"#
    );
    let _ = write!(j, r#""buffers":[{{"byteLength":{total}{uri}}}],"bufferViews":[{views}],"#);
    let _ = write!(j, r#""accessors":[{accessors}]}}"#);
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
