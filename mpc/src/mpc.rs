//! The MPC: shift, linearise, update the QP in place, solve, check, apply.

use std::time::{Duration, Instant};

use crate::backend::Backend;
use crate::chain::{Chain, HexapodLimits, Legs};
use crate::command::{Command, FallbackAction, FallbackReason, Status};
use crate::cueing::MotionCueing;
use crate::error::Error;
use crate::grid::TimeGrid;
use crate::leg_rows::{self, LegBounds};
use crate::objective::Objective;
use crate::plan::{Plan, Trajectory};
use crate::safety::Envelope;
use crate::settings::{Mode, Settings};
use crate::state::{State, MAX_DOF};
use qp::Outcome as QpOutcome;

/// Backtracking steps of the SQP line search.
const LINE_SEARCH_STEPS: usize = 4;

/// Counters since construction (or [`Mpc::reset`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stats {
    /// Steps taken.
    pub steps: u64,
    /// Steps that fell back (see [`Status::Fallback`]).
    pub fallbacks: u64,
    /// QPs solved.
    pub qp_solves: u64,
    /// Clarabel's interior-point iterations over all QPs.
    pub solver_iterations: u64,
}

/// Where the time of the last [`Mpc::step`] went (summed over its QPs).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct StepTimes {
    /// Linearising the chain along the plan and writing it into the QP.
    pub linearise: Duration,
    /// Pushing the new QP data into Clarabel (`update_A/b/q`).
    pub qp_update: Duration,
    /// The solver's `solve`.
    pub solve: Duration,
}

/// Model-predictive motion cueing on a [`Chain`].
///
/// Each [`Mpc::step`] shifts the previous plan by one step, rolls it out
/// from the measured state (the linearisation trajectory), linearises the
/// outputs `y = [f_crp, ω]` along it with the chain's sparse Jacobian,
/// writes the Jacobian and offsets into the fixed-pattern QP (see the
/// crate docs for the formulation), solves it with Clarabel and applies
/// the first input if it is admissible (within the acceleration limits and
/// keeping the next state stoppable inside the position and velocity
/// limits). Otherwise it falls back to the next input of the shifted
/// previous plan if that is admissible, else to full braking, and counts
/// the fallback. From a stoppable state braking is always admissible, so
/// the motion system never leaves its limits.
///
/// The reference window holds rows `[f_x, f_y, f_z, ω_x, ω_y, ω_z]` at the
/// driver's head (body frame; m/s², rad/s) sampled at `dt`, row 0 being the
/// current sample. Rows beyond `N` are ignored; with fewer than `N` rows the
/// last row is held for the rest of the horizon. An empty window or one
/// whose first `min(len, N)` rows contain a non-finite value is rejected:
/// the step falls back with [`FallbackReason::EmptyReference`] or
/// [`FallbackReason::NonFiniteReference`] naming the first bad row.
///
/// `step` does not allocate (after `new`) apart from what the solver
/// allocates internally; see the crate docs.
///
/// # Example
///
/// ```
/// # use mpc::{Chain, Limits};
/// # struct Point(Limits);
/// # impl Chain for Point {
/// #     fn dof(&self) -> usize { 1 }
/// #     fn dof_names(&self) -> &[&str] { &["x"] }
/// #     fn limits(&self) -> &Limits { &self.0 }
/// #     fn jacobian_rows(&self) -> &[usize] { &[0] }
/// #     fn jacobian_cols(&self) -> &[usize] { &[2] }
/// #     fn eval(&self, _: &[f64], _: &[f64], a: &[f64], y: &mut [f64; 6]) { *y = [a[0], 0.0, 9.81, 0.0, 0.0, 0.0]; }
/// #     fn eval_with_jacobian(&self, q: &[f64], v: &[f64], a: &[f64], y: &mut [f64; 6], j: &mut [f64]) { self.eval(q, v, a, y); j[0] = 1.0; }
/// # }
/// # let limits = Limits { q_min: vec![-0.5], q_max: vec![0.5], qd_min: vec![-1.0], qd_max: vec![1.0], qdd_min: vec![-5.0], qdd_max: vec![5.0] };
/// use mpc::{Mpc, Settings, State, Status};
/// let mut mpc = Mpc::new(Point(limits), Settings::default()).unwrap();
/// let reference = [[0.5, 0.0, 9.81, 0.0, 0.0, 0.0]];
/// let cmd = mpc.step(&State::neutral(1).unwrap(), &reference);
/// assert_eq!(cmd.status(), Status::Solved);
/// assert!(cmd.qdd()[0] > 0.0 && cmd.qdd()[0] <= 5.0);
/// ```
pub struct Mpc<C: Chain> {
    chain: C,
    settings: Settings,
    envelope: Envelope,
    objective: Objective,
    problem: Backend,
    grid: TimeGrid,
    /// Fixed linearisation of [`Mode::Lti`].
    lti: Option<Lti>,
    /// The QP's leg bounds, with leg rows (for the nonlinear cost).
    leg_bounds: Option<LegBounds>,
    /// The last accepted plan, shifted once per step since.
    plan: Trajectory,
    /// Leading inputs of `plan` that were planned (not padding).
    plan_valid: usize,
    /// Command applied before `plan` was made.
    plan_prev: [f64; MAX_DOF],
    /// Tracking error `y − r` left before `plan` was made.
    plan_e_prev: [f64; 6],
    lin: Trajectory,
    trial: Trajectory,
    best: Trajectory,
    refs: Vec<[f64; 6]>,
    outputs: Vec<[f64; 6]>,
    jac: Vec<f64>,
    qdd_scale: [f64; MAX_DOF],
    u_prev: [f64; MAX_DOF],
    /// Tracking error `y − r` of the last command (at the step's state,
    /// against the step's first reference sample), for the error rate.
    e_prev: [f64; 6],
    /// First sample of the last valid reference window.
    r_now: [f64; 6],
    stats: Stats,
    times: StepTimes,
}

