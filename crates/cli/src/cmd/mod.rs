//! One module per subcommand.

pub mod convert;
pub mod curvature;
pub mod demo;
pub mod distance;
pub mod info;
pub mod register;
pub mod sample;
