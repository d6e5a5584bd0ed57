//! One module per subcommand.

<<<<<<< HEAD
pub mod convert;
=======
pub mod curvature;
>>>>>>> operators
pub mod demo;
pub mod distance;
pub mod info;
pub mod sample;
