//! The classical washout filter with tilt coordination, the baseline that
//! motion-cueing studies compare against: [`Washout`] implements
//! [`mpc::MotionCueing`], a peer of the MPC, with [`WashoutSettings`] and
//! their `[washout]` table. Its tuner is the studies' (`studies::tune_washout`).
#![warn(missing_docs)]

mod legs;
mod washout;

pub use cuegen_runtime::{HexapodJoints, Layout};
pub use washout::{Washout, WashoutSettings, WashoutSettingsBuilder};
