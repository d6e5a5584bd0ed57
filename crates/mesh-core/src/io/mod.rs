//! Reading and writing meshes, point sets and per-element values.
//!
//! [`read`] and [`write()`] choose the format from the file extension ([`Format::from_path`]);
//! variants inside a format (PLY ascii/binary, STL ascii/binary) are told apart by content.
//! Every reader returns a typed error for malformed input ([`MeshError::Parse`] names the file
//! and the line, byte or element), never panics and never returns a silently wrong mesh. Text
//! readers skip a UTF-8 byte-order mark. Point clouds are read and written by [`points`], through
//! the same OBJ and PLY readers.
//!
//! ```
//! use meridian_mesh_core::{io, shapes};
//! let sphere = shapes::icosphere(1)?;
//! let bytes = io::write_bytes(&sphere, io::Format::Ply)?;
//! let back = io::read_bytes(&bytes, io::Format::Ply, "sphere.ply")?;
//! assert_eq!(back.positions(), sphere.positions());
//! assert_eq!(back.faces(), sphere.faces());
//! # Ok::<(), meridian_mesh_core::MeshError>(())
//! ```

mod base64;
pub mod colormap;
mod gltf_io;
pub mod npy;
mod obj;
mod off;
pub mod ply;
pub mod points;
mod source;
mod stl;
pub mod table;
pub mod values;

use std::fs::File;
use std::path::{Path, PathBuf};

use nalgebra::{Point3, Vector3};

use crate::error::{MeshError, Result};
use crate::mesh::{TriMesh, VertexAttributes};
use crate::seamed::{CornerAttribute, SeamedMesh};

pub use gltf_io::{write_glb, write_glb_range};
pub use ply::PlyWriteOptions;

/// A mesh file format.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Format {
    /// Wavefront OBJ (`.obj`).
    Obj,
    /// Stanford PLY (`.ply`), ascii or binary.
    Ply,
    /// Geomview OFF (`.off`) and its COFF/NOFF/STOFF variants.
    Off,
    /// STL (`.stl`), ascii or binary.
    Stl,
    /// glTF 2.0 JSON (`.gltf`); buffers embedded as data URIs or in files next to it.
    Gltf,
    /// Binary glTF 2.0 (`.glb`).
    Glb,
}

impl Format {
    /// Every format, in a fixed order.
    pub const ALL: [Format; 6] =
        [Format::Obj, Format::Ply, Format::Off, Format::Stl, Format::Gltf, Format::Glb];

    /// The format named by a file's extension (case-insensitive).
    ///
    /// # Errors
    /// [`MeshError::UnsupportedFormat`] for any other extension.
    pub fn from_path(path: impl AsRef<Path>) -> Result<Format> {
        let path = path.as_ref();
        let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("obj") => Ok(Format::Obj),
            Some("ply") => Ok(Format::Ply),
            Some("off") => Ok(Format::Off),
            Some("stl") => Ok(Format::Stl),
            Some("gltf") => Ok(Format::Gltf),
            Some("glb") => Ok(Format::Glb),
            _ => Err(MeshError::UnsupportedFormat {
                path: path.to_path_buf(),
                message: "expected one of .obj .ply .off .stl .gltf .glb".into(),
            }),
        }
    }

    /// The usual file extension, without the dot.
    pub fn extension(self) -> &'static str {
        match self {
            Format::Obj => "obj",
            Format::Ply => "ply",
            Format::Off => "off",
            Format::Stl => "stl",
            Format::Gltf => "gltf",
            Format::Glb => "glb",
        }
    }
}

/// Reads a mesh, choosing the format from the extension.
///
/// # Errors
/// [`MeshError::Io`] when the file cannot be opened or read, [`MeshError::UnsupportedFormat`] for
/// an unknown extension, [`MeshError::Parse`] for malformed content.
pub fn read(path: impl AsRef<Path>) -> Result<TriMesh> {
    let path = path.as_ref();
    let format = Format::from_path(path)?;
    let io_err = |source| MeshError::Io { path: path.to_path_buf(), source };
    match format {
        // Streamed: peak memory is the final arrays plus a small buffer.
        Format::Obj | Format::Ply | Format::Off => {
            let file = File::open(path).map_err(io_err)?;
            read_raw_from(file, format, path)?.build(path)
        }
        _ => {
            let bytes = std::fs::read(path).map_err(io_err)?;
            read_bytes(&bytes, format, path)
        }
    }
}

