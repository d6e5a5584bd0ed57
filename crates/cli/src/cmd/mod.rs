//! One module per subcommand.

pub mod convert;
pub mod curvature;
pub mod deform;
pub mod demo;
pub mod demo_remeshing;
pub mod demo_report;
pub mod distance;
pub mod fair;
pub mod fill_holes;
pub mod geodesic;
pub mod info;
pub mod inside;
pub mod normals;
pub mod param;
pub mod reconstruct;
pub mod refine;
pub mod register;
pub mod remesh;
pub mod render;
pub mod sample;
pub mod sdf;
pub mod simplify;
pub mod skin;
pub mod transform;
