//! cuegen's integration tests: one module per capability, all in one
//! test binary, so that the dependency tree is linked once rather than
//! once per file.

#[path = "../../codegen/tests/common/fixture.rs"]
mod fixture;
#[path = "../generated/mod.rs"]
mod generated;
#[path = "../live_support/mod.rs"]
mod live_support;
#[path = "../../kinematics-gen/tests/reference/mod.rs"]
mod reference;

mod chain_no_alloc;
mod cli_closed_loop;
mod cli_errors;
mod cli_flood;
mod cli_json;
mod cli_live;
mod cli_paper;
mod cli_tune_washout;
mod compare_kinematics;
mod cueing_scenarios;
mod generated_chains;
mod generated_known_cases;
mod generated_legs;
mod generated_variants;
mod paper_values;
mod preset_fixtures;
mod washout_baselines;