/// Reads a mesh from bytes in memory; `name` stands for the file in error messages (and, for
/// `.gltf`, is the base for relative buffer paths).
///
/// # Errors
/// As [`read`].
pub fn read_bytes(bytes: &[u8], format: Format, name: impl AsRef<Path>) -> Result<TriMesh> {
    let name = name.as_ref();
    read_raw_from(bytes, format, name)?.build(name)
}

pub(crate) fn read_raw_from<R: std::io::Read>(
    reader: R,
    format: Format,
    name: &Path,
) -> Result<RawMesh> {
    match format {
        Format::Obj => obj::read(reader, name),
        Format::Ply => ply::read(reader, name),
        Format::Off => off::read(reader, name),
        Format::Stl => stl::read(&read_all(reader, name)?, name),
        Format::Gltf | Format::Glb => gltf_io::read(&read_all(reader, name)?, name),
    }
}

fn read_all<R: std::io::Read>(mut reader: R, name: &Path) -> Result<Vec<u8>> {
    let mut v = Vec::new();
    reader
        .read_to_end(&mut v)
        .map_err(|source| MeshError::Io { path: name.to_path_buf(), source })?;
    Ok(v)
}

/// Reads the vertices (and whatever faces there are) of a file without requiring faces; used by
/// [`points`] (streamed for OBJ, PLY and OFF).
pub(crate) fn read_raw(path: &Path, format: Format) -> Result<RawMesh> {
    let file =
        File::open(path).map_err(|source| MeshError::Io { path: path.to_path_buf(), source })?;
    read_raw_from(file, format, path)
}

/// Writes a mesh, choosing the format from the extension (PLY is written binary little-endian).
///
/// # Errors
/// [`MeshError::Io`], [`MeshError::UnsupportedFormat`].
pub fn write(path: impl AsRef<Path>, mesh: &TriMesh) -> Result<()> {
    let path = path.as_ref();
    let format = Format::from_path(path)?;
    let bytes = write_bytes(mesh, format)?;
    std::fs::write(path, bytes).map_err(|source| MeshError::Io { path: path.to_path_buf(), source })
}

/// Encodes a mesh in memory. glTF is written with its buffer embedded as a base64 data URI.
///
/// # Errors
/// [`MeshError::InvalidArgument`] when the mesh cannot be stored in the format.
pub fn write_bytes(mesh: &TriMesh, format: Format) -> Result<Vec<u8>> {
    let mut out = Vec::new();
    match format {
        Format::Obj => obj::write(&mut out, mesh),
        Format::Ply => ply::write(&mut out, mesh, &PlyWriteOptions::default())?,
        Format::Off => off::write(&mut out, mesh),
        Format::Stl => stl::write(&mut out, mesh),
        Format::Gltf => return gltf_io::write(mesh, false, None),
        Format::Glb => return gltf_io::write(mesh, true, None),
    }
    Ok(out)
}

/// Reads a mesh with its per-corner UVs and normals ([`SeamedMesh`]) and the warnings of what
/// the file held that could not be kept (e.g. `vt` on some face corners only).
///
/// OBJ keeps its corner tables as they are; the other formats store one value per vertex, which
/// becomes a seamless corner attribute (a glTF split at its seams reads as a mesh cut there).
///
/// # Errors
/// As [`read`].
pub fn read_seamed(path: impl AsRef<Path>) -> Result<(SeamedMesh, Vec<String>)> {
    let path = path.as_ref();
    let format = Format::from_path(path)?;
    let io_err = |source| MeshError::Io { path: path.to_path_buf(), source };
    match format {
        Format::Obj | Format::Ply | Format::Off => {
            let file = File::open(path).map_err(io_err)?;
            read_raw_from(file, format, path)?.build_seamed(path)
        }
        _ => {
            let bytes = std::fs::read(path).map_err(io_err)?;
            read_seamed_bytes(&bytes, format, path)
        }
    }
}

/// [`read_seamed`] from bytes in memory; `name` stands for the file in error messages.
///
/// # Errors
/// As [`read`].
pub fn read_seamed_bytes(
    bytes: &[u8],
    format: Format,
    name: impl AsRef<Path>,
) -> Result<(SeamedMesh, Vec<String>)> {
    let name = name.as_ref();
    read_raw_from(bytes, format, name)?.build_seamed(name)
}

/// Options of [`write_seamed_with`].
#[derive(Clone, Debug, Default)]
pub struct MeshWriteOptions {
    /// An image file name (relative to the mesh file) to reference as the base colour texture:
    /// OBJ gets a material library `<stem>.mtl` next to it (`map_Kd`), glTF/GLB a material whose
    /// base colour texture is the image (by URI), PLY a `comment TextureFile` line (MeshLab's
    /// convention); OFF and STL cannot reference one (a warning).
    pub texture: Option<String>,
}

