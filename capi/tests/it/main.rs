//! cuegen-capi's integration tests: one module per capability, all in one
//! test binary, so that the dependency tree is linked once rather than
//! once per file.

mod agreement;
mod c_example;
mod errors;
mod header;
mod no_alloc;
