//! The library behind the `cuegen` command-line tool: the reproductions and
//! studies it runs, callable from tests and other programs.
#![warn(missing_docs)]

pub mod compare;
pub mod cue;
pub mod cueing_comparison;
pub mod false_cues;
pub mod forcing;
pub mod paper;
pub mod rng;
pub mod soak;
