//! What to draw and how: [`RenderParams`] and the surface's [`Paint`].

use meridian_mesh_core::geometry::BoundingBox;
use meridian_mesh_core::io::colormap::{ColorMap, ColorRange};
use meridian_mesh_core::nalgebra::Vector3;
use meridian_mesh_core::seamed::CornerAttribute;

/// Normals used for lighting.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Shading {
    /// One normal per face: facets visible, as the mesh is.
    Flat,
    /// Area-weighted vertex normals interpolated across faces (Phong shading).
    #[default]
    Smooth,
}

/// Mesh edges drawn over the surface.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Edges {
    /// None.
    #[default]
    None,
    /// Boundary edges (one face) and non-manifold ones (three or more), in red.
    Boundary,
    /// Every edge, thin and dark, with boundary and non-manifold edges as in [`Self::Boundary`].
    All,
}

/// The surface's colour.
#[derive(Clone, Copy, Debug, Default)]
pub enum Paint<'a> {
    /// One colour: blue-grey in front, warm on the back side of faces.
    #[default]
    Plain,
    /// Per-vertex values through a colour map (see [`RenderParams::range`] and
    /// [`RenderParams::colormap`]), interpolated across faces; `isolines` evenly spaced level
    /// lines inside the range (0 for none). Non-finite values are drawn in the map's NaN
    /// colour around their vertices and counted.
    Scalar {
        /// One value per vertex.
        values: &'a [f64],
        /// Number of isolines.
        isolines: u32,
    },
    /// A checkerboard of `checks × checks` squares over the unit UV square (squares stay square
    /// where a parameterisation preserves angles and equal where it preserves area).
    Checker {
        /// UVs per face corner (per-vertex ones through `CornerAttribute::per_vertex`).
        uv: &'a CornerAttribute<[f64; 2]>,
        /// Squares per unit of `u` and `v`.
        checks: u32,
    },
}

/// How to render (see the crate docs for the pipeline).
#[derive(Clone, Debug, PartialEq)]
pub struct RenderParams {
    /// Image width in pixels (`1..=16384`).
    pub width: u32,
    /// Image height in pixels (`1..=16384`).
    pub height: u32,
    /// Samples per pixel along each axis (`1..=4`): 2 gives 4 samples per pixel.
    pub supersample: u32,
    /// Direction from the mesh towards the eye.
    pub view: Vector3<f64>,
    /// Vertical field of view in degrees.
    pub fov_y_degrees: f64,
    /// Normals for lighting.
    pub shading: Shading,
    /// Edges to draw.
    pub edges: Edges,
    /// Which values map to the ends of the colour map ([`Paint::Scalar`]).
    pub range: ColorRange,
    /// The colour map; `None` picks [`ColorMap::auto`] from the range (diverging for values
    /// of both signs).
    pub colormap: Option<ColorMap>,
    /// Draw a colour bar on the right ([`Paint::Scalar`]; skipped when the image is too narrow
    /// for it to leave half the width to the mesh).
    pub color_bar: bool,
    /// Fit the camera to this box (joined with the mesh's own box) instead of the mesh's
    /// vertices: give the box of all the meshes of a grid so that they share one scale and
    /// position (noisy and faired, poses, steps of a morph).
    pub frame: Option<BoundingBox>,
}

impl Default for RenderParams {
    /// 800×600, 2× supersampling, seen from the front right and a little above (`+z` towards
    /// the viewer, `+y` up), 30° field of view, smooth shading, colour bar on.
    fn default() -> Self {
        Self {
            width: 800,
            height: 600,
            supersample: 2,
            view: Vector3::new(0.5, 0.4, 1.0),
            fov_y_degrees: 30.0,
            shading: Shading::Smooth,
            edges: Edges::None,
            range: ColorRange::default(),
            colormap: None,
            color_bar: true,
            frame: None,
        }
    }
}
