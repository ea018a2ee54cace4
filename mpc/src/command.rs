//! The output of one controller step: accelerations and a status.

use crate::state::MAX_DOF;
use qp::QpFailure;

/// Accelerations `qdd` to apply for one step, with how they were obtained.
///
/// `qdd` always lies within the chain's acceleration limits and, from a
/// state inside the safe set, keeps the state inside it (see
/// [`crate::Mpc`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Command {
    qdd: [f64; MAX_DOF],
    dof: usize,
    status: Status,
    qp_solves: u32,
    solver_iterations: u32,
}

impl Command {
    /// The command `qdd` (one per DoF, at most [`MAX_DOF`]) with `status`,
    /// after `qp_solves` QPs and `solver_iterations` iterations (0 for a
    /// controller without a solver). A [`crate::MotionCueing`]
    /// implementation builds its commands with it and keeps the type's
    /// promise: within the limits, inside the safe set
    /// ([`crate::Envelope`]).
    pub fn new(qdd: &[f64], status: Status, qp_solves: u32, solver_iterations: u32) -> Self {
        let mut c = Command {
            qdd: [0.0; MAX_DOF],
            dof: qdd.len(),
            status,
            qp_solves,
            solver_iterations,
        };
        c.qdd[..qdd.len()].copy_from_slice(qdd);
        c
    }

    /// The answer to a state of `got` DoF for a controller of `expected`
    /// (park, the washout): zero accelerations of `expected` DoF, a
    /// [`FallbackReason::StateDimension`] fallback with
    /// [`FallbackAction::Zero`].
    pub fn wrong_dof(expected: usize, got: usize) -> Self {
        let status = Status::Fallback {
            reason: FallbackReason::StateDimension { expected, got },
            action: FallbackAction::Zero,
        };
        Command::new(&[0.0; MAX_DOF][..expected], status, 0, 0)
    }

    /// Commanded accelerations, one per DoF (m/s², rad/s²).
    pub fn qdd(&self) -> &[f64] {
        &self.qdd[..self.dof]
    }

    /// How the command was obtained.
    pub fn status(&self) -> Status {
        self.status
    }

    /// QPs solved in this step (1 in RTI and LTI, up to the SQP limit).
    pub fn qp_solves(&self) -> u32 {
        self.qp_solves
    }

    /// Solver iterations summed over this step's QPs.
    pub fn solver_iterations(&self) -> u32 {
        self.solver_iterations
    }
}

/// Outcome of a step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Status {
    /// The planned command was applied (for the washout filter: the filter's
    /// command).
    Solved,
    /// Clarabel reached only its reduced tolerances; the plan passed the
    /// safety check and was applied.
    ReducedAccuracy,
    /// The plan could not be used; a safe substitute was applied.
    Fallback {
        /// Why the plan was not used.
        reason: FallbackReason,
        /// What was applied instead.
        action: FallbackAction,
    },
}

impl Status {
    /// `true` for [`Status::Fallback`].
    pub fn is_fallback(&self) -> bool {
        matches!(self, Status::Fallback { .. })
    }
}

/// Why a step fell back.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum FallbackReason {
    /// Clarabel did not solve the QP.
    SolverFailed(QpFailure),
    /// The deadline passed before a QP was solved.
    DeadlineMiss,
    /// Reference sample `sample` (a row of the window) has a NaN or infinite
    /// entry; the whole window is rejected.
    NonFiniteReference {
        /// Row index in the reference window.
        sample: usize,
    },
    /// The reference window has no rows.
    EmptyReference,
    /// The state has the wrong number of DoF.
    StateDimension {
        /// DoF of the chain.
        expected: usize,
        /// DoF of the state.
        got: usize,
    },
    /// The planned (or filter) command would leave the safe set.
    UnsafeCommand,
}

impl FallbackReason {
    /// The reason's number in the doors' interfaces, 1 to 6: the
    /// `fallback` field of a live command packet (docs/PROTOCOL.md) and the
    /// C library's `cuegen_fallback` (0 there means no fallback). A reason
    /// added later gets the next number here, once for both.
    ///
    /// # Example
    ///
    /// ```
    /// use mpc::FallbackReason;
    /// assert_eq!(FallbackReason::DeadlineMiss.code(), 2);
    /// assert_eq!(FallbackReason::UnsafeCommand.code(), 6);
    /// ```
    pub fn code(&self) -> u16 {
        match self {
            FallbackReason::SolverFailed(_) => 1,
            FallbackReason::DeadlineMiss => 2,
            FallbackReason::NonFiniteReference { .. } => 3,
            FallbackReason::EmptyReference => 4,
            FallbackReason::StateDimension { .. } => 5,
            FallbackReason::UnsafeCommand => 6,
        }
    }
}

/// The safe substitute applied on a fallback.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum FallbackAction {
    /// The next input of the previous plan (it passed the safety check, or,
    /// with a wrong-sized state, could not be checked).
    PreviousPlan,
    /// Full deceleration of every DoF toward rest, within the limits.
    Brake,
    /// Zero acceleration (wrong-sized state and no previous plan).
    Zero,
}
