//! cuegen-live's integration tests: one module per capability, all in one
//! test binary, so that the dependency tree is linked once rather than
//! once per file.

#[path = "../common/mod.rs"]
mod common;

mod loopback;
mod senders;
