//! custom-chain's integration tests: one module per capability, all in one
//! test binary, so that the dependency tree is linked once rather than
//! once per file.

mod cueing;
mod generated;
mod readme;
