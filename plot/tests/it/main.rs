//! cuegen-plot's integration tests: one module per capability, all in one
//! test binary, so that the dependency tree is linked once rather than
//! once per file.

#[path = "../common/mod.rs"]
mod common;

mod clipping;
mod determinism;
mod output;
mod palette;
mod robustness;
