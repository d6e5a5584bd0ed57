//! The render: checks, camera, projection, binning of faces into bands of rows, then per band
//! (one rayon task each) a z-buffer pass over its faces and a shading pass over its samples,
//! averaged into pixels; last the colour bar. Shading is multisampled: the samples a face
//! covers in a pixel share one lit colour (at their centroid), while lines (isolines, edges)
//! and the checkerboard's square edges are evaluated per sample, so edges and lines are anti-aliased at the cost of one lighting per
//! face and pixel.
//!
//! Bands own disjoint rows of the image and draw their faces in increasing face order, so the
//! picture is the same bytes for any thread count. The z-buffer keeps, per sample, the nearest
//! face (largest inverse depth, interpolated linearly in screen space, which is exact under
//! perspective); a tie keeps the earlier face. Shading runs once per visible sample ("deferred"),
//! never for hidden ones.
//!
//! Back faces are culled when they cannot be seen: on a closed, manifold, consistently oriented
//! mesh of one component, viewed from outside (the fitted eye is beyond every vertex along the
//! view axis, so outside the surface), the nearest face along every ray faces the eye. A face's
//! side is its winding on screen, so culling costs nothing per face; it halves the rasterisation
//! of closed meshes. The topology it reads is computed once per mesh and cached.

use meridian_mesh_core::TriMesh;
use meridian_mesh_core::geometry::{NormalWeighting, bounding_box, signed_volume, vertex_normals};
use meridian_mesh_core::io::colormap::{ColorMap, count_outside, value_range};
use meridian_mesh_core::memory::MemoryNeed;
use meridian_mesh_core::nalgebra::Vector3;
use rayon::prelude::*;

use crate::camera::Camera;
use crate::color::to_srgb8;
use crate::error::{RenderError, Result};
use crate::image::{Image, check_size};
use crate::legend::{self, Legend};
use crate::params::{Edges, Paint, RenderParams, Shading};
use crate::raster::{Triangle, to_fixed};
use crate::shade::{FaceSetup, Projected, Shader, Surface};

/// Pixel rows per band (one rayon task): small enough to balance two cores and keep a band's
/// buffers in cache, large enough that few faces straddle two bands.
const BAND_ROWS: u32 = 8;

/// Largest supersampling factor.
pub const MAX_SUPERSAMPLE: u32 = 4;

/// Background colour (white).
pub const BACKGROUND: [u8; 3] = [255, 255, 255];

/// Face setups kept per band while shading (a few faces meet in a pixel).
const SETUPS: usize = 4;

/// No face at this sample.
const NONE: u32 = u32::MAX;

/// A picture and what it shows.
#[derive(Clone, Debug, PartialEq)]
pub struct Rendering {
    /// The image.
    pub image: Image,
    /// What the colours mean and how much was drawn.
    pub summary: Summary,
}

/// What a render shows ([`Rendering::summary`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Summary {
    /// The colour map of a scalar render.
    pub colormap: Option<ColorMap>,
    /// The values at the two ends of the map (`None` without scalars or finite values).
    pub range: Option<(f64, f64)>,
    /// Finite values below the range (drawn in the low end colour).
    pub below: usize,
    /// Finite values above the range.
    pub above: usize,
    /// Vertices whose value is NaN or infinite (drawn in the map's NaN colour).
    pub nan_vertices: usize,
    /// Samples of the mesh's viewport covered by a face.
    pub covered_samples: u64,
    /// Samples of the mesh's viewport.
    pub samples: u64,
    /// Whether the colour bar was drawn.
    pub color_bar: bool,
}

