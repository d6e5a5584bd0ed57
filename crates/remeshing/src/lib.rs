//! # meridian-remeshing
//!
//! Making a mesh smaller, its triangles better and its holes closed: quadric-error decimation
//! (Garland & Heckbert 1997), progressive meshes (Hoppe 1996), isotropic remeshing (Botsch &
//! Kobbelt 2004) and hole filling (Liepa 2003).
//!
//! Fixtures (holes punched into a mesh) are in the `testing` module behind the `testing`
//! feature; they are not part of the library API.

pub mod decimate;
pub(crate) mod editable;
pub mod error;
pub mod holes;
pub mod isotropic;
pub mod progressive;
pub mod report;
#[cfg(any(test, feature = "testing"))]
pub mod testing;

pub use decimate::{DecimateParams, Decimated, DecimationReport, decimate, decimate_seamed};
pub use error::{RemeshError, Result};
pub use holes::{FillParams, Filled, fill_holes};
pub use isotropic::{IsotropicParams, Remeshed, Target, isotropic_remesh};
pub use progressive::ProgressiveMesh;
pub use report::QualityReport;
