//! A perspective camera fitted to a bounding box from a chosen view direction.
//!
//! The camera looks at the box centre from `centre + D·view`, `view` the unit direction towards
//! the eye. Screen axes: `right = normalise(up_world × view)`, `up = view × right`, with
//! `up_world = +y` (or `+z` when the view is within 8° of ±y, where `+y` has no screen
//! direction). A point `p` has camera coordinates `x = (p − eye)·right`, `y = (p − eye)·up`
//! and depth `z = (eye − p)·view > 0`, and normalised screen coordinates `(x / (z tx), y / (z ty))`
//! in `[−1, 1]²` when visible (`ty = tan(fov_y / 2)`, `tx = aspect · ty`).
//!
//! Fitting: for each box corner (or each vertex, [`Camera::fit_points`]) `c`, relative to the
//! centre, with screen components `cx`, `cy`
//! and depth component `cz = c·view`, the corner is inside a margin `m < 1` of the frame when
//! `D ≥ cz + |cx| / (m tx)` and `D ≥ cz + |cy| / (m ty)`; `D` is the largest of these bounds, so
//! the box fills the frame with at least one corner on the margin. A closed form, not a search.

use meridian_mesh_core::geometry::BoundingBox;
use meridian_mesh_core::nalgebra::{Point3, Vector3};

use crate::error::{RenderError, Result};

/// Fraction of the half-frame the fitted box may use (the rest is a border).
pub const MARGIN: f64 = 0.92;

/// A perspective camera (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct Camera {
    eye: Point3<f64>,
    right: Vector3<f64>,
    up: Vector3<f64>,
    view: Vector3<f64>,
    tan_half: [f64; 2],
}

impl Camera {
    /// The camera that shows `bbox` from direction `view` (towards the eye, any length) in a
    /// frame of width/height `aspect`, vertical field of view `fov_y_degrees`.
    ///
    /// # Errors
    /// [`RenderError::InvalidParameter`] for a zero or non-finite view direction, a
    /// non-positive or non-finite aspect, or a field of view outside `(0°, 120°]`.
    ///
    /// ```
    /// use meridian_mesh_core::{geometry::bounding_box, nalgebra::Vector3, shapes};
    /// use meridian_render::Camera;
    /// let cube = shapes::cube()?;
    /// let view = Vector3::new(1.0, 1.0, 1.0);
    /// let cam = Camera::fit(&bounding_box(&cube), view, 4.0 / 3.0, 30.0)?;
    /// // Every corner of the cube is in the frame.
    /// assert!(cube.positions().iter().all(|p| {
    ///     let [x, y, z] = cam.project(p);
    ///     x.abs() <= 1.0 && y.abs() <= 1.0 && z > 0.0
    /// }));
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn fit(
        bbox: &BoundingBox,
        view: Vector3<f64>,
        aspect: f64,
        fov_y_degrees: f64,
    ) -> Result<Self> {
        let len = view.norm();
        if !(len.is_finite() && len > 0.0) {
            return Err(RenderError::InvalidParameter {
                name: "view",
                reason: format!(
                    "direction {},{},{}: give a finite, non-zero direction towards the eye",
                    view.x, view.y, view.z
                ),
            });
        }
        if !(aspect.is_finite() && aspect > 0.0) {
            return Err(RenderError::InvalidParameter {
                name: "aspect",
                reason: format!("{aspect}: give a positive width/height ratio"),
            });
        }
        if !(fov_y_degrees > 0.0 && fov_y_degrees <= 120.0) {
            return Err(RenderError::InvalidParameter {
                name: "field of view",
                reason: format!("{fov_y_degrees}°: give an angle in (0°, 120°]"),
            });
        }
        let view = view / len;
        let world_up =
            if view.y.abs() > 8f64.to_radians().cos() { Vector3::z() } else { Vector3::y() };
        let right = world_up.cross(&view).normalize();
        let up = view.cross(&right);
        let ty = (0.5 * fov_y_degrees.to_radians()).tan();
        let tan_half = [aspect * ty, ty];
        let mut cam = Self { eye: bbox.center(), right, up, view, tan_half };
        let half = 0.5 * bbox.extent();
        let corners = (0..8).map(|corner| {
            bbox.center()
                + Vector3::new(
                    if corner & 1 == 0 { -half.x } else { half.x },
                    if corner & 2 == 0 { -half.y } else { half.y },
                    if corner & 4 == 0 { -half.z } else { half.z },
                )
        });
        cam.place(bbox, corners.collect::<Vec<_>>().iter());
        Ok(cam)
    }

    /// [`Self::fit`] aimed at the box centre but with the distance chosen so that `points` (the
    /// mesh's vertices, all inside `bbox`) rather than the box's corners touch the margin: a
    /// tighter frame for round shapes, whose box corners stick out.
    ///
    /// # Errors
    /// As [`Self::fit`].
    pub fn fit_points(
        bbox: &BoundingBox,
        points: &[Point3<f64>],
        view: Vector3<f64>,
        aspect: f64,
        fov_y_degrees: f64,
    ) -> Result<Self> {
        let mut cam = Self::fit(bbox, view, aspect, fov_y_degrees)?;
        cam.place(bbox, points.iter());
        Ok(cam)
    }

