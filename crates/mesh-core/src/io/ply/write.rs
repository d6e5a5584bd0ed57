//! The PLY writer.

use std::fmt::Write as _;

use nalgebra::{Point3, Vector3};

use crate::error::{MeshError, Result};
use crate::mesh::TriMesh;
use crate::point_cloud::PointCloud;

/// Options for [`crate::io::ply::write_ply`].
#[derive(Clone, Debug, Default)]
pub struct PlyWriteOptions {
    /// Write `ascii` instead of `binary_little_endian`.
    pub ascii: bool,
    /// Extra per-vertex `double` properties: (name, one value per vertex).
    pub extra: Vec<(String, Vec<f64>)>,
    /// An image to name as the texture, in a `comment TextureFile NAME` header line (MeshLab's
    /// convention; PLY has no standard field for it).
    pub texture_file: Option<String>,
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

/// Writes a point cloud as PLY: a `vertex` element alone (no `face` element), with `nx ny nz`
/// when the cloud has normals and `red green blue alpha` (`uchar`) when it has colours, plus the
/// extra per-point `double` properties of `options`.
///
/// ```
/// use meridian_mesh_core::io::ply::{PlyWriteOptions, write_ply_cloud};
/// use meridian_mesh_core::{PointCloud, nalgebra::Point3};
/// let cloud = PointCloud::new(vec![Point3::new(1.0, 2.0, 3.0)])?;
/// let bytes = write_ply_cloud(&cloud, &PlyWriteOptions { ascii: true, ..Default::default() })?;
/// assert!(String::from_utf8_lossy(&bytes).ends_with("end_header\n1 2 3\n"));
/// # Ok::<(), meridian_mesh_core::MeshError>(())
/// ```
///
/// # Errors
/// As [`write_ply`].
pub fn write_ply_cloud(cloud: &PointCloud, options: &PlyWriteOptions) -> Result<Vec<u8>> {
    let mut out = Vec::new();
    let vertices = Vertices {
        positions: cloud.positions(),
        normals: cloud.normals(),
        uvs: None,
        colors: cloud.colors(),
    };
    write_elements(&mut out, &vertices, None, options)?;
    Ok(out)
}

pub(crate) fn write(out: &mut Vec<u8>, mesh: &TriMesh, opt: &PlyWriteOptions) -> Result<()> {
    let a = mesh.attributes();
    let vertices = Vertices {
        positions: mesh.positions(),
        normals: a.normals.as_deref(),
        uvs: a.uvs.as_deref(),
        colors: a.colors.as_deref(),
    };
    write_elements(out, &vertices, Some(mesh.faces()), opt)
}

/// The per-vertex arrays a PLY file stores.
struct Vertices<'a> {
    positions: &'a [Point3<f64>],
    normals: Option<&'a [Vector3<f64>]>,
    uvs: Option<&'a [[f64; 2]]>,
    colors: Option<&'a [[f32; 4]]>,
}

/// Writes the vertex element and, when `faces` is given, the face element.
fn write_elements(
    out: &mut Vec<u8>,
    v: &Vertices<'_>,
    faces: Option<&[[u32; 3]]>,
    opt: &PlyWriteOptions,
) -> Result<()> {
    let n = v.positions.len();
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
    let mut h = String::from("ply\n");
    h.push_str(if opt.ascii { "format ascii 1.0\n" } else { "format binary_little_endian 1.0\n" });
    h.push_str("comment written by meridian\n");
    if let Some(t) = &opt.texture_file {
        if t.is_empty() || t.contains(['\n', '\r']) {
            return Err(MeshError::InvalidArgument(format!("bad PLY texture file name `{t}`")));
        }
        let _ = writeln!(h, "comment TextureFile {t}");
    }
    let _ = writeln!(h, "element vertex {n}");
    h.push_str("property double x\nproperty double y\nproperty double z\n");
    if v.normals.is_some() {
        h.push_str("property double nx\nproperty double ny\nproperty double nz\n");
    }
    if v.uvs.is_some() {
        h.push_str("property double u\nproperty double v\n");
    }
    if v.colors.is_some() {
        h.push_str(
            "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty uchar alpha\n",
        );
    }
    for (name, _) in &opt.extra {
        let _ = writeln!(h, "property double {name}");
    }
    if let Some(f) = faces {
        let _ = writeln!(h, "element face {}", f.len());
        h.push_str("property list uchar uint vertex_indices\n");
    }
    h.push_str("end_header\n");
    out.extend_from_slice(h.as_bytes());
    let faces = faces.unwrap_or_default();

    let to_u8 = |c: f32| (c.clamp(0.0, 1.0) * 255.0).round() as u8;
    if opt.ascii {
        let mut s = String::with_capacity(n * 48);
        for i in 0..n {
            let p = v.positions[i];
            let _ = write!(s, "{} {} {}", p.x, p.y, p.z);
            if let Some(nr) = v.normals {
                let _ = write!(s, " {} {} {}", nr[i].x, nr[i].y, nr[i].z);
            }
            if let Some(t) = v.uvs {
                let _ = write!(s, " {} {}", t[i][0], t[i][1]);
            }
            if let Some(c) = v.colors {
                let c = c[i].map(to_u8);
                let _ = write!(s, " {} {} {} {}", c[0], c[1], c[2], c[3]);
            }
            for (_, v) in &opt.extra {
                let _ = write!(s, " {}", v[i]);
            }
            s.push('\n');
        }
        for f in faces {
            let _ = writeln!(s, "3 {} {} {}", f[0], f[1], f[2]);
        }
        out.extend_from_slice(s.as_bytes());
        return Ok(());
    }
    out.reserve(n * 24 + faces.len() * 13);
    for i in 0..n {
        let p = v.positions[i];
        for c in [p.x, p.y, p.z] {
            out.extend_from_slice(&c.to_le_bytes());
        }
        if let Some(nr) = v.normals {
            for c in [nr[i].x, nr[i].y, nr[i].z] {
                out.extend_from_slice(&c.to_le_bytes());
            }
        }
        if let Some(t) = v.uvs {
            for c in t[i] {
                out.extend_from_slice(&c.to_le_bytes());
            }
        }
        if let Some(c) = v.colors {
            out.extend_from_slice(&c[i].map(to_u8));
        }
        for (_, v) in &opt.extra {
            out.extend_from_slice(&v[i].to_le_bytes());
        }
    }
    for f in faces {
        out.push(3);
        for &k in f {
            out.extend_from_slice(&k.to_le_bytes());
        }
    }
    Ok(())
}
