//! The tape chain's adapter to the chain trait lives next to `TapeChain`,
//! as `kinematics_gen::RuntimeChain`. This path is kept only for what has
//! not moved yet: the washout (`washout.rs`, `washout_legs.rs`) and the
//! custom-chain example's test, which leave or follow with the washout's
//! crate (issue #23); then it goes, and with it cuegen-mpc's dependency on
//! kinematics-gen.

pub use kinematics_gen::RuntimeChain;