/// Renders `mesh` painted by `paint` (see the crate docs).
///
/// # Errors
/// [`RenderError::InvalidSize`] for a side of 0 or beyond 16384 pixels;
/// [`RenderError::InvalidParameter`] for a supersampling factor outside `1..=4`, a zero or
/// non-finite view direction, a bad field of view or checker count; [`RenderError::Length`] /
/// [`RenderError::UvFaces`] for scalars or UVs that do not match the mesh;
/// [`RenderError::Degenerate`] when no face has an area; [`RenderError::Mesh`] for a bad colour
/// range or a render that would not fit in memory.
pub fn render(mesh: &TriMesh, paint: Paint<'_>, params: &RenderParams) -> Result<Rendering> {
    let (width, height) = (params.width, params.height);
    check_size(width, height)?;
    let ss = params.supersample;
    if !(1..=MAX_SUPERSAMPLE).contains(&ss) {
        return Err(RenderError::InvalidParameter {
            name: "supersample",
            reason: format!("{ss}: give 1 to {MAX_SUPERSAMPLE} samples per pixel side"),
        });
    }
    check_paint(mesh, &paint)?;
    let faces = mesh.faces();
    let positions = mesh.positions();
    let has_area = faces.par_iter().enumerate().any(|(f, _)| {
        let [a, b, c] = mesh.triangle(f);
        (b - a).cross(&(c - a)).norm_squared() > 0.0
    });
    if !has_area {
        return Err(RenderError::Degenerate { faces: faces.len() });
    }

    let mut summary = Summary {
        colormap: None,
        range: None,
        below: 0,
        above: 0,
        nan_vertices: 0,
        covered_samples: 0,
        samples: 0,
        color_bar: false,
    };
    let surface = match paint {
        Paint::Plain => Surface::Plain,
        Paint::Checker { uv, checks } => Surface::Checker { uv, checks },
        Paint::Scalar { values, isolines } => {
            summary.nan_vertices = values.iter().filter(|v| !v.is_finite()).count();
            let range = value_range(values, params.range)?;
            let map = params.colormap.unwrap_or_else(|| {
                range.map_or(ColorMap::Viridis, |(lo, hi)| ColorMap::auto(lo, hi))
            });
            summary.colormap = Some(map);
            let t = match range {
                Some((lo, hi)) => {
                    let (lo, hi) = map.fit(lo, hi);
                    summary.range = Some((lo, hi));
                    (summary.below, summary.above) = count_outside(values, lo, hi);
                    values
                        .par_iter()
                        .map(|&v| match v {
                            _ if !v.is_finite() => f64::NAN,
                            _ if hi > lo => (v - lo) / (hi - lo),
                            _ => 0.5,
                        })
                        .collect()
                }
                None => vec![f64::NAN; values.len()],
            };
            Surface::Scalar { t, isolines, map }
        }
    };

    // Layout: the colour bar takes the right side when it leaves half the width to the mesh.
    let bar_width = legend::width(height);
    let bar = params.color_bar
        && summary.colormap.is_some()
        && summary.range.is_some()
        && 2 * bar_width <= width;
    let viewport = if bar { width - bar_width } else { width };
    summary.color_bar = bar;

    MemoryNeed::new("the render", "a smaller image size or less supersampling")
        .items(u128::from(width) * u128::from(height), 3)
        .array::<Projected>(positions.len() as u128)
        .array::<[u32; 3]>(faces.len() as u128)
        .array::<Vector3<f64>>(if params.shading == Shading::Smooth {
            positions.len() as u128
        } else {
            0
        })
        .check()?;

    let aspect = f64::from(viewport) / f64::from(height);
    let own = bounding_box(mesh);
    let camera = match &params.frame {
        // Joined with the mesh's box, so the eye stays outside the mesh whatever the frame.
        Some(f) => Camera::fit(&f.union(&own), params.view, aspect, params.fov_y_degrees)?,
        None => Camera::fit_points(&own, positions, params.view, aspect, params.fov_y_degrees)?,
    };
    let (ws, hs) = (i64::from(viewport * ss), i64::from(height * ss));
    let proj: Vec<Projected> = positions
        .par_iter()
        .map(|p| {
            let [x, y, z] = camera.project(p);
            Projected {
                p: [to_fixed(0.5 * (x + 1.0) * ws as f64), to_fixed(0.5 * (1.0 - y) * hs as f64)],
                iz: 1.0 / z,
            }
        })
        .collect();

    // Bin faces by band: CSR lists built by a counting sort in face order.
    let band_samples = i64::from(BAND_ROWS * ss);
    let n_bands = height.div_ceil(BAND_ROWS) as usize;
    // The screen winding of the faces to skip: counter-clockwise on a y-down screen is a face
    // turned away from the eye when the normals point outwards.
    let culled = cull_winding(mesh);
    let triangle = |f: usize| {
        Triangle::new(faces[f].map(|i| proj[i as usize].p))
            .filter(|t| Some(t.order()[1] == 1) != culled)
    };
    let spans: Vec<(u32, u32)> = (0..faces.len())
        .into_par_iter()
        .map(|f| match triangle(f) {
            Some(t) => {
                let rows = t.rows();
                let (lo, hi) = (rows.start.max(0), rows.end.min(hs));
                if lo < hi {
                    ((lo / band_samples) as u32, ((hi - 1) / band_samples) as u32 + 1)
                } else {
                    (0, 0)
                }
            }
            None => (0, 0),
        })
        .collect();
    let mut offsets = vec![0usize; n_bands + 1];
    for &(a, b) in &spans {
        for band in a..b {
            offsets[band as usize + 1] += 1;
        }
    }
    for b in 0..n_bands {
        offsets[b + 1] += offsets[b];
    }
    MemoryNeed::new("the render's face lists", "a smaller image size")
        .array::<u32>(offsets[n_bands] as u128)
        .check()?;
    let mut bins = vec![0u32; offsets[n_bands]];
    let mut fill = offsets.clone();
    for (f, &(a, b)) in spans.iter().enumerate() {
        for band in a..b {
            bins[fill[band as usize]] = f as u32;
            fill[band as usize] += 1;
        }
    }
    drop(spans);

    let [right, up, view] = camera.axes();
    let shader = Shader {
        positions,
        faces,
        proj: &proj,
        normals: (params.shading == Shading::Smooth)
            .then(|| vertex_normals(mesh, NormalWeighting::Area)),
        eye: camera.eye(),
        light: (-0.35 * right + 0.55 * up + view).normalize(),
        surface,
        boundary: (params.edges != Edges::None).then(|| boundary_flags(mesh)),
        wireframe: params.edges == Edges::All,
        half_width: {
            let line = f64::from(ss) * (f64::from(height) / 600.0).max(1.0);
            [0.5 * line, 0.9 * line, 0.6 * line]
        },
    };

    let mut image = Image::filled(width, height, BACKGROUND)?;
    let row_bytes = 3 * width as usize;
    let bg = [1.0f32; 3];
    let covered: Vec<u64> = image
        .rows_mut()
        .par_chunks_mut(row_bytes * BAND_ROWS as usize)
        .enumerate()
        .map_init(
            || (Vec::<f32>::new(), Vec::<u32>::new()),
            |(depth, ids), (b, out)| {
                let rows_here = (out.len() / row_bytes) as i64;
                let j0 = b as i64 * band_samples;
                let j1 = (j0 + rows_here * i64::from(ss)).min(hs);
                let n = ((j1 - j0) * ws) as usize;
                depth.clear();
                depth.resize(n, 0.0);
                ids.clear();
                ids.resize(n, NONE);
                for &f in &bins[offsets[b]..offsets[b + 1]] {
                    let Some(t) = triangle(f as usize) else { continue };
                    let order = t.order();
                    let iz = order.map(|k| proj[faces[f as usize][k] as usize].iz);
                    let inv_area = 1.0 / t.area2() as f64;
                    t.for_each_sample(0..ws, j0..j1, |i, j, e| {
                        let z = ((e[0] as f64 * iz[0] + e[1] as f64 * iz[1] + e[2] as f64 * iz[2])
                            * inv_area) as f32;
                        let s = ((j - j0) * ws + i) as usize;
                        if z > depth[s] {
                            depth[s] = z;
                            ids[s] = f;
                        }
                    });
                }
                let ssu = ss as usize;
                let norm = 1.0 / (ssu * ssu) as f32;
                let lines = shader.has_lines();
                let sharp = shader.sharp_paint();
                // Neighbouring pixels mostly show one of a few faces: their setups are kept
                // (a pixel's samples come from two or more rows, so one is not enough).
                let mut cache: [Option<FaceSetup>; SETUPS] = Default::default();
                let mut next = 0;
                let mut pixel =
                    [(NONE, 0.0f64, 0.0f64); (MAX_SUPERSAMPLE * MAX_SUPERSAMPLE) as usize];
                for y in 0..rows_here as usize {
                    for x in 0..viewport as usize {
                        // The pixel's samples: face, position.
                        let mut n = 0;
                        for sy in 0..ssu {
                            let row = (y * ssu + sy) * ws as usize;
                            let py = (j0 as usize + y * ssu + sy) as f64 + 0.5;
                            for sx in 0..ssu {
                                let i = x * ssu + sx;
                                pixel[n] = (ids[row + i], i as f64 + 0.5, py);
                                n += 1;
                            }
                        }
                        let mut acc = [0.0f32; 3];
                        let mut done = [false; (MAX_SUPERSAMPLE * MAX_SUPERSAMPLE) as usize];
                        for a in 0..n {
                            if done[a] {
                                continue;
                            }
                            let f = pixel[a].0;
                            // All samples of this face in the pixel, and their centroid.
                            let (mut count, mut cx, mut cy) = (0.0f32, 0.0, 0.0);
                            for b in a..n {
                                if pixel[b].0 == f {
                                    done[b] = true;
                                    count += 1.0;
                                    cx += pixel[b].1;
                                    cy += pixel[b].2;
                                }
                            }
                            if f == NONE {
                                for k in 0..3 {
                                    acc[k] += count * bg[k];
                                }
                                continue;
                            }
                            let hit = cache
                                .iter()
                                .position(|s| s.as_ref().is_some_and(|s| s.face() == f as usize));
                            let slot = hit.unwrap_or_else(|| {
                                let k = next;
                                cache[k] = Some(shader.setup(f as usize));
                                next = (next + 1) % SETUPS;
                                k
                            });
                            let Some(s) = &cache[slot] else { continue };
                            let c = f64::from(count);
                            let lit = shader.surface(s, cx / c, cy / c);
                            if lines || sharp {
                                for &(g, px, py) in &pixel[a..n] {
                                    if g == f {
                                        let lit =
                                            if sharp { shader.surface(s, px, py) } else { lit };
                                        let rgb =
                                            if lines { shader.lines(s, px, py, lit) } else { lit };
                                        for k in 0..3 {
                                            acc[k] += rgb[k];
                                        }
                                    }
                                }
                            } else {
                                for k in 0..3 {
                                    acc[k] += count * lit[k];
                                }
                            }
                        }
                        let o = y * row_bytes + 3 * x;
                        for k in 0..3 {
                            out[o + k] = to_srgb8(acc[k] * norm);
                        }
                    }
                }
                ids.iter().filter(|&&f| f != NONE).count() as u64
            },
        )
        .collect();
    summary.covered_samples = covered.iter().sum();
    summary.samples = (ws * hs) as u64;
    if bar {
        if let (Some(map), Some(range)) = (summary.colormap, summary.range) {
            legend::draw(&mut image, viewport, &Legend { map, range, nan: summary.nan_vertices });
        }
    }
    Ok(Rendering { image, summary })
}