    /// Puts the eye on the view axis through the box centre at the closed-form distance of the
    /// module docs for `points`.
    fn place<'p>(&mut self, bbox: &BoundingBox, points: impl Iterator<Item = &'p Point3<f64>>) {
        let centre = bbox.center();
        let mut distance: f64 = 0.0;
        let mut nearest: f64 = f64::NEG_INFINITY;
        for p in points {
            let c = p - centre;
            let (cx, cy, cz) = (c.dot(&self.right), c.dot(&self.up), c.dot(&self.view));
            distance = distance
                .max(cz + cx.abs() / (MARGIN * self.tan_half[0]))
                .max(cz + cy.abs() / (MARGIN * self.tan_half[1]));
            nearest = nearest.max(cz);
        }
        // A box seen end-on (a segment along the view) would put the eye on a point: keep it
        // a tenth of the box's half-diagonal in front.
        distance = distance.max(nearest + 0.05 * bbox.diagonal());
        self.eye = centre + distance * self.view;
    }

    /// Normalised screen coordinates and depth `[x, y, z]` of `p` (visible when `|x|, |y| ≤ 1`
    /// and `z > 0`; `y` up).
    pub fn project(&self, p: &Point3<f64>) -> [f64; 3] {
        let q = p - self.eye;
        let z = -q.dot(&self.view);
        [q.dot(&self.right) / (z * self.tan_half[0]), q.dot(&self.up) / (z * self.tan_half[1]), z]
    }

    /// The eye position.
    pub fn eye(&self) -> Point3<f64> {
        self.eye
    }

    /// Unit screen axes `[right, up]` and the unit direction towards the eye.
    pub fn axes(&self) -> [Vector3<f64>; 3] {
        [self.right, self.up, self.view]
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    fn corners(b: &BoundingBox) -> Vec<Point3<f64>> {
        (0..8)
            .map(|k| {
                Point3::new(
                    if k & 1 == 0 { b.min.x } else { b.max.x },
                    if k & 2 == 0 { b.min.y } else { b.max.y },
                    if k & 4 == 0 { b.min.z } else { b.max.z },
                )
            })
            .collect()
    }

    #[test]
    fn fitted_box_touches_the_margin_and_stays_inside() {
        let b = BoundingBox { min: Point3::new(-1.0, 0.0, 2.0), max: Point3::new(3.0, 0.5, 2.2) };
        for view in [Vector3::z(), Vector3::new(1.0, 2.0, -0.5), Vector3::y(), -Vector3::x()] {
            for aspect in [0.5, 1.0, 16.0 / 9.0] {
                let cam = Camera::fit(&b, view, aspect, 30.0).unwrap();
                let p: Vec<[f64; 3]> = corners(&b).iter().map(|c| cam.project(c)).collect();
                let extreme = p.iter().map(|q| q[0].abs().max(q[1].abs())).fold(0.0, f64::max);
                assert!(p.iter().all(|q| q[2] > 0.0));
                assert!((extreme - MARGIN).abs() < 1e-9, "{view:?} {aspect}: {extreme}");
                // The centre is on the axis.
                let c = cam.project(&b.center());
                assert!(c[0].abs() < 1e-12 && c[1].abs() < 1e-12);
                let [r, u, v] = cam.axes();
                assert!(
                    r.dot(&u).abs() < 1e-12
                        && r.dot(&v).abs() < 1e-12
                        && (r.cross(&u) - v).norm() < 1e-12
                );
            }
        }
    }

    #[test]
    fn fitting_the_points_frames_them_tighter_than_the_box() {
        let s = meridian_mesh_core::shapes::icosphere(3).unwrap();
        let b = meridian_mesh_core::geometry::bounding_box(&s);
        let view = Vector3::new(0.3, 0.2, 1.0);
        let loose = Camera::fit(&b, view, 1.0, 30.0).unwrap();
        let tight = Camera::fit_points(&b, s.positions(), view, 1.0, 30.0).unwrap();
        let extent = |c: &Camera| {
            s.positions()
                .iter()
                .map(|p| c.project(p))
                .map(|q| q[0].abs().max(q[1].abs()))
                .fold(0.0, f64::max)
        };
        assert!((extent(&tight) - MARGIN).abs() < 1e-9);
        assert!(extent(&loose) < 0.8 * MARGIN);
    }

    #[test]
    fn bad_directions_are_refused() {
        let b = BoundingBox { min: Point3::origin(), max: Point3::new(1.0, 1.0, 1.0) };
        assert!(Camera::fit(&b, Vector3::zeros(), 1.0, 30.0).is_err());
        assert!(Camera::fit(&b, Vector3::new(f64::NAN, 0.0, 1.0), 1.0, 30.0).is_err());
        assert!(Camera::fit(&b, Vector3::z(), 0.0, 30.0).is_err());
        assert!(Camera::fit(&b, Vector3::z(), 1.0, 0.0).is_err());
    }
}