struct Lti {
    y0: [f64; 6],
    jac: Vec<f64>,
    rest: Trajectory,
}

/// Accepted optimiser result.
struct Optimum {
    reduced: bool,
}

impl<C: Chain> Mpc<C> {
    /// Validates the chain (limits, Jacobian pattern, MRP sibling for
    /// [`Mode::Mrp`]) and builds the QP.
    pub fn new(chain: C, settings: Settings) -> Result<Self, Error> {
        let n = chain.dof();
        if chain.dof_names().len() != n {
            return Err(Error::DimensionMismatch {
                what: "dof_names",
                expected: n,
                got: chain.dof_names().len(),
            });
        }
        // Also rejects more than MAX_DOF DoF.
        let envelope = Envelope::new(chain.limits(), chain.dof_names(), settings.dt())?
            .with_legs(chain.legs());
        if let Some(legs) = chain.legs() {
            validate_leg_pattern(legs, n)?;
            if legs.hexapod_limits() == HexapodLimits::Legs && !settings.leg_rows() {
                return Err(Error::InvalidSetting {
                    field: "leg_rows",
                    value: 0.0,
                    reason: "a chain in HexapodLimits::Legs has no position boxes on its hexapod: the QP needs the leg rows",
                });
            }
        }
        let qp_legs = chain.legs().filter(|_| settings.leg_rows());
        if settings.mode() == Mode::Mrp {
            let mrp = chain.mrp().ok_or(Error::MrpUnavailable)?;
            if mrp.dof() != n {
                return Err(Error::MrpMismatch { what: "dof" });
            }
            if mrp.dof_names() != chain.dof_names() {
                return Err(Error::MrpMismatch { what: "dof_names" });
            }
            if mrp.limits() != chain.limits() {
                return Err(Error::MrpMismatch { what: "limits" });
            }
        }
        let model = model_of(&chain, settings.mode());
        validate_pattern(model)?;
        let objective = Objective::new(&settings, &envelope);
        let grid = TimeGrid::new(settings.blocks(), settings.dt());
        let zeros = [0.0; MAX_DOF];
        let mut y0 = [0.0; 6];
        let mut jac = vec![0.0; model.jacobian_rows().len()];
        model.eval_with_jacobian(&zeros[..n], &zeros[..n], &zeros[..n], &mut y0, &mut jac);
        let problem = Backend::new(
            &settings,
            &grid,
            &envelope,
            &objective,
            model.jacobian_rows(),
            model.jacobian_cols(),
            &y0,
            &jac,
            qp_legs,
        )?;
        let leg_bounds = qp_legs.map(|legs| LegBounds::new(legs.leg_limits(), settings.dt()));
        let stages = grid.stages();
        let lti = (settings.mode() == Mode::Lti).then(|| Lti {
            y0,
            jac: jac.clone(),
            rest: Trajectory::new(n, stages),
        });
        let mut qdd_scale = [1.0; MAX_DOF];
        for (i, s) in qdd_scale.iter_mut().enumerate().take(n) {
            *s = envelope.half_ranges(i).2;
        }
        Ok(Mpc {
            chain,
            envelope,
            objective,
            problem,
            grid,
            lti,
            leg_bounds,
            plan: Trajectory::new(n, stages),
            plan_valid: 0,
            plan_prev: [0.0; MAX_DOF],
            plan_e_prev: [0.0; 6],
            lin: Trajectory::new(n, stages),
            trial: Trajectory::new(n, stages),
            best: Trajectory::new(n, stages),
            refs: vec![[0.0; 6]; stages],
            outputs: vec![[0.0; 6]; stages],
            jac,
            qdd_scale,
            u_prev: [0.0; MAX_DOF],
            e_prev: [0.0; 6],
            r_now: y0,
            stats: Stats::default(),
            times: StepTimes::default(),
            settings,
        })
    }