/// Writes a seamed mesh, choosing the format from the extension, and returns a warning for each
/// attribute the format cannot store (so a caller can tell the user; nothing is dropped silently).
///
/// OBJ writes the corner tables as they are; PLY and glTF/GLB split the vertices at the seams
/// ([`SeamedMesh::split`]); OFF keeps colours only and STL positions only.
///
/// # Errors
/// As [`write()`].
pub fn write_seamed(path: impl AsRef<Path>, seamed: &SeamedMesh) -> Result<Vec<String>> {
    write_seamed_with(path, seamed, &MeshWriteOptions::default())
}

/// [`write_seamed`] with options (a texture to reference).
///
/// # Errors
/// As [`write()`].
pub fn write_seamed_with(
    path: impl AsRef<Path>,
    seamed: &SeamedMesh,
    options: &MeshWriteOptions,
) -> Result<Vec<String>> {
    let path = path.as_ref();
    let format = Format::from_path(path)?;
    let io_err = |p: &Path| {
        let p = p.to_path_buf();
        move |source| MeshError::Io { path: p, source }
    };
    let mtl = match (&options.texture, format) {
        (Some(image), Format::Obj) => {
            let mtl = path.with_extension("mtl");
            let text = format!(
                "# written by meridian\nnewmtl {}\nKa 1 1 1\nKd 1 1 1\nmap_Kd {image}\n",
                obj::MATERIAL
            );
            std::fs::write(&mtl, text).map_err(io_err(&mtl))?;
            mtl.file_name().map(|n| n.to_string_lossy().into_owned())
        }
        _ => None,
    };
    let (bytes, warnings) = encode_seamed(seamed, format, options, mtl.as_deref())?;
    std::fs::write(path, bytes).map_err(io_err(path))?;
    Ok(warnings)
}

/// [`write_seamed`] in memory: the encoded file and the warnings.
///
/// # Errors
/// [`MeshError::TooManyVertices`] when splitting the seams overflows `u32` indices.
pub fn write_seamed_bytes(seamed: &SeamedMesh, format: Format) -> Result<(Vec<u8>, Vec<String>)> {
    encode_seamed(seamed, format, &MeshWriteOptions::default(), None)
}

fn encode_seamed(
    seamed: &SeamedMesh,
    format: Format,
    options: &MeshWriteOptions,
    mtllib: Option<&str>,
) -> Result<(Vec<u8>, Vec<String>)> {
    let mut warnings = Vec::new();
    let a = seamed.mesh().attributes();
    let mut lost = |what: &str, present: bool| {
        if present {
            warnings.push(format!("{} files cannot store {what}: not written", format.extension()));
        }
    };
    let (uvs, normals, colors) =
        (seamed.uvs().is_some(), seamed.normals().is_some(), a.colors.is_some());
    let texture = options.texture.as_deref();
    let mut out = Vec::new();
    match format {
        Format::Obj => obj::write_seamed(&mut out, seamed, mtllib),
        Format::Ply => {
            let opt =
                PlyWriteOptions { texture_file: texture.map(str::to_owned), ..Default::default() };
            ply::write(&mut out, &seamed.split()?.mesh, &opt)?;
        }
        Format::Off => {
            lost("texture coordinates", uvs);
            lost("normals", normals);
            lost("a texture reference", texture.is_some());
            off::write(&mut out, seamed.mesh());
        }
        Format::Stl => {
            lost("texture coordinates", uvs);
            lost("vertex normals", normals);
            lost("colours", colors);
            lost("a texture reference", texture.is_some());
            stl::write(&mut out, seamed.mesh());
        }
        Format::Gltf => out = gltf_io::write_seamed(seamed, false, texture)?,
        Format::Glb => out = gltf_io::write_seamed(seamed, true, texture)?,
    }
    Ok((out, warnings))
}

/// A mesh as a reader produced it, before validation.
#[derive(Debug, Default)]
pub(crate) struct RawMesh {
    pub(crate) positions: Vec<Point3<f64>>,
    pub(crate) faces: Vec<[u32; 3]>,
    pub(crate) normals: Option<Vec<Vector3<f64>>>,
    pub(crate) uvs: Option<Vec<[f64; 2]>>,
    pub(crate) colors: Option<Vec<[f32; 4]>>,
    /// Per-corner UVs and normals (OBJ), which win over the per-vertex ones when building.
    pub(crate) corner_uvs: Option<CornerAttribute<[f64; 2]>>,
    pub(crate) corner_normals: Option<CornerAttribute<Vector3<f64>>>,
    /// What the reader could not keep, for the user.
    pub(crate) warnings: Vec<String>,
}

