//! cuegen-mpc's integration tests: one module per capability, all in one
//! test binary, so that the dependency tree is linked once rather than
//! once per file. The washout's tests are cuegen-washout's.

#[path = "../common/mod.rs"]
mod common;

mod closed_loop;
mod config_table;
mod cueing_rates;
mod fallback;
mod fuzz_regressions;
mod generated_presets;
mod hexapod_chain;
mod leg_rows;
mod leg_safety;
mod limits_proptest;
mod no_alloc;
mod park;
mod perceived;
mod pipelined;
mod plan_sampling;
mod settings;
mod solvers;
mod sqp;
mod stoppability;
