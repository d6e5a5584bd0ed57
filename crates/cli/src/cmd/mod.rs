//! One module per subcommand.

pub mod demo;
pub mod distance;
pub mod sample;
