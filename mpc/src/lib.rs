//! Model-predictive motion cueing on generated kinematic chains, solved with
//! Clarabel or the stage-structured Riccati solver of `cuegen-qp`.
//!
//! [`Mpc`] plans the accelerations of every DoF of a [`Chain`] so that the
//! specific force and body rates at the driver's head (the CRP) follow a
//! reference, within the workspace limits; the classical washout baseline
//! (`cuegen-washout`) is a peer implementation. Both implement
//! [`MotionCueing`]: one step takes the state and the window of reference
//! rows ahead and gives a [`Command`] with its [`Status`]. [`Pipelined`]
//! runs the MPC a tick ahead in a worker thread, [`Previewed`] predicts
//! the reference ahead of the present, [`Park`] brings the platform to
//! neutral. The closed loop, the scenarios and the
//! metrics that judge a run are the studies' (`cuegen-studies`); the preset
//! chains' generated code is `cuegen-presets`.
//!
//! # Formulation
//!
//! Per DoF a double integrator `x = [q, qd]`, `u = qdd`, discretised
//! exactly (zero-order hold). The horizon of `N` steps of `dt` is grouped
//! into QP stages of one or more steps ([`Blocking`], move blocking on a
//! non-uniform grid): by default 1, 1, 2, 2, 4, 4, … steps, so 9
//! stages cover `N = 40`. Each stage is one exact step of its own
//! length with one input; the cost is an integral over time ([`Weights`]
//! are per second), so a stage counts with its length in seconds, against
//! the reference averaged over it, and one tuning cues the same at every
//! `dt`. The QP is sparse, with per stage the inputs, the linearised
//! outputs `y = [f_crp, ω]`, three false-rotation slacks, the state-bound
//! slacks and the next state as variables; dynamics
//! and the output linearisation `y_k = ȳ_k + J_k (w_k − w̄_k)` are
//! equalities, box limits two nonnegative rows each (hard on the inputs,
//! soft with an exact L1 penalty on positions and velocities, so that the
//! QP is feasible from every state), and the terminal stoppability condition
//! `qd_N² ≤ 2a (q_max − q_N)` (and the mirror) two 3-dimensional
//! second-order cones per DoF: exact continuous braking, convex, cheaper
//! than a polyhedral approximation and far less restrictive than
//! `qd_N = 0`. The cost is in [`Weights`]: tracking, washout, effort, the
//! jerk of the accelerations and the rate of the tracking error (the
//! smoothness terms: at 100 Hz without them the cues chatter when the
//! workspace runs out, docs/RESULTS.md). Tilt coordination comes from the
//! cost: a sustained specific force can only be rendered by roll and pitch,
//! and the false rotation `|ω − ω_ref|` about every axis is held below
//! [`Settings::false_rotation_limit`] by an exact (L1) penalty, so the MPC
//! does not buy specific force through the lever arm to the head with a
//! rotation the driver feels.
//!
//! With a hexapod geometry ([`Chain::legs`]) the QP also bounds the six
//! legs, linearised along the shifted plan each step: lengths, speeds and
//! accelerations at every node with one exact-penalty slack per node, and
//! the stoppability of every leg at the end of the horizon
//! ([`Settings::leg_rows`], on by default); with
//! [`HexapodLimits::Legs`] the legs replace the hexapod's position boxes.
//! On moog-class they take the safety fallbacks of every scenario from
//! 51–56 per run to none at 20 Hz, at 2–3 times the step time
//! (docs/RESULTS.md, "Hexapod legs in the MPC").
//!
//! The QP is built once (fixed sparsity pattern, explicit zeros kept) and
//! updated in place each step (`update_A`, `update_b`, `update_q`; `P` is
//! constant). A condensed variant (states eliminated, dense
//! `P = P_const + 2 MᵀWM` formed with faer) was measured in commit 4e1b009
//! and dropped: 15 / 71 / 539 ms per step for N = 20 / 40 / 80 against
//! 4.0 / 7.4 / 17 ms for the sparse QP (test hexapod, dt = 0.05 s, on a
//! shared, loaded 2-core Xeon), and 134 M vs 38 M instructions per step at
//! N = 20, 748 M vs 80 M at N = 40.
//!
//! # Safety
//!
//! A command is applied only if it is within the acceleration limits and
//! leaves the next state inside the position and velocity limits (also
//! between samples) and stoppable by the discrete braking law; otherwise
//! the shifted previous plan is used if it passes the same check, else full
//! braking, which from a stoppable state always passes. The QP bounds keep
//! margins of `a·dt²/4` so that solved plans pass the exact check. Every
//! fallback is reported in the [`Status`] and counted in [`Stats`].
//!
//! # Clarabel settings
//!
//! Presolve off (it would remove rows and block the updates), zeros kept,
//! QDLDL (faer's LDL took 12 % more instructions on these KKT systems),
//! equilibration on, iterative refinement off by default
//! ([`SettingsBuilder::iterative_refinement`]), tolerance 1e-7, at most 100
//! iterations; typically 8 to 12 per QP. A deadline is enforced through
//! Clarabel's termination callback.
//!
//! # Real time
//!
//! [`Pipelined`] runs the MPC one tick ahead in a worker thread, for the
//! state the current command leads to (exact, since the plant is the
//! double integrator it commands), so the solve has a whole tick and the
//! step only checks and hands over; [`Plan::sample`] gives the commanded
//! motion at any time between ticks for a faster servo loop.
//!
//! # Allocation
//!
//! `step` allocates nothing of its own; Clarabel 0.11.1's `solve` makes one
//! allocation (its timer map, rebuilt on every solve; no setting avoids it),
//! so a step allocates once per QP; `tests/it/no_alloc.rs` proves it.
//!
//! # A second solver
//!
//! OSQP (ADMM, the `osqp` crate) was measured as a second backend on the
//! same QP, warm-started from the shifted plan, polishing on, the terminal
//! cones as a polyhedral inner approximation, and removed: its p99 step
//! was 10–12 times Clarabel's at 20 Hz, and at 100 Hz it tracked worse and
//! chattered (docs/RESULTS.md, "Second solver").
//!
//! # Horizon, step and grid
//!
//! Tracking depends mostly on the preview `N·dt`, the step time on the
//! number of QP stages; the growing grid keeps the stages few (20 s runs of
//! the test hexapod; RMSE of f_x for a 1 m/s² step and of f_y for a
//! 2 m/s², 0.5 rad/s sine; washout 0.216 and 1.17; median step time on the
//! sine, on the 2-core machine with a soak run on the other core;
//! `cargo bench -p cuegen-mpc --bench horizon` prints this table):
//!
//! | dt (s) | N | grid (stages) | preview | step f_x | sine f_y | step (ms) |
//! |---|---|---|---|---|---|---|
//! | 0.05 | 20 | uniform (20) | 1 s | 0.089 | 0.82 | 4.16 |
//! | 0.05 | 20 | growing (7) | 1 s | 0.107 | 0.79 | 1.40 |
//! | 0.05 | 40 | uniform (40) | 2 s | 0.076 | 0.70 | 9.55 |
//! | 0.05 | 40 | growing (9) | 2 s | 0.079 | 0.68 | 1.75 |
//! | 0.05 | 60 | uniform (60) | 3 s | 0.075 | 0.61 | 14.71 |
//! | 0.05 | 60 | growing (10) | 3 s | 0.080 | 0.57 | 1.94 |
//! | 0.1 | 20 | uniform (20) | 2 s | 0.086 | 0.70 | 4.26 |
//! | 0.02 | 100 | uniform (100) | 2 s | 0.069 | 0.70 | 27.73 |
//! | 0.02 | 100 | growing (12) | 2 s | 0.071 | 0.68 | 3.36 |
//!
//! The default is dt = 0.05 s with N = 40 on the growing grid: a 2 s
//! preview at 20 Hz in 9 QP stages. A longer preview helps wherever the
//! future vehicle motion is known (4 s instead of 2 s cuts the urban
//! specific-force RMSE of the presets by 39–84 %, docs/RESULTS.md) at
//! almost the same step time; how far ahead the motion
//! is known is the application's choice, so the default stays at 2 s.
#![warn(missing_docs)]

