//! One module per subcommand.

pub mod curvature;
pub mod demo;
