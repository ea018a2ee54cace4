//! cuegen-studies' integration tests: one module per capability, all in
//! one test binary (see docs/ARCHITECTURE.md, "Where to add").

mod next_state;
mod reference_input;
mod scenarios;
mod timing_rules;
