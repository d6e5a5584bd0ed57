//! Test fixtures (feature `testing`, not library API): known-motion experiments on a built-in
//! asymmetric shape ([`synthetic`]) and the registration step of `meridian demo` ([`demo`]).
//! The tests, the benches, the `validate` example and the CLI's demo use them.

pub mod demo;
pub mod synthetic;
