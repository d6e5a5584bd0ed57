//! One module per subcommand.

pub mod convert;
pub mod curvature;
pub mod demo;
pub mod distance;
pub mod geodesic;
pub mod fair;
pub mod info;
pub mod inside;
pub mod param;
pub mod sample;