/// Which triangles to cull, by [`Triangle::order`]: `Some(true)` those kept in order (counter-
/// clockwise on screen, facing away for outward normals), `Some(false)` the swapped ones
/// (inward normals), `None` to keep all (see the module docs for when culling is exact).
fn cull_winding(mesh: &TriMesh) -> Option<bool> {
    let topo = mesh.topology();
    let closed = topo.is_closed() && topo.is_manifold() && topo.is_consistently_oriented();
    if !closed || topo.components().len() != 1 {
        return None;
    }
    let volume = signed_volume(mesh);
    (volume != 0.0).then_some(volume > 0.0)
}

fn check_paint(mesh: &TriMesh, paint: &Paint<'_>) -> Result<()> {
    match *paint {
        Paint::Plain => Ok(()),
        Paint::Scalar { values, .. } if values.len() != mesh.n_vertices() => {
            Err(RenderError::Length {
                what: "scalars",
                expected: mesh.n_vertices(),
                found: values.len(),
            })
        }
        Paint::Scalar { .. } => Ok(()),
        Paint::Checker { uv, .. } if uv.indices().len() != mesh.n_faces() => {
            Err(RenderError::UvFaces { expected: mesh.n_faces(), found: uv.indices().len() })
        }
        Paint::Checker { checks, .. } if !(1..=4096).contains(&checks) => {
            Err(RenderError::InvalidParameter {
                name: "checks",
                reason: format!("{checks}: give 1 to 4096 squares per unit of UV"),
            })
        }
        Paint::Checker { .. } => Ok(()),
    }
}

/// Per face, bit `k` set when the edge opposite corner `k` has one face (boundary) or more than
/// two (non-manifold).
fn boundary_flags(mesh: &TriMesh) -> Vec<u8> {
    let edges = mesh.edges();
    edges
        .face_edges()
        .par_iter()
        .map(|fe| {
            (0..3).fold(0u8, |bits, k| {
                if edges.valence(fe[k] as usize) != 2 { bits | (1 << k) } else { bits }
            })
        })
        .collect()
}
