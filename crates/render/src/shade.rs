//! The colour of one visible sample: the surface's paint, lit by one light, with isolines and
//! edges drawn over it.
//!
//! Attributes are interpolated perspective-correctly (screen barycentrics `λ` weighted by the
//! vertices' inverse depths). Lighting is a key light from the upper left of the viewer:
//! ambient plus Lambert plus a little Blinn-Phong specular, in linear light. Both sides of a
//! face are lit (the normal is turned to the viewer); the back side is drawn in a warm colour
//! (plain paint) or darkened, so open surfaces and flipped faces show. Lines (isolines, edges)
//! are drawn where a sample's distance to the line, in samples, is below half the line width:
//! the distance to an edge is its edge function over its length, the distance to an isoline the
//! value's distance to the level over the screen gradient of the value, so lines keep their
//! width at any mesh density and zoom, and supersampling anti-aliases them.

use meridian_mesh_core::io::colormap::ColorMap;
use meridian_mesh_core::nalgebra::{Point3, Vector3};
use meridian_mesh_core::seamed::CornerAttribute;

use crate::color::linear_rgb;
use crate::raster::SUBSAMPLE;

/// A vertex on screen: fixed-point sample coordinates and inverse depth.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Projected {
    pub p: [i64; 2],
    pub iz: f64,
}

/// The surface colour source, resolved for shading.
pub(crate) enum Surface<'a> {
    Plain,
    /// Per-vertex position in the map (`(v − lo)/(hi − lo)`, NaN for non-finite values).
    Scalar {
        t: Vec<f64>,
        isolines: u32,
        map: ColorMap,
    },
    Checker {
        uv: &'a CornerAttribute<[f64; 2]>,
        checks: u32,
    },
}

/// Everything shading needs, built once per render.
pub(crate) struct Shader<'a> {
    pub positions: &'a [Point3<f64>],
    pub faces: &'a [[u32; 3]],
    pub proj: &'a [Projected],
    /// Unit vertex normals for smooth shading.
    pub normals: Option<Vec<Vector3<f64>>>,
    pub eye: Point3<f64>,
    pub light: Vector3<f64>,
    pub surface: Surface<'a>,
    /// Per face, bit `k` set when the edge opposite corner `k` is drawn as a boundary.
    pub boundary: Option<Vec<u8>>,
    /// Draw every edge.
    pub wireframe: bool,
    /// Half line widths in samples: edges, boundary edges, isolines.
    pub half_width: [f64; 3],
}

const AMBIENT: f32 = 0.28;
const DIFFUSE: f32 = 0.72;
const SPECULAR: f32 = 0.18;
const SHININESS: i32 = 32;
/// Darkening of the back side of faces (scalar and checker paint).
const BACK: f32 = 0.7;
const FRONT_PLAIN: [f32; 4] = [0.70, 0.75, 0.84, 1.0];
const BACK_PLAIN: [f32; 4] = [0.86, 0.62, 0.42, 1.0];
/// The checkerboard's squares: the colours of `meridian param --texture`'s PNG.
pub const CHECKER: [[f32; 4]; 2] = [
    [230.0 / 255.0, 230.0 / 255.0, 230.0 / 255.0, 1.0],
    [40.0 / 255.0, 60.0 / 255.0, 140.0 / 255.0, 1.0],
];
const WIRE: [f32; 3] = [0.012, 0.012, 0.016];
const BOUNDARY: [f32; 3] = [0.7, 0.02, 0.02];
const ISOLINE: [f32; 3] = [0.0, 0.0, 0.0];
/// Opacity of isolines (the colour under them stays readable).
const ISOLINE_ALPHA: f32 = 0.8;

/// What shading needs of one face, computed once for all its samples.
pub(crate) struct FaceSetup {
    f: usize,
    /// Corners on screen, in samples.
    xy: [[f64; 2]; 3],
    /// Edge `k` (opposite corner `k`) runs from corner `k+1` to `k+2` with direction `dir[k]`.
    dir: [[f64; 2]; 3],
    inv_area2: f64,
    inv_len: [f64; 3],
    iz: [f64; 3],
    p: [Vector3<f64>; 3],
    /// Vertex normals (smooth) or the face normal three times (flat).
    n: [Vector3<f64>; 3],
    face_n: Vector3<f64>,
    /// Scalar paint: the map positions of the corners and the screen gradient's length.
    t: [f64; 3],
    t_gradient: f64,
    boundary: u8,
}