mod backend;
mod chain;
mod check;
mod command;
mod config;
mod cueing;
mod error;
mod grid;
mod integrator;
mod leg_rows;
mod mpc;
mod objective;
mod park;
mod perceived_rows;
pub mod perception;
mod pipelined;
mod plan;
mod preview;
mod problem;
mod safety;
mod settings;
mod stage_problem;
mod state;
mod terminal;
#[cfg(test)]
mod test_model;
mod timing;
mod vestibular;
mod weight_name;
mod weights;

pub use chain::{Chain, HexapodLimits, LegLimits, LegOutputs, Legs, Limits};
pub use check::check_positive;
pub use command::{Command, FallbackAction, FallbackReason, Status};
pub use cuegen_runtime::Outputs;
pub use cueing::MotionCueing;
pub use error::Error;
pub use grid::Blocking;
pub use integrator::{position_range, step as integrate};
pub use mpc::{Mpc, Stats, StepTimes};
pub use park::Park;
pub use perception::{Perception, Thresholds, GRAVITY};
pub use pipelined::Pipelined;
pub use plan::{Plan, Sample};
pub use preview::{Preview, Previewed};
pub use qp::QpFailure;
pub use safety::{Envelope, QpBounds};
pub use settings::{CueObjective, Mode, Settings, SettingsBuilder, Solver};
pub use state::{State, MAX_DOF};
pub use timing::{
    check_dt, realtime_deadline, samples_per_tick, step_deadline, DT_RANGE,
    REALTIME_DEADLINE_FRACTION,
};
pub use vestibular::{Canal, Otolith, Vestibular};
pub use weight_name::{UnknownWeight, Weight};
pub use weights::Weights;
