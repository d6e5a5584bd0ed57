//! The PLY writer.

use std::fmt::Write as _;

use crate::error::{MeshError, Result};
use crate::mesh::TriMesh;

/// Options for [`crate::io::ply::write_ply`].
#[derive(Clone, Debug, Default)]
pub struct PlyWriteOptions {
    /// Write `ascii` instead of `binary_little_endian`.
    pub ascii: bool,
    /// Extra per-vertex `double` properties: (name, one value per vertex).
    pub extra: Vec<(String, Vec<f64>)>,
}

/// Writes a mesh as PLY with optional extra per-vertex properties.
///
/// Positions, normals and UVs are written as `double` (exact round trip), colours as `uchar`
/// (rounded to 1/255), faces as `list uchar uint vertex_indices`.
///
/// # Errors
/// [`MeshError::InvalidArgument`] when an extra property has the wrong length or a bad name.
pub fn write_ply(mesh: &TriMesh, options: &PlyWriteOptions) -> Result<Vec<u8>> {
    let mut out = Vec::new();
    write(&mut out, mesh, options)?;
    Ok(out)
}

pub(crate) fn write(out: &mut Vec<u8>, mesh: &TriMesh, opt: &PlyWriteOptions) -> Result<()> {
    let n = mesh.n_vertices();
    for (name, v) in &opt.extra {
        if v.len() != n {
            return Err(MeshError::InvalidArgument(format!(
                "property `{name}` has {} values for {n} vertices",
                v.len()
            )));
        }
        if name.is_empty() || name.bytes().any(|b| b.is_ascii_whitespace()) {
            return Err(MeshError::InvalidArgument(format!("bad PLY property name `{name}`")));
        }
    }
    let a = mesh.attributes();
    let mut h = String::from("ply\n");
    h.push_str(if opt.ascii { "format ascii 1.0\n" } else { "format binary_little_endian 1.0\n" });
    h.push_str("comment written by meridian\n");
    let _ = writeln!(h, "element vertex {n}");
    h.push_str("property double x\nproperty double y\nproperty double z\n");
    if a.normals.is_some() {
        h.push_str("property double nx\nproperty double ny\nproperty double nz\n");
    }
    if a.uvs.is_some() {
        h.push_str("property double u\nproperty double v\n");
    }
    if a.colors.is_some() {
        h.push_str(
            "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty uchar alpha\n",
        );
    }
    for (name, _) in &opt.extra {
        let _ = writeln!(h, "property double {name}");
    }
    let _ = writeln!(h, "element face {}", mesh.n_faces());
    h.push_str("property list uchar uint vertex_indices\nend_header\n");
    out.extend_from_slice(h.as_bytes());

    let to_u8 = |c: f32| (c.clamp(0.0, 1.0) * 255.0).round() as u8;
    if opt.ascii {
        let mut s = String::with_capacity(n * 48);
        for i in 0..n {
            let p = mesh.positions()[i];
            let _ = write!(s, "{} {} {}", p.x, p.y, p.z);
            if let Some(nr) = &a.normals {
                let _ = write!(s, " {} {} {}", nr[i].x, nr[i].y, nr[i].z);
            }
            if let Some(t) = &a.uvs {
                let _ = write!(s, " {} {}", t[i][0], t[i][1]);
            }
            if let Some(c) = &a.colors {
                let c = c[i].map(to_u8);
                let _ = write!(s, " {} {} {} {}", c[0], c[1], c[2], c[3]);
            }
            for (_, v) in &opt.extra {
                let _ = write!(s, " {}", v[i]);
            }
            s.push('\n');
        }
        for f in mesh.faces() {
            let _ = writeln!(s, "3 {} {} {}", f[0], f[1], f[2]);
        }
        out.extend_from_slice(s.as_bytes());
        return Ok(());
    }
    out.reserve(n * 24 + mesh.n_faces() * 13);
    for i in 0..n {
        let p = mesh.positions()[i];
        for c in [p.x, p.y, p.z] {
            out.extend_from_slice(&c.to_le_bytes());
        }
        if let Some(nr) = &a.normals {
            for c in [nr[i].x, nr[i].y, nr[i].z] {
                out.extend_from_slice(&c.to_le_bytes());
            }
        }
        if let Some(t) = &a.uvs {
            for c in t[i] {
                out.extend_from_slice(&c.to_le_bytes());
            }
        }
        if let Some(c) = &a.colors {
            out.extend_from_slice(&c[i].map(to_u8));
        }
        for (_, v) in &opt.extra {
            out.extend_from_slice(&v[i].to_le_bytes());
        }
    }
    for f in mesh.faces() {
        out.push(3);
        for &k in f {
            out.extend_from_slice(&k.to_le_bytes());
        }
    }
    Ok(())
}