    /// Where the time of the last step went.
    pub fn last_step_times(&self) -> StepTimes {
        self.times
    }

    /// The settings.
    pub fn settings(&self) -> &Settings {
        &self.settings
    }

    /// The chain.
    pub fn chain(&self) -> &C {
        &self.chain
    }

    /// Counters.
    pub fn stats(&self) -> Stats {
        self.stats
    }

    /// The current plan.
    pub fn plan(&self) -> Plan<'_> {
        Plan::new(&self.plan, &self.grid)
    }

    /// Forgets the plan, the last command and the counters.
    pub fn reset(&mut self) {
        let (n, stages) = (self.envelope.dof(), self.grid.stages());
        self.plan = Trajectory::new(n, stages);
        self.plan_valid = 0;
        self.plan_prev = [0.0; MAX_DOF];
        self.plan_e_prev = [0.0; 6];
        self.u_prev = [0.0; MAX_DOF];
        self.e_prev = [0.0; 6];
        self.problem.reset_perception();
        self.stats = Stats::default();
    }

    /// The MPC cost (see [`crate::Weights`]) of the current plan against
    /// `reference` (a window as for [`Mpc::step`]), evaluated on the
    /// nonlinear model chain (the MRP chain in [`Mode::Mrp`]). Diagnostic;
    /// it may allocate. Returns NaN for an empty or non-finite window.
    /// With [`crate::CueObjective::Perceived`] it holds no tracking term
    /// (the perceived one lives in the QP's vestibular states only).
    pub fn plan_cost(&self, reference: &[[f64; 6]]) -> f64 {
        let mut refs = vec![[0.0; 6]; self.grid.stages()];
        if fill_window(&mut refs, reference, &self.grid, self.settings.horizon()).is_err() {
            return f64::NAN;
        }
        let mut outputs = vec![[0.0; 6]; self.grid.stages()];
        let model = model_of(&self.chain, self.settings.mode());
        let n = self.envelope.dof();
        plan_cost(
            model,
            self.chain.legs().zip(self.leg_bounds.as_ref()),
            &self.objective,
            &self.plan,
            &self.grid,
            &mut outputs,
            &refs,
            (&self.plan_prev[..n], &self.plan_e_prev),
        )
    }

    /// One control step from the measured `state` (see the type docs).
    pub fn step(&mut self, state: &State, reference: &[[f64; 6]]) -> Command {
        let start = Instant::now();
        self.times = StepTimes::default();
        let n = self.envelope.dof();
        self.stats.steps += 1;
        self.plan.shift(&self.grid);
        self.plan_valid = self.plan_valid.saturating_sub(1);
        if state.dof() != n {
            return self.blind_fallback(FallbackReason::StateDimension {
                expected: n,
                got: state.dof(),
            });
        }
        self.plan.rollout(state, &self.grid);
        if let Err(reason) = fill_window(
            &mut self.refs,
            reference,
            &self.grid,
            self.settings.horizon(),
        ) {
            return self.fallback(state, reason, 0, 0);
        }
        if let Some(budget) = self.settings.deadline() {
            self.problem.arm_deadline(start + budget);
        }
        self.problem.set_initial_state(state);
        self.problem.set_previous_input(&self.u_prev[..n]);
        self.r_now = reference[0];
        self.problem.set_references(&self.refs, &self.e_prev);
        let (result, solves, iterations) = self.optimise(state, start);
        let reduced = match result {
            Ok(Optimum { reduced }) => reduced,
            Err(reason) => return self.fallback(state, reason, solves, iterations),
        };
        let mut u = [0.0; MAX_DOF];
        u[..n].copy_from_slice(self.best.qdd(0));
        self.envelope.clamp(&mut u[..n]);
        if !self.envelope.is_safe(self.chain.legs(), state, &u[..n]) {
            return self.fallback(state, FallbackReason::UnsafeCommand, solves, iterations);
        }
        std::mem::swap(&mut self.plan, &mut self.best);
        self.plan_valid = self.settings.horizon();
        self.plan_prev = self.u_prev;
        self.plan_e_prev = self.e_prev;
        let status = if reduced {
            Status::ReducedAccuracy
        } else {
            Status::Solved
        };
        self.apply(state, &u[..n], status, solves, iterations)
    }

    /// Solves one QP (RTI, LTI, MRP) into `self.best`, or iterates (SQP).
    ///
    /// SQP starts from the RTI plan; each further QP solution gives a
    /// direction from the current iterate, and a backtracking line search
    /// on the nonlinear cost (steps 1, 1/2, 1/4, 1/8) takes the first step
    /// that lowers it, so the cost never rises above the RTI plan's. The
    /// constraints are linear in the inputs (dynamics, boxes) or convex and
    /// independent of the linearisation (terminal cones), so a blend of
    /// feasible plans is feasible. Full steps alone can cycle.
    fn optimise(
        &mut self,
        state: &State,
        start: Instant,
    ) -> (Result<Optimum, FallbackReason>, u32, u32) {
        let mode = self.settings.mode();
        let max_qps = if mode == Mode::Sqp {
            self.settings.sqp_max_iterations()
        } else {
            1
        };
        self.lin.copy_from(&self.plan);
        let (mut solves, mut iterations) = (0, 0);
        let mut result = Err(FallbackReason::DeadlineMiss);
        let mut cost = f64::INFINITY;
        while solves < max_qps {
            let t = Instant::now();
            self.linearise(state);
            self.times.linearise += t.elapsed();
            let (outcome, its) = self.problem.solve();
            let (update, solve) = self.problem.last_times();
            self.times.qp_update += update;
            self.times.solve += solve;
            solves += 1;
            iterations += its;
            let reduced = match outcome {
                QpOutcome::Solved => false,
                QpOutcome::Reduced => true,
                QpOutcome::Deadline => break,
                QpOutcome::Failed(f) => {
                    if result.is_err() {
                        result = Err(FallbackReason::SolverFailed(f));
                    }
                    break;
                }
            };
            self.problem.read_inputs(&mut self.trial);
            let mut change = f64::INFINITY;
            if result.is_err() {
                self.trial.rollout(state, &self.grid);
                std::mem::swap(&mut self.best, &mut self.trial);
                result = Ok(Optimum { reduced });
                if mode != Mode::Sqp {
                    break;
                }
                cost = self.cost_of_best();
            } else {
                let (mut alpha, mut accepted, before) = (1.0, false, cost);
                for _ in 0..LINE_SEARCH_STEPS {
                    self.best.blend(&self.lin, &self.trial, alpha);
                    self.best.rollout(state, &self.grid);
                    let c = self.cost_of_best();
                    if c < cost {
                        cost = c;
                        accepted = true;
                        break;
                    }
                    alpha *= 0.5;
                }
                if !accepted {
                    self.best.copy_from(&self.lin);
                    break;
                }
                let step = alpha * self.trial.max_input_change(&self.lin, &self.qdd_scale);
                change = step.min((before - cost) / before.max(f64::MIN_POSITIVE));
                result = Ok(Optimum { reduced });
            }
            self.lin.copy_from(&self.best);
            let late = self
                .settings
                .deadline()
                .is_some_and(|budget| start.elapsed() >= budget);
            if change < self.settings.sqp_tolerance() || late {
                break;
            }
        }
        (result, solves, iterations)
    }

    /// Nonlinear cost of `self.best`.
    fn cost_of_best(&mut self) -> f64 {
        let n = self.envelope.dof();
        let legs = self.chain.legs().zip(self.leg_bounds.as_ref());
        plan_cost(
            model_of(&self.chain, self.settings.mode()),
            legs,
            &self.objective,
            &self.best,
            &self.grid,
            &mut self.outputs,
            &self.refs,
            (&self.u_prev[..n], &self.e_prev),
        )
    }

    /// Writes the linearisation of every stage along `self.lin` (or the
    /// fixed one of LTI) into the QP.
    fn linearise(&mut self, state: &State) {
        if let Some(lti) = &self.lti {
            // A and the offsets of later stages are fixed; stage 0 carries x0.
            self.problem
                .set_stage(0, &lti.y0, &lti.jac, &lti.rest, state);
            return;
        }
        let model = model_of(&self.chain, self.settings.mode());
        for k in 0..self.grid.stages() {
            let mut y = [0.0; 6];
            model.eval_with_jacobian(
                self.lin.q(k),
                self.lin.qd(k),
                self.lin.qdd(k),
                &mut y,
                &mut self.jac,
            );
            self.problem.set_stage(k, &y, &self.jac, &self.lin, state);
        }
        if let Some(legs) = self.chain.legs().filter(|_| self.leg_bounds.is_some()) {
            self.problem.set_legs(legs, &self.lin);
        }
    }

    fn fallback(
        &mut self,
        state: &State,
        reason: FallbackReason,
        solves: u32,
        iterations: u32,
    ) -> Command {
        let n = self.envelope.dof();
        let previous = (self.plan_valid > 0).then(|| self.plan.qdd(0));
        let (u, action) = self.substitute(state, previous);
        self.stats.fallbacks += 1;
        self.apply(
            state,
            &u[..n],
            Status::Fallback { reason, action },
            solves,
            iterations,
        )
    }

    /// The safe substitute for a command from `state`: `previous` (the
    /// previous plan's input) if it passes the safety check, else braking,
    /// which from a state inside the safe set always does.
    pub(crate) fn substitute(
        &self,
        state: &State,
        previous: Option<&[f64]>,
    ) -> ([f64; MAX_DOF], FallbackAction) {
        let n = self.envelope.dof();
        let mut u = [0.0; MAX_DOF];
        match previous {
            Some(p) if self.envelope.is_safe(self.chain.legs(), state, p) => {
                u[..n].copy_from_slice(p);
                (u, FallbackAction::PreviousPlan)
            }
            _ => {
                self.envelope.brake(state, &mut u[..n]);
                (u, FallbackAction::Brake)
            }
        }
    }

    /// Fallback without a usable state: the previous plan unchecked, or zero.
    fn blind_fallback(&mut self, reason: FallbackReason) -> Command {
        let n = self.envelope.dof();
        let mut u = [0.0; MAX_DOF];
        let action = if self.plan_valid > 0 {
            u[..n].copy_from_slice(self.plan.qdd(0));
            FallbackAction::PreviousPlan
        } else {
            FallbackAction::Zero
        };
        self.stats.fallbacks += 1;
        self.finish(&u[..n], Status::Fallback { reason, action }, 0, 0)
    }

    /// Records that `u` was applied from `state` (the last step's state):
    /// the first input of the plan (so [`Plan::sample`] follows what is
    /// applied), the last command and the tracking error it leaves, for
    /// the jerk and error-rate terms of the next step, and the vestibular
    /// states of the perceived objective. `again`: `u` replaces the command
    /// the last step applied (the pipelined worker's substitute), whose
    /// record it overwrites.
    pub(crate) fn applied(&mut self, state: &State, u: &[f64], again: bool) {
        self.plan.qdd_mut(0).copy_from_slice(u);
        self.plan.rollout(state, &self.grid);
        let mut y = [0.0; 6];
        model_of(&self.chain, self.settings.mode()).eval(state.q(), state.qd(), u, &mut y);
        for (e, (y, r)) in self.e_prev.iter_mut().zip(y.iter().zip(&self.r_now)) {
            *e = y - r;
        }
        self.problem.advance_perception(&y, &self.r_now, again);
        self.u_prev[..u.len()].copy_from_slice(u);
    }

    /// [`Mpc::applied`], then the command.
    fn apply(
        &mut self,
        state: &State,
        u: &[f64],
        status: Status,
        solves: u32,
        iterations: u32,
    ) -> Command {
        self.applied(state, u, false);
        self.finish(u, status, solves, iterations)
    }

    fn finish(&mut self, u: &[f64], status: Status, solves: u32, iterations: u32) -> Command {
        self.u_prev[..u.len()].copy_from_slice(u);
        self.stats.qp_solves += u64::from(solves);
        self.stats.solver_iterations += u64::from(iterations);
        Command::new(u, status, solves, iterations)
    }
}

