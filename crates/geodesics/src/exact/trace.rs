//! Distances at arbitrary surface points and exact geodesic paths, read back from the windows.
//!
//! A path is traced from the target towards the source one face at a time: at each point the
//! candidate predecessors are the windows of the face's other edges that see the point, the face's
//! corners (paths may bend only at saddle, boundary or source vertices) and a source inside the
//! face; the one giving the smallest distance is the true predecessor.

use meridian_mesh_core::nalgebra::Point3;

use crate::error::{GeodesicsError, Result};
use crate::point::SurfacePoint;
use crate::surface::NONE;

use super::ExactField;

/// The predecessor of a point on a path.
#[derive(Clone, Copy, Debug)]
enum Step {
    Vertex(u32),
    Edge { edge: u32, x: f64, from_face: u32 },
    Source(usize),
}

impl ExactField {
    /// Geodesic distance from the sources to any surface point (`f64::INFINITY` if unreachable).
    ///
    /// # Errors
    /// Out-of-range points, as for sources; [`GeodesicsError::WindowsReleased`] for a point inside
    /// a face after a `distances_only` propagation.
    pub fn distance_at(&self, p: &SurfacePoint) -> Result<f64> {
        let exact =
            super::ExactGeodesics { surf: self.surf.clone(), positions: self.positions.clone() };
        exact.check_point(p)?;
        Ok(match exact.normalise(p) {
            SurfacePoint::Vertex(v) => self.dist[v as usize],
            SurfacePoint::Face { .. } if self.pool.released => {
                return Err(GeodesicsError::WindowsReleased);
            }
            SurfacePoint::Face { face, bary } => {
                self.best_in_face(face, bary, NONE).map_or(f64::INFINITY, |(d, _)| d)
            }
            SurfacePoint::Edge { .. } => f64::INFINITY,
        })
    }

    /// The exact shortest path from the nearest source to `target`, as surface points from the
    /// source to the target: the path is straight inside faces and crosses edges at the returned
    /// edge points; it may pass through saddle or boundary vertices.
    ///
    /// # Errors
    /// [`GeodesicsError::Unreachable`] when no source reaches the target; out-of-range points;
    /// [`GeodesicsError::WindowsReleased`] after a `distances_only` propagation.
    pub fn path(&self, target: &SurfacePoint) -> Result<Vec<SurfacePoint>> {
        let exact =
            super::ExactGeodesics { surf: self.surf.clone(), positions: self.positions.clone() };
        exact.check_point(target)?;
        if self.pool.released {
            return Err(GeodesicsError::WindowsReleased);
        }
        let mut path = vec![*target];
        let mut step = match exact.normalise(target) {
            SurfacePoint::Vertex(v) => {
                path[0] = SurfacePoint::Vertex(v);
                Some(Step::Vertex(v))
            }
            SurfacePoint::Face { face, bary } => self.best_in_face(face, bary, NONE).map(|s| s.1),
            SurfacePoint::Edge { .. } => None,
        };
        let max_steps = 4 * (self.surf.faces.len() + self.positions.len()) + 16;
        for _ in 0..max_steps {
            let next = match step {
                None => return Err(GeodesicsError::Unreachable),
                Some(Step::Source(i)) => {
                    if path.last() != Some(&self.sources[i]) {
                        path.push(self.sources[i]);
                    }
                    path.reverse();
                    return Ok(path);
                }
                Some(Step::Vertex(v)) => {
                    if !self.dist[v as usize].is_finite() {
                        return Err(GeodesicsError::Unreachable);
                    }
                    if path.last() != Some(&SurfacePoint::Vertex(v)) {
                        path.push(SurfacePoint::Vertex(v));
                    }
                    if let Some(i) = self.sources.iter().position(|s| *s == SurfacePoint::Vertex(v))
                    {
                        path.reverse();
                        let _ = i;
                        return Ok(path);
                    }
                    self.best_at_vertex(v)
                }
                Some(Step::Edge { edge, x, from_face }) => {
                    let len = self.surf.edge_len[edge as usize];
                    path.push(SurfacePoint::Edge { edge, t: (x / len).clamp(0.0, 1.0) });
                    let bary = self.edge_bary(from_face, edge, x);
                    self.best_in_face(from_face, bary, edge).map(|s| s.1)
                }
            };
            step = next;
        }
        Err(GeodesicsError::Unreachable)
    }

    /// Barycentric coordinates in face `f` of the point at `x` along edge `e`.
    fn edge_bary(&self, f: u32, e: u32, x: f64) -> [f64; 3] {
        let [a, b] = self.surf.edge_vertices[e as usize];
        let t = (x / self.surf.edge_len[e as usize]).clamp(0.0, 1.0);
        self.surf.faces[f as usize].map(|v| {
            if v == a {
                1.0 - t
            } else if v == b {
                t
            } else {
                0.0
            }
        })
    }

