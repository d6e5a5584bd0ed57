//! One interface for every inside/outside answer.
//!
//! [`InsideOutside`] is a scalar field over space that is at least `½` inside the shape and
//! below `½` outside: the exact and fast winding numbers (`1` inside a closed mesh, `0` outside,
//! harmonic in between across holes) and the ray tests (the fraction of rays with an odd
//! crossing count) implement it, so labelling a batch ([`crate::segment`]), comparing methods or
//! plugging in a new one (an occupancy network, a neural SDF mapped to occupancy) goes through
//! one trait instead of a dispatch over an enum. One required method, the rest provided, as
//! parry's `PointQuery`.
//!
//! ```
//! use meridian_inside_outside::{FastParams, FastWindingNumber, InsideOutside, WindingNumber};
//! use meridian_inside_outside::rays::{RayParams, RayTest};
//! use nalgebra::Point3;
//! let sphere = meridian_mesh_core::shapes::icosphere(3)?;
//! let methods: Vec<Box<dyn InsideOutside>> = vec![
//!     Box::new(WindingNumber::new(&sphere)?),
//!     Box::new(FastWindingNumber::new(&sphere, &FastParams::default())?),
//!     Box::new(RayTest::new(&sphere, &RayParams::default())?),
//! ];
//! for m in &methods {
//!     assert!(m.is_inside(Point3::new(0.1, 0.2, 0.3)));
//!     assert!(!m.is_inside(Point3::new(0.0, 2.0, 0.0)));
//!     assert_eq!(m.values(&[Point3::origin()])?.len(), 1);
//! }
//! # Ok::<(), meridian_inside_outside::InsideOutsideError>(())
//! ```

use nalgebra::Point3;

use crate::error::Result;
use crate::query::map_queries;

/// The value at which [`InsideOutside::is_inside`] switches: `½`.
pub const INSIDE_FROM: f64 = 0.5;

/// A field that is at least [`INSIDE_FROM`] (`½`) inside a shape and below it outside.
///
/// Implementors answer from `&self` on any thread (`Sync`); batches are evaluated in parallel
/// and come back in input order, with the same bits for any thread count.
pub trait InsideOutside: Sync {
    /// The value at `q`, without input checks: a NaN or infinite coordinate gives an unspecified
    /// value (use [`InsideOutside::values`] for checked input).
    fn value(&self, q: Point3<f64>) -> f64;

    /// The value at every query, in parallel, in input order.
    ///
    /// The provided version maps [`InsideOutside::value`] over the queries (in Morton order for
    /// large batches, so that neighbouring queries share cache); implementors override it when
    /// they evaluate packets of queries together.
    ///
    /// # Errors
    /// [`crate::InsideOutsideError::NonFiniteQuery`] for a NaN or infinite coordinate.
    fn values(&self, queries: &[Point3<f64>]) -> Result<Vec<f64>> {
        map_queries(queries, |q| self.value(Point3::from(q)))
    }

    /// True when the value at `q` is at least [`INSIDE_FROM`].
    fn is_inside(&self, q: Point3<f64>) -> bool {
        self.value(q) >= INSIDE_FROM
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The unit ball's indicator, through the provided methods only.
    struct Ball;

    impl InsideOutside for Ball {
        fn value(&self, q: Point3<f64>) -> f64 {
            if q.coords.norm() <= 1.0 { 1.0 } else { 0.0 }
        }
    }

    #[test]
    fn provided_methods_follow_value() {
        let q: Vec<Point3<f64>> =
            (0..5000).map(|i| Point3::new(f64::from(i) * 1e-3 - 2.5, 0.1, -0.2)).collect();
        let v = Ball.values(&q).expect("finite");
        for (p, v) in q.iter().zip(&v) {
            assert_eq!(*v, Ball.value(*p));
            assert_eq!(Ball.is_inside(*p), p.coords.norm() <= 1.0);
        }
        assert!(Ball.values(&[Point3::new(f64::NAN, 0.0, 0.0)]).is_err());
    }
}
