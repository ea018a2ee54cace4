//! cuegen-codegen's integration tests: one module per capability, all in one
//! test binary, so that the dependency tree is linked once rather than
//! once per file.

#[path = "../common/mod.rs"]
mod common;

mod derivatives;
mod emitted;
mod errors;
mod fixtures;
mod lowering;
mod properties;
mod simplify;
mod tape_no_alloc;
