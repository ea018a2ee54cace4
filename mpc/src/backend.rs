//! The QP of one step with the solver of [`Settings::solver`]: Clarabel on
//! the sparse form ([`crate::problem`]) or the Riccati solver on the stage
//! form ([`crate::stage_problem`]), behind one set of calls.

use std::time::{Duration, Instant};

use cuegen_runtime::Legs;
use qp::Outcome;

use crate::error::Error;
use crate::grid::TimeGrid;
use crate::objective::Objective;
use crate::plan::Trajectory;
use crate::problem::Problem;
use crate::safety::Envelope;
use crate::settings::{Settings, Solver};
use crate::stage_problem::StageProblem;
use crate::state::State;

/// The MPC's QP and its solver.
pub(crate) enum Backend {
    Clarabel(Box<Problem>),
    Riccati(Box<StageProblem>),
}

impl Backend {
    /// Builds the QP for `settings.solver()` (arguments as
    /// [`Problem::new`]).
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        settings: &Settings,
        grid: &TimeGrid,
        envelope: &Envelope,
        objective: &Objective,
        jac_rows: &[usize],
        jac_cols: &[usize],
        y0: &[f64; 6],
        jac: &[f64],
        legs: Option<&dyn Legs>,
    ) -> Result<Self, Error> {
        Ok(match settings.solver() {
            Solver::Clarabel => Backend::Clarabel(Box::new(Problem::new(
                settings, grid, envelope, objective, jac_rows, jac_cols, y0, jac, legs,
            )?)),
            Solver::Riccati => Backend::Riccati(Box::new(StageProblem::new(
                settings, grid, envelope, objective, jac_rows, jac_cols, y0, jac, legs,
            )?)),
        })
    }

    /// Linearises the leg rows along `traj`.
    pub fn set_legs(&mut self, legs: &dyn Legs, traj: &Trajectory) {
        match self {
            Backend::Clarabel(p) => p.set_legs(legs, traj),
            Backend::Riccati(p) => p.set_legs(legs, traj),
        }
    }

    /// Sets the initial state.
    pub fn set_initial_state(&mut self, x0: &State) {
        match self {
            Backend::Clarabel(p) => p.set_initial_state(x0),
            Backend::Riccati(p) => p.set_initial_state(x0),
        }
    }

    /// Linearises stage `k` about `traj` (see [`Problem::set_stage`]).
    pub fn set_stage(
        &mut self,
        k: usize,
        ybar: &[f64; 6],
        jac: &[f64],
        traj: &Trajectory,
        x0: &State,
    ) {
        match self {
            Backend::Clarabel(p) => p.set_stage(k, ybar, jac, traj, x0),
            Backend::Riccati(p) => p.set_stage(k, ybar, jac, traj),
        }
    }

    /// Sets the references and the last tracking error.
    pub fn set_references(&mut self, refs: &[[f64; 6]], e_prev: &[f64; 6]) {
        match self {
            Backend::Clarabel(p) => p.set_references(refs, e_prev),
            Backend::Riccati(p) => p.set_references(refs, e_prev),
        }
    }

    /// Advances the vestibular states of the perceived objective.
    pub fn advance_perception(&mut self, y: &[f64; 6], r: &[f64; 6], again: bool) {
        match self {
            Backend::Clarabel(p) => p.advance_perception(y, r, again),
            Backend::Riccati(p) => p.advance_perception(y, r, again),
        }
    }

    /// Resets the vestibular states.
    pub fn reset_perception(&mut self) {
        match self {
            Backend::Clarabel(p) => p.reset_perception(),
            Backend::Riccati(p) => p.reset_perception(),
        }
    }

    /// Sets the last applied command.
    pub fn set_previous_input(&mut self, u_prev: &[f64]) {
        match self {
            Backend::Clarabel(p) => p.set_previous_input(u_prev),
            Backend::Riccati(p) => p.set_previous_input(u_prev),
        }
    }

    /// Arms the deadline of the coming solves.
    pub fn arm_deadline(&mut self, at: Instant) {
        match self {
            Backend::Clarabel(p) => p.arm_deadline(at),
            Backend::Riccati(p) => p.arm_deadline(at),
        }
    }

    /// Solves; the outcome and the solver's iterations.
    pub fn solve(&mut self) -> (Outcome, u32) {
        match self {
            Backend::Clarabel(p) => p.solve(),
            Backend::Riccati(p) => p.solve(),
        }
    }

    /// Durations of the last update and solve.
    pub fn last_times(&self) -> (Duration, Duration) {
        match self {
            Backend::Clarabel(p) => p.last_times(),
            Backend::Riccati(p) => p.last_times(),
        }
    }

    /// Copies the solved inputs into `traj`.
    pub fn read_inputs(&self, traj: &mut Trajectory) {
        match self {
            Backend::Clarabel(p) => p.read_inputs(traj),
            Backend::Riccati(p) => p.read_inputs(traj),
        }
    }
}