impl RawMesh {
    /// Validates and builds the mesh; invariant violations become [`MeshError::Parse`] errors that
    /// name the file and the element.
    pub(crate) fn build(self, path: &Path) -> Result<TriMesh> {
        Ok(self.build_parts(path)?.0)
    }

    /// As [`RawMesh::build`], keeping the per-corner attributes and the reader's warnings.
    pub(crate) fn build_seamed(self, path: &Path) -> Result<(SeamedMesh, Vec<String>)> {
        let (mesh, corner_uvs, corner_normals, warnings) = self.build_parts(path)?;
        let a = mesh.attributes();
        let uvs = corner_uvs
            .or_else(|| a.uvs.as_deref().map(|v| CornerAttribute::per_vertex(v, mesh.faces())));
        let normals = corner_normals
            .or_else(|| a.normals.as_deref().map(|v| CornerAttribute::per_vertex(v, mesh.faces())));
        Ok((SeamedMesh::new(mesh, uvs, normals)?, warnings))
    }

    /// The validated mesh, the corner attributes and the warnings.
    #[allow(clippy::type_complexity)]
    fn build_parts(
        mut self,
        path: &Path,
    ) -> Result<(
        TriMesh,
        Option<CornerAttribute<[f64; 2]>>,
        Option<CornerAttribute<Vector3<f64>>>,
        Vec<String>,
    )> {
        if self.positions.is_empty() {
            return Err(parse_err(path, "file", "no vertices"));
        }
        if self.faces.is_empty() {
            return Err(parse_err(path, "file", "no faces"));
        }
        self.positions.shrink_to_fit();
        self.faces.shrink_to_fit();
        let attrs = VertexAttributes { normals: self.normals, uvs: self.uvs, colors: self.colors };
        let (corner_uvs, corner_normals, warnings) =
            (self.corner_uvs, self.corner_normals, self.warnings);
        let mesh =
            TriMesh::with_attributes(self.positions, self.faces, attrs).map_err(|e| match e {
                MeshError::NonFinitePosition { vertex } => {
                    parse_err(path, format!("vertex {vertex}"), "non-finite coordinate")
                }
                MeshError::IndexOutOfRange { face, index, n_vertices } => parse_err(
                    path,
                    format!("face {face}"),
                    format!("vertex index {index} out of range ({n_vertices} vertices)"),
                ),
                MeshError::RepeatedIndex { face, vertex } => parse_err(
                    path,
                    format!("face {face}"),
                    format!("degenerate triangle: vertex {vertex} used twice"),
                ),
                MeshError::LengthMismatch { what, expected, got } => parse_err(
                    path,
                    "file",
                    format!("{got} values of `{what}` for {expected} vertices"),
                ),
                e @ (MeshError::OutOfRange { .. } | MeshError::TooSmall { .. }) => {
                    parse_err(path, "file", e.to_string())
                }
                other => other,
            })?;
        Ok((mesh, corner_uvs, corner_normals, warnings))
    }

    /// Checks that positions are finite (readers that do not build a mesh, e.g. point sets).
    pub(crate) fn check_finite(&self, path: &Path) -> Result<()> {
        match self.positions.iter().position(|p| !p.coords.iter().all(|c| c.is_finite())) {
            Some(v) => Err(parse_err(path, format!("vertex {v}"), "non-finite coordinate")),
            None => Ok(()),
        }
    }
}

/// A [`MeshError::Parse`]. The message may echo tokens of the file: its control characters are
/// escaped ([`escape`]) so that the one error line stays one line and cannot drive the terminal.
pub(crate) fn parse_err(
    path: &Path,
    location: impl Into<String>,
    message: impl Into<String>,
) -> MeshError {
    MeshError::Parse {
        path: PathBuf::from(path),
        location: location.into(),
        message: escape(&message.into()),
    }
}

/// `text` with every control character (newlines, escape, NUL, DEL, C1 controls) written as a
/// `\u{..}` escape, for echoing untrusted text (file tokens, option values) in a message.
pub fn escape(text: &str) -> String {
    if !text.chars().any(char::is_control) {
        return text.to_owned();
    }
    text.chars()
        .map(|c| if c.is_control() { c.escape_unicode().to_string() } else { c.to_string() })
        .collect()
}

#[cfg(test)]
mod tests;
#[cfg(test)]
mod tests_points;
#[cfg(test)]
mod tests_seams;
