//! The library behind the `cuegen` command-line tool: the computation of
//! every study it runs, callable from tests and other programs. Each study
//! is one module here ([`paper`], [`compare_kinematics`],
//! [`compare_cueing`], [`bench`], [`soak`], [`cue`], [`legs`], [`serve`],
//! [`replay`], `tune_washout` (feature `tune`)) and its presentation (flags, tables,
//! JSON, CSV, plots) is the binary's `cmd` module of the same stem. Chains
//! come from [`chain_source`] and controllers from
//! [`controller`], for every study alike.
//!
//! Features: `cli` (default) is the binary's (its flags and output,
//! `generate` with the code generator's Rust emission, `tune-washout`);
//! `tune` the washout's tuner alone. The C library links this crate
//! without them.
#![warn(missing_docs)]

pub mod bench;
pub mod chain_source;
pub mod compare_cueing;
pub mod compare_kinematics;
pub mod controller;
pub mod cue;
mod error;
pub mod false_cues;
pub mod forcing;
pub mod legs;
pub mod paper;
pub mod replay;
pub mod serve;
pub mod soak;
pub mod summary;
#[cfg(feature = "tune")]
pub mod tune_washout;

pub use error::Error;