impl FaceSetup {
    /// The face this setup is for.
    pub fn face(&self) -> usize {
        self.f
    }
}

impl Shader<'_> {
    /// The per-face part of shading face `f`.
    pub fn setup(&self, f: usize) -> FaceSetup {
        let face = self.faces[f];
        let v = face.map(|i| self.proj[i as usize]);
        let xy = v.map(|q| [q.p[0] as f64 / SUBSAMPLE as f64, q.p[1] as f64 / SUBSAMPLE as f64]);
        let area2 = (xy[1][0] - xy[0][0]) * (xy[2][1] - xy[0][1])
            - (xy[1][1] - xy[0][1]) * (xy[2][0] - xy[0][0]);
        let dir: [[f64; 2]; 3] = std::array::from_fn(|k| {
            let (a, c) = (xy[(k + 1) % 3], xy[(k + 2) % 3]);
            [c[0] - a[0], c[1] - a[1]]
        });
        let p = face.map(|i| self.positions[i as usize].coords);
        let face_n = (p[1] - p[0]).cross(&(p[2] - p[0])).normalize();
        let n = match &self.normals {
            Some(vn) => face.map(|i| vn[i as usize]),
            None => [face_n; 3],
        };
        let (t, t_gradient) = match &self.surface {
            Surface::Scalar { t, .. } => {
                let tv = face.map(|i| t[i as usize]);
                // Screen gradient of t: Σ t_k ∇λ_k, ∇λ_k = (−dir_k.y, dir_k.x) / area2.
                let gx = (0..3).map(|k| -tv[k] * dir[k][1]).sum::<f64>() / area2;
                let gy = (0..3).map(|k| tv[k] * dir[k][0]).sum::<f64>() / area2;
                (tv, (gx * gx + gy * gy).sqrt())
            }
            _ => ([0.0; 3], 0.0),
        };
        FaceSetup {
            f,
            xy,
            dir,
            inv_area2: 1.0 / area2,
            inv_len: dir.map(|d| 1.0 / (d[0] * d[0] + d[1] * d[1]).sqrt()),
            iz: v.map(|q| q.iz),
            p,
            n,
            face_n,
            t,
            t_gradient,
            boundary: self.boundary.as_ref().map_or(0, |b| b[f]),
        }
    }

    /// Edge functions (distance to edge `k` times its length) and screen barycentrics at `(px, py)`.
    fn screen(s: &FaceSetup, px: f64, py: f64) -> ([f64; 3], [f64; 3]) {
        let e: [f64; 3] = std::array::from_fn(|k| {
            let a = s.xy[(k + 1) % 3];
            s.dir[k][0] * (py - a[1]) - s.dir[k][1] * (px - a[0])
        });
        (e, e.map(|x| x * s.inv_area2))
    }

    /// Linear RGB of the face of `s` at `(px, py)` (sample units): paint and light, no lines.
    /// A pixel's samples on one face share this (computed at their centroid), as multisampling
    /// does: the light varies little inside a pixel, lines do (see [`Self::lines`]).
    pub fn surface(&self, s: &FaceSetup, px: f64, py: f64) -> [f32; 3] {
        let (_, lambda) = Self::screen(s, px, py);
        let w: [f64; 3] = std::array::from_fn(|k| lambda[k] * s.iz[k]);
        let sw = w[0] + w[1] + w[2];
        let mu = w.map(|x| x / sw);
        let point = Point3::from(mu[0] * s.p[0] + mu[1] * s.p[1] + mu[2] * s.p[2]);
        let to_eye = (self.eye - point).normalize();
        let front = s.face_n.dot(&to_eye) >= 0.0;
        let mut n = mu[0] * s.n[0] + mu[1] * s.n[1] + mu[2] * s.n[2];
        let len = n.norm();
        n = if len > 1e-12 { n / len } else { s.face_n };
        if !front {
            n = -n;
        }
        let (base, back_factor) = match &self.surface {
            Surface::Plain => (if front { FRONT_PLAIN } else { BACK_PLAIN }, 1.0),
            Surface::Scalar { map, .. } => {
                let tv = s.t;
                let c = if tv.iter().all(|x| x.is_finite()) {
                    map.color(mu[0] * tv[0] + mu[1] * tv[1] + mu[2] * tv[2])
                } else {
                    // A non-finite value paints the part of each face nearest its vertex.
                    map.color(tv[nearest(mu)])
                };
                (c, if front { 1.0 } else { BACK })
            }
            Surface::Checker { uv, checks } => {
                let q: [[f64; 2]; 3] = std::array::from_fn(|k| uv.at(s.f, k));
                let u = mu[0] * q[0][0] + mu[1] * q[1][0] + mu[2] * q[2][0];
                let w = mu[0] * q[0][1] + mu[1] * q[1][1] + mu[2] * q[2][1];
                let c = if u.is_finite() && w.is_finite() {
                    let k = f64::from(*checks);
                    let parity = ((u * k).floor() + (w * k).floor()).rem_euclid(2.0);
                    CHECKER[usize::from(parity >= 1.0)]
                } else {
                    ColorMap::Viridis.nan_color()
                };
                (c, if front { 1.0 } else { BACK })
            }
        };
        let diffuse = n.dot(&self.light).max(0.0) as f32;
        let half = (self.light + to_eye).normalize();
        let spec = n.dot(&half).max(0.0).powi(SHININESS) as f32;
        let lit = (AMBIENT + DIFFUSE * diffuse) * back_factor;
        linear_rgb(base).map(|c| c * lit + SPECULAR * spec)
    }

    /// Whether the paint changes abruptly inside faces (the checkerboard), so the surface must be
    /// evaluated per sample to be anti-aliased.
    pub fn sharp_paint(&self) -> bool {
        matches!(self.surface, Surface::Checker { .. })
    }

    /// Whether [`Self::lines`] can change a colour (isolines or edges are drawn).
    pub fn has_lines(&self) -> bool {
        self.wireframe
            || self.boundary.is_some()
            || matches!(self.surface, Surface::Scalar { isolines, .. } if isolines > 0)
    }

    /// `rgb` with the isolines and edges of face `s` drawn over it at sample `(px, py)`.
    pub fn lines(&self, s: &FaceSetup, px: f64, py: f64, mut rgb: [f32; 3]) -> [f32; 3] {
        let (e, lambda) = Self::screen(s, px, py);
        if let Surface::Scalar { isolines, .. } = &self.surface {
            let tv = s.t;
            if *isolines > 0 && tv.iter().all(|x| x.is_finite()) && s.t_gradient > 0.0 {
                let levels = f64::from(*isolines) + 1.0;
                let u = (lambda[0] * tv[0] + lambda[1] * tv[1] + lambda[2] * tv[2]) * levels;
                let level = u.round();
                if level >= 1.0 && level < levels {
                    let dist = (u - level).abs() / levels / s.t_gradient;
                    if dist < self.half_width[2] {
                        rgb = mix(rgb, ISOLINE, ISOLINE_ALPHA);
                    }
                }
            }
        }
        if self.wireframe || s.boundary != 0 {
            let dist: [f64; 3] = std::array::from_fn(|k| e[k].abs() * s.inv_len[k]);
            if self.wireframe && dist.iter().any(|&d| d < self.half_width[0]) {
                rgb = WIRE;
            }
            if (0..3).any(|k| s.boundary & (1 << k) != 0 && dist[k] < self.half_width[1]) {
                rgb = BOUNDARY;
            }
        }
        rgb
    }
}

/// The corner with the largest weight.
fn nearest(mu: [f64; 3]) -> usize {
    if mu[0] >= mu[1] && mu[0] >= mu[2] {
        0
    } else if mu[1] >= mu[2] {
        1
    } else {
        2
    }
}

fn mix(a: [f32; 3], b: [f32; 3], alpha: f32) -> [f32; 3] {
    [0, 1, 2].map(|k| a[k] + alpha * (b[k] - a[k]))
}