    fn pos(&self, v: u32) -> Point3<f64> {
        self.positions[v as usize]
    }

    /// Best predecessor of the point with barycentric coordinates `bary` in face `g`, ignoring the
    /// windows of edge `skip` (the edge the point lies on).
    fn best_in_face(&self, g: u32, bary: [f64; 3], skip: u32) -> Option<(f64, Step)> {
        let surf = &self.surf;
        let t = surf.faces[g as usize];
        let q3 = Point3::from(
            self.pos(t[0]).coords * bary[0]
                + self.pos(t[1]).coords * bary[1]
                + self.pos(t[2]).coords * bary[2],
        );
        let mut best: Option<(f64, Step)> = None;
        let mut offer = |d: f64, s: Step| {
            if d.is_finite() && best.is_none_or(|(b, _)| d < b) {
                best = Some((d, s));
            }
        };
        for (i, s) in self.sources.iter().enumerate() {
            if let SurfacePoint::Face { face, bary: sb } = *s {
                if face == g {
                    let p = Point3::from(
                        self.pos(t[0]).coords * sb[0]
                            + self.pos(t[1]).coords * sb[1]
                            + self.pos(t[2]).coords * sb[2],
                    );
                    offer((q3 - p).norm(), Step::Source(i));
                }
            }
        }
        for &v in &t {
            offer(self.dist[v as usize] + (q3 - self.pos(v)).norm(), Step::Vertex(v));
        }
        for k in 0..3 {
            let e = surf.face_edges[g as usize][k];
            if e == skip {
                continue;
            }
            let u = surf.unfold(g, k);
            let (mut qx, mut qy) = (0.0, 0.0);
            for i in 0..3 {
                let (cx, cy) = if t[i] == u.a {
                    (0.0, 0.0)
                } else if t[i] == u.b {
                    (u.len, 0.0)
                } else {
                    (u.px, u.py)
                };
                qx += bary[i] * cx;
                qy += bary[i] * cy;
            }
            self.offer_windows(e, g, (qx, qy.max(0.0)), &mut offer);
        }
        best
    }

    /// Offers every window of edge `e` coming from outside face `g` that sees the point `q`
    /// (in the frame of `e` with `g` above the axis).
    fn offer_windows(&self, e: u32, g: u32, q: (f64, f64), offer: &mut impl FnMut(f64, Step)) {
        let len = self.surf.edge_len[e as usize];
        let tol = 1e-9 * len;
        for w in self.pool.on_edge(e) {
            if w.from_face == g {
                continue;
            }
            let h = q.1 + w.sy;
            if h <= 0.0 {
                continue;
            }
            let x = q.0 + (w.sx - q.0) * q.1 / h;
            if x >= w.b0 - tol && x <= w.b1 + tol {
                let d = w.sigma + (q.0 - w.sx).hypot(q.1 + w.sy);
                offer(d, Step::Edge { edge: e, x: x.clamp(w.b0, w.b1), from_face: w.from_face });
            }
        }
    }

    /// Best predecessor of vertex `v`: a neighbour along an edge, or a window on the edge opposite
    /// `v` in one of its faces.
    fn best_at_vertex(&self, v: u32) -> Option<Step> {
        let surf = &self.surf;
        let mut best: Option<(f64, Step)> = None;
        let mut offer = |d: f64, s: Step| {
            if d.is_finite() && best.is_none_or(|(b, _)| d < b) {
                best = Some((d, s));
            }
        };
        for &e in surf.edges_of_vertex(v) {
            let w = surf.other_end(e, v);
            offer(self.dist[w as usize] + surf.edge_len[e as usize], Step::Vertex(w));
        }
        for &f in surf.faces_of_vertex(v) {
            let t = surf.faces[f as usize];
            let k = t.iter().position(|&x| x == v).unwrap_or(0);
            let u = surf.unfold(f, k);
            self.offer_windows(surf.face_edges[f as usize][k], f, (u.px, u.py), &mut offer);
            for (i, s) in self.sources.iter().enumerate() {
                if let SurfacePoint::Face { face, bary } = *s {
                    if face == f {
                        let p = Point3::from(
                            self.pos(t[0]).coords * bary[0]
                                + self.pos(t[1]).coords * bary[1]
                                + self.pos(t[2]).coords * bary[2],
                        );
                        offer((self.pos(v) - p).norm(), Step::Source(i));
                    }
                }
            }
        }
        best.map(|b| b.1)
    }
}
