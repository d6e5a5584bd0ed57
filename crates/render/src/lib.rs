//! # meridian-render
//!
//! Pictures of meshes without a GPU, a window or a system library: a software rasteriser that
//! draws a [`TriMesh`](meridian_mesh_core::TriMesh) into a PNG on the CPU.
//!
//! - [`render`]: a mesh painted plainly, by per-vertex scalars through a colour map (with a
//!   colour bar and optional isolines), or by a UV checkerboard; flat or smooth shading
//!   (ambient + Lambert + a little Blinn-Phong specular, in linear light); optional wireframe
//!   and boundary edges; supersampling anti-aliasing. Parameters in [`RenderParams`].
//! - [`Camera`]: perspective, fitted in closed form to the bounding box from a chosen view
//!   direction.
//! - [`Image`]: PNG encoding and decoding, side-by-side grids, and the tolerant
//!   [`Image::difference`] the tests compare renders with.
//! - [`raster`]: fixed-point triangle coverage (exact, crack-free and overlap-free on shared
//!   edges).
//!
//! Colours come from the workspace's one colour code, `mesh_core::io::colormap` (viridis for
//! values of one sign, the diverging cool-to-warm map for signed ones, the range by default the
//! 1st to 99th percentile); NaN values are drawn in the map's NaN colour and counted in the
//! [`Summary`].
//!
//! ## Pipeline
//! Vertices are projected once; faces are binned into bands of 8 pixel rows; each band is one
//! rayon task that rasterises its faces into a band-sized z-buffer of face ids (samples at
//! `supersample²` per pixel), shades the visible samples (deferred: hidden ones cost nothing)
//! and averages them into its rows of the image. Bands draw faces in increasing order and own
//! disjoint rows, so the image is the same bytes for any number of threads. Memory beyond the
//! image is a few arrays per vertex and face plus one band buffer per thread; it is checked
//! with `mesh_core::memory` before anything is allocated.
//!
//! ## Why our own rasteriser
//! The crates considered (December 2026):
//! - `euc` 0.5, the one general-purpose CPU rendering pipeline (shaders written in Rust, depth
//!   buffer, `no_std`): the closest fit, but what a geometry renderer needs is everything
//!   around the triangle loop (the fitted camera, the shading, colour maps and bar, isolines
//!   and edge overlays measured in screen distance, supersampling, tiling over rayon with a
//!   face order that makes the result independent of the thread count); writing them through
//!   its generic pipeline traits would be as much code as the ~120-line rasteriser (`raster`) it
//!   would replace, in `f32`, with coverage rules we do not control.
//! - `wgpu` offscreen (as `brepkit-render` and the headless modes of mesh viewers use it):
//!   needs a GPU driver or a software Vulkan/GL (Mesa's lavapipe, llvmpipe), a system
//!   library, and gives driver-dependent pixels; the issue asks for neither.
//! - 2D rasterisers (`tiny-skia`, `dream-soft-render`): no depth buffer or 3D.
//! - Small single-author "software renderer" crates (e.g. `nexcore-softrender`,
//!   `termforge`'s raster module): young, sparsely documented, no anti-aliasing or scalar
//!   colouring to reuse.
//!
//! So the rasteriser is ours (about 1,500 lines with their docs, the font and the bar); PNG goes through the
//! `png` crate the workspace already uses.
//!
//! The first program to write with this crate is `examples/getting_started.rs`
//! (`cargo run -p meridian-render --example render_getting_started -- MESH OUT.png`).
//!
//! ```
//! use meridian_mesh_core::shapes;
//! use meridian_render::{Paint, RenderParams, render};
//! let sphere = shapes::icosphere(3)?;
//! // Colour by height: y of each vertex.
//! let height: Vec<f64> = sphere.positions().iter().map(|p| p.y).collect();
//! let params = RenderParams { width: 160, height: 120, ..Default::default() };
//! let r = render(&sphere, Paint::Scalar { values: &height, isolines: 5 }, &params)?;
//! assert_eq!((r.image.width(), r.image.height()), (160, 120));
//! // A sphere fills a good part of its frame; heights of both signs use the diverging map.
//! let covered = r.summary.covered_samples as f64 / r.summary.samples as f64;
//! assert!(covered > 0.3 && r.summary.color_bar);
//! assert_eq!(r.summary.colormap.map(|m| m.name()), Some("coolwarm"));
//! let png = r.image.to_png()?;
//! assert_eq!(&png[1..4], b"PNG");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod camera;
pub mod color;
pub mod error;
mod font;
pub mod image;
mod legend;
pub mod params;
pub mod raster;
mod render;
mod shade;

pub use camera::Camera;
pub use error::{RenderError, Result};
pub use image::{Difference, Image, MAX_SIZE};
pub use legend::draw_text;
pub use params::{Edges, Paint, RenderParams, Shading};
pub use render::{BACKGROUND, MAX_SUPERSAMPLE, Rendering, Summary, render};
pub use shade::CHECKER;
