//! One module per subcommand.

pub mod convert;
pub mod demo;
pub mod fair;
pub mod info;
