//! The interface shared by the MPC and the washout baseline.

use crate::command::Command;
use crate::state::State;

/// A motion-cueing algorithm stepped at a fixed `dt`: measured state and
/// reference window in, accelerations out (see [`crate::Mpc::step`] for the
/// window convention).
pub trait MotionCueing {
    /// Step length in s.
    fn dt(&self) -> f64;
    /// One control step.
    fn step(&mut self, state: &State, reference: &[[f64; 6]]) -> Command;
}
