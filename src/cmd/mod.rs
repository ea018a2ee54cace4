//! One module per subcommand.

pub mod bench;
pub mod compare_cueing;
pub mod compare_kinematics;
pub mod cue;
pub mod eval;
pub mod generate;
pub mod paper;
pub mod soak;
