//! One module per subcommand.

pub mod convert;
pub mod curvature;
pub mod demo;
pub mod geodesic;
pub mod distance;
pub mod info;
pub mod sample;