impl<C: Chain> MotionCueing for Mpc<C> {
    fn dt(&self) -> f64 {
        self.settings.dt()
    }

    fn step(&mut self, state: &State, reference: &[[f64; 6]]) -> Command {
        Mpc::step(self, state, reference)
    }
}

/// The chain the MPC plans on: the MRP sibling in [`Mode::Mrp`] (checked
/// to exist in [`Mpc::new`]), else the chain itself.
fn model_of<C: Chain>(chain: &C, mode: Mode) -> &dyn Chain {
    match (mode, chain.mrp()) {
        (Mode::Mrp, Some(mrp)) => mrp,
        _ => chain,
    }
}

/// Nonlinear cost of `traj` on `model` after the command `u_prev` that
/// left the tracking error `e_prev`, using `outputs` as scratch; with leg
/// rows, plus the exact penalty of the legs.
#[allow(clippy::too_many_arguments)]
fn plan_cost(
    model: &dyn Chain,
    legs: Option<(&dyn Legs, &LegBounds)>,
    objective: &Objective,
    traj: &Trajectory,
    grid: &TimeGrid,
    outputs: &mut [[f64; 6]],
    refs: &[[f64; 6]],
    (u_prev, e_prev): (&[f64], &[f64; 6]),
) -> f64 {
    for (k, y) in outputs.iter_mut().enumerate() {
        model.eval(traj.q(k), traj.qd(k), traj.qdd(k), y);
    }
    objective.evaluate(traj, grid, outputs, refs, u_prev, e_prev)
        + legs.map_or(0.0, |(legs, bounds)| {
            leg_rows::penalty(legs, bounds, traj, grid.stages())
        })
}

