//! kinematics-gen's integration tests: one module per capability, all in one
//! test binary, so that the dependency tree is linked once rather than
//! once per file.

#[path = "../reference/mod.rs"]
mod reference;

mod config_errors;
mod custom_chains;
mod errata;
mod paper_values;
mod reference_extensions;
mod reference_known_cases;