/// Averages the first `horizon` rows (steps) of `reference` over each
/// stage of `grid` into `refs` (the cost of a stage stands for all its
/// steps), holding the last row; every used row must be finite.
fn fill_window(
    refs: &mut [[f64; 6]],
    reference: &[[f64; 6]],
    grid: &TimeGrid,
    horizon: usize,
) -> Result<(), FallbackReason> {
    let used = reference.len().min(horizon);
    if used == 0 {
        return Err(FallbackReason::EmptyReference);
    }
    if let Some(sample) = reference[..used]
        .iter()
        .position(|row| row.iter().any(|x| !x.is_finite()))
    {
        return Err(FallbackReason::NonFiniteReference { sample });
    }
    for (k, r) in refs.iter_mut().enumerate() {
        let (from, to) = (grid.step_of(k), grid.step_of(k + 1));
        *r = [0.0; 6];
        for step in from..to {
            let row = &reference[step.min(used - 1)];
            for c in 0..6 {
                r[c] += row[c];
            }
        }
        for x in r.iter_mut() {
            *x /= (to - from) as f64;
        }
    }
    Ok(())
}

/// Checks that the leg Jacobian pattern lies in `6 × n` without repeats.
fn validate_leg_pattern(legs: &dyn Legs, n: usize) -> Result<(), Error> {
    let (rows, cols) = (legs.leg_jacobian_rows(), legs.leg_jacobian_cols());
    if rows.len() != cols.len() {
        return Err(Error::DimensionMismatch {
            what: "leg_jacobian_cols",
            expected: rows.len(),
            got: cols.len(),
        });
    }
    let mut seen = vec![false; 6 * n];
    for (index, (&row, &col)) in rows.iter().zip(cols).enumerate() {
        if row >= 6 || col >= n || std::mem::replace(&mut seen[row * n + col], true) {
            return Err(Error::InvalidLegPattern {
                index,
                row,
                col,
                cols: n,
            });
        }
    }
    Ok(())
}

fn validate_pattern(chain: &dyn Chain) -> Result<(), Error> {
    let (rows, cols) = (chain.jacobian_rows(), chain.jacobian_cols());
    let ncols = 3 * chain.dof();
    if rows.len() != cols.len() {
        return Err(Error::DimensionMismatch {
            what: "jacobian_cols",
            expected: rows.len(),
            got: cols.len(),
        });
    }
    let mut seen = vec![false; 6 * ncols];
    for (index, (&row, &col)) in rows.iter().zip(cols).enumerate() {
        if row >= 6 || col >= ncols || std::mem::replace(&mut seen[row * ncols + col], true) {
            return Err(Error::InvalidJacobianPattern {
                index,
                row,
                col,
                cols: ncols,
            });
        }
    }
    Ok(())
}
