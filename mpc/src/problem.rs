//! The sparse QP of the MPC, built once with a fixed sparsity pattern and
//! updated in place each step.
//!
//! Stages `k = 0..M` are those of the [`TimeGrid`], of `h_k` seconds
//! each. Variables, stage by stage: `u_k` (n), `y_k` (6, the
//! linearised outputs at node `k`), `σ_k` (3 false-rotation slacks, if the
//! limit is on), `ξ_{k+1}` (n state-bound slacks), `q_{k+1}` (n),
//! `qd_{k+1}` (n), with leg rows the leg slack `η_{k+1}` and, with the
//! perceived objective, the vestibular states and false-cue slacks of node
//! `k+1` ([`crate::perceived_rows`]: their state equations join the zero
//! cone, their bands the nonnegative one). The initial state is data.
//! Constraints in Clarabel form `A z + s = b`, `s ∈ K`:
//!
//! * zero cone: exact double-integrator dynamics over `h_k`
//!   `x_{k+1} = Φ x_k + Γ u_k`, and the output linearisation
//!   `y_k − J_k w_k = ȳ_k − J_k w̄_k` with `w = [q, qd, qdd]`;
//! * nonnegative cone: box bounds of `u` (hard), `q` and `qd` (soft: each
//!   DoF's bounds at a node share one slack `ξ ≥ 0` in units of its
//!   half-ranges, with the exact penalty [`STATE_SLACK_PENALTY`]), two rows
//!   each (bounds from [`Envelope::qp_bounds`]; Clarabel 0.11 has no box
//!   cone, and all bounds are finite so presolve never removes rows), and
//!   the soft false-rotation limit `|y_ω,a − r_a| ≤ ω_false + σ_a`,
//!   `σ ≥ 0`, about every axis;
//! * second-order cones: the terminal stoppability
//!   `qd_M² ≤ 2 a (q_hi + s_q ξ_M − q_M)` and its mirror per DoF, each the
//!   rotated cone `‖(2 qd, h − 2a)‖ ≤ h + 2a` with `h` the distance to the
//!   (relaxed) bound. This is exact continuous braking at full deceleration
//!   (no inner approximation, no forced stop `qd_M = 0`), and convex, so it
//!   costs two 3-dimensional cones per DoF.
//! * with a hexapod geometry, the leg rows of [`crate::leg_rows`]
//!   (nonnegative rows per stage, two cones per leg at the end); a DoF
//!   whose position box is no limit ([`Envelope::is_boxed`]) has neither
//!   position rows nor cones, the legs bound it.
//!
//! Only the inputs' bounds are hard, and they always admit a solution, so
//! the QP is feasible from every state: a state the exact safety check
//! admits but the QP's margins do not (after a reduced-accuracy solve, or
//! when a shifted plan no longer fits the grid) costs slack instead of an
//! infeasible QP. The penalty is exact: where the hard bounds are
//! feasible, the slacks are zero. Safety never rests on the QP: every
//! command passes [`Envelope::is_admissible`] before it is applied.
//!
//! The cost is `Objective::evaluate`'s: every stage weighted by its length,
//! the jerk between two inputs and the rate of the tracking error between
//! two nodes by one over their spacing (`u_prev` and the last tracking
//! error close the first ones).
//!
//! Only `A`'s Jacobian entries (outputs and legs), `b` (initial state,
//! linearisation offsets, false-rotation references) and `q` (references,
//! last command and error) change; `P` is constant. Presolve is off and zeros are kept, so Clarabel's
//! `update_A/update_b/update_q` reuse the symbolic factorisation.

use std::time::{Duration, Instant};

use clarabel::solver::SupportedConeT;

use cuegen_runtime::Legs;

use crate::error::Error;
use crate::grid::TimeGrid;
use crate::integrator;
use crate::leg_rows::{self, LegRows, Variables};
use crate::objective::{Objective, ROTATION_AXES, STATE_SLACK_PENALTY};
use crate::perceived_rows::{self, PerceivedRows};
use crate::plan::Trajectory;
use crate::safety::Envelope;
use crate::settings::{CueObjective, Settings};
use crate::state::State;
use crate::terminal::{push_terminal_cones, TerminalDof};
use qp::Triplets;
use qp::{ClarabelQp, ClarabelSettings, Outcome as QpOutcome, QpData, QpFailure};

/// Marks a Jacobian entry of stage 0 whose column is a state (data, not a
/// variable).
const NOT_A_VARIABLE: usize = usize::MAX;

/// Variable indices.
#[derive(Clone, Copy, Debug)]
struct Layout {
    dof: usize,
    stages: usize,
    slacks: usize,
    /// Whether the stages carry a leg slack `η`.
    legs: bool,
    /// Whether the nodes carry the vestibular states and false-cue slacks.
    perceived: bool,
}

impl Layout {
    fn stage(&self) -> usize {
        self.perceived_base()
            + if self.perceived {
                perceived_rows::NODE_VARIABLES
            } else {
                0
            }
    }
    /// Offset in a stage's block of the perceived variables of its node.
    fn perceived_base(&self) -> usize {
        4 * self.dof + 6 + self.slacks + usize::from(self.legs)
    }
    fn u(&self, k: usize, i: usize) -> usize {
        k * self.stage() + i
    }
    fn y(&self, k: usize, c: usize) -> usize {
        k * self.stage() + self.dof + c
    }
    fn sigma(&self, k: usize, a: usize) -> usize {
        k * self.stage() + self.dof + 6 + a
    }
    /// State-bound slack `ξ_k` for `k ∈ 1..=M`.
    fn xi(&self, k: usize, i: usize) -> usize {
        (k - 1) * self.stage() + self.dof + 6 + self.slacks + i
    }
    /// `q_k` for `k ∈ 1..=M`.
    fn q(&self, k: usize, i: usize) -> usize {
        self.xi(k, i) + self.dof
    }
    /// `qd_k` for `k ∈ 1..=M`.
    fn qd(&self, k: usize, i: usize) -> usize {
        self.q(k, i) + self.dof
    }
    fn vars(&self) -> usize {
        self.stages * self.stage()
    }
    /// The leg slack `η_k`, `k ∈ 1..=M` (with `legs` only).
    fn eta(&self, k: usize) -> usize {
        debug_assert!(self.legs);
        self.qd(k, self.dof - 1) + 1
    }
    /// Row of the dynamics of `q` (`qd` is the next row) at stage `k`.
    fn dynamics_row(&self, k: usize, i: usize) -> usize {
        2 * (k * self.dof + i)
    }
    fn output_row(&self, k: usize, c: usize) -> usize {
        2 * self.dof * self.stages + 6 * k + c
    }
}

impl perceived_rows::Variables for Layout {
    fn y(&self, k: usize, c: usize) -> usize {
        Layout::y(self, k, c)
    }
    fn vestibular(&self, k: usize, s: usize) -> usize {
        (k - 1) * self.stage() + self.perceived_base() + s
    }
    fn false_cue(&self, k: usize, c: usize) -> usize {
        perceived_rows::Variables::vestibular(self, k, perceived_rows::STATES + c)
    }
}

impl Variables for Layout {
    fn q(&self, k: usize, i: usize) -> usize {
        Layout::q(self, k, i)
    }
    fn qd(&self, k: usize, i: usize) -> usize {
        Layout::qd(self, k, i)
    }
    fn u(&self, k: usize, i: usize) -> usize {
        Layout::u(self, k, i)
    }
    fn eta(&self, k: usize) -> usize {
        Layout::eta(self, k)
    }
}

/// The QP and its solver.
pub(crate) struct Problem {
    /// Time of the last in-place update and of the last solve.
    last_times: (Duration, Duration),
    layout: Layout,
    /// The scaled weights, for the grid-dependent entries.
    objective: Objective,
    /// Length of each stage in s: the weight of its cost.
    durations: Vec<f64>,
    /// Time from the previous node to each node in s (the output rate).
    node_spacing: Vec<f64>,
    /// Spacing of the jerk between the last command and `u_0`, s.
    first_spacing: f64,
    solver: ClarabelQp,
    a_nz: Vec<f64>,
    b: Vec<f64>,
    lin: Vec<f64>,
    jac_rows: Vec<usize>,
    jac_cols: Vec<usize>,
    /// Position in `a_nz` of Jacobian entry `e` of stage `k`, at `k·nnz + e`.
    jac_pos: Vec<usize>,
    /// First row of the false-rotation constraints (three per stage and axis).
    rotation_row: usize,
    rotation_limit: f64,
    /// The leg rows, with a hexapod geometry and leg rows on.
    leg_rows: Option<LegRows>,
    /// The vestibular rows, with the perceived objective.
    perceived: Option<PerceivedRows>,
    /// Deadline of the coming solves.
    deadline: Option<Instant>,
}

impl Problem {
    /// Builds the QP on the stages of `grid`. `jac_rows`/
    /// `jac_cols` must be a validated pattern and `jac` its values for the
    /// initial `A` (the fixed Jacobian in [`crate::Mode::Lti`]); every
    /// stage is linearised with `jac` about `y0` at rest until
    /// [`Problem::set_stage`] says otherwise. The terminal condition is
    /// the exact cones of [`crate::terminal`]. With `legs` (a validated leg
    /// pattern) the QP has the leg rows, linearised at rest until
    /// [`Problem::set_legs`].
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
        let n = envelope.dof();
        let stages = grid.stages();
        let layout = Layout {
            dof: n,
            stages,
            slacks: if objective.rotation.is_some() {
                ROTATION_AXES.len()
            } else {
                0
            },
            legs: legs.is_some(),
            perceived: settings.objective() == CueObjective::Perceived,
        };
        let nnz = jac_rows.len();
        let mut perceived = layout.perceived.then(|| {
            PerceivedRows::new(
                settings.perception(),
                settings.weights(),
                grid,
                settings.dt(),
            )
        });

        // Cost: each stage weighted by its length `h_k` in s, the jerk
        // `w (u_k − u_{k−1})² / s_k` with `s_k` the spacing of the two
        // inputs, the terminal costs; the same cost as `Objective::evaluate`.
        let mut p = Triplets::default();
        for k in 0..stages {
            let h = grid.duration(k);
            let spacing = grid.input_spacing(k);
            let node_spacing = grid.node_spacing(k);
            for c in 0..6 {
                let (y, rate) = (layout.y(k, c), objective.error_rate[c] / node_spacing);
                p.push(y, y, 2.0 * (h * objective.output[c] + rate));
                if k > 0 {
                    let before = layout.y(k - 1, c);
                    p.push(before, before, 2.0 * rate);
                    p.push(before, y, -2.0 * rate);
                }
            }
            for i in 0..n {
                let u = layout.u(k, i);
                let jerk = objective.input_rate[i] / spacing;
                p.push(u, u, 2.0 * (h * objective.input[i] + jerk));
                if k > 0 {
                    let before = layout.u(k - 1, i);
                    p.push(before, before, 2.0 * jerk);
                    p.push(before, u, -2.0 * jerk);
                }
                let terminal = k + 1 == stages;
                let (tp, tv) = if terminal {
                    (
                        objective.terminal_position[i],
                        objective.terminal_velocity[i],
                    )
                } else {
                    (0.0, 0.0)
                };
                let (q, qd) = (layout.q(k + 1, i), layout.qd(k + 1, i));
                p.push(q, q, 2.0 * (h * objective.position[i] + tp));
                p.push(qd, qd, 2.0 * (h * objective.velocity[i] + tv));
            }
        }
        let mut lin = vec![0.0; layout.vars()];
        if let Some(rows) = &perceived {
            rows.push_cost(&layout, &mut p, &mut lin);
        }
        let (p, _) = p.build(layout.vars(), layout.vars());
        for k in 0..stages {
            for i in 0..n {
                lin[layout.xi(k + 1, i)] = STATE_SLACK_PENALTY;
            }
            if layout.legs {
                lin[layout.eta(k + 1)] = STATE_SLACK_PENALTY;
            }
        }

        // Constraints.
        let mut a = Triplets::default();
        let mut b = Vec::new();
        for k in 0..stages {
            let h = grid.duration(k);
            for i in 0..n {
                let row = layout.dynamics_row(k, i);
                a.push(row, layout.q(k + 1, i), 1.0);
                a.push(row, layout.u(k, i), -0.5 * h * h);
                a.push(row + 1, layout.qd(k + 1, i), 1.0);
                a.push(row + 1, layout.u(k, i), -h);
                if k > 0 {
                    a.push(row, layout.q(k, i), -1.0);
                    a.push(row, layout.qd(k, i), -h);
                    a.push(row + 1, layout.qd(k, i), -1.0);
                }
            }
        }
        b.resize(2 * n * stages, 0.0);
        let mut jac_pos = vec![NOT_A_VARIABLE; stages * nnz];
        let mut triplet_of = vec![NOT_A_VARIABLE; stages * nnz];
        for k in 0..stages {
            for c in 0..6 {
                a.push(layout.output_row(k, c), layout.y(k, c), 1.0);
            }
            for e in 0..nnz {
                let col = jac_cols[e];
                let var = match col / n {
                    0 if k > 0 => layout.q(k, col % n),
                    1 if k > 0 => layout.qd(k, col % n),
                    2 => layout.u(k, col % n),
                    _ => continue,
                };
                triplet_of[k * nnz + e] = a.push(layout.output_row(k, jac_rows[e]), var, -jac[e]);
            }
        }
        b.resize(b.len() + 6 * stages, 0.0);
        if let Some(rows) = &mut perceived {
            rows.push_equalities(&layout, &mut a, &mut b);
        }
        let zero_rows = b.len();

        // `lo − scale·ξ ≤ var ≤ hi + scale·ξ`; no slack for `scale = 0`.
        let push_bounds = |a: &mut Triplets,
                           b: &mut Vec<f64>,
                           var: usize,
                           (lo, hi): (f64, f64),
                           slack: Option<(usize, f64)>| {
            for (sign, edge) in [(1.0, hi), (-1.0, -lo)] {
                a.push(b.len(), var, sign);
                if let Some((xi, scale)) = slack {
                    a.push(b.len(), xi, -scale);
                }
                b.push(edge);
            }
        };
        for k in 0..stages {
            for i in 0..n {
                let bounds = envelope.qp_bounds(i);
                let (sq, sqd, _) = envelope.half_ranges(i);
                let xi = layout.xi(k + 1, i);
                push_bounds(&mut a, &mut b, layout.u(k, i), bounds.qdd, None);
                if envelope.is_boxed(i) {
                    push_bounds(&mut a, &mut b, layout.q(k + 1, i), bounds.q, Some((xi, sq)));
                }
                push_bounds(
                    &mut a,
                    &mut b,
                    layout.qd(k + 1, i),
                    bounds.qd,
                    Some((xi, sqd)),
                );
                a.push(b.len(), xi, -1.0);
                b.push(0.0);
            }
        }
        let rotation_row = b.len();
        let rotation_limit = objective.rotation.map_or(0.0, |(limit, _)| limit);
        if objective.rotation.is_some() {
            for k in 0..stages {
                for (a_idx, &axis) in ROTATION_AXES.iter().enumerate() {
                    let (y, s) = (layout.y(k, axis), layout.sigma(k, a_idx));
                    a.push(b.len(), y, 1.0);
                    a.push(b.len(), s, -1.0);
                    b.push(rotation_limit);
                    a.push(b.len(), y, -1.0);
                    a.push(b.len(), s, -1.0);
                    b.push(rotation_limit);
                    a.push(b.len(), s, -1.0);
                    b.push(0.0);
                }
            }
        }
        let mut leg_rows = legs
            .map(|legs| LegRows::push_rows(legs, settings.dt(), stages, &layout, &mut a, &mut b));
        if let Some(rows) = &mut perceived {
            rows.push_bands(&layout, &mut a, &mut b);
        }
        let nonneg_rows = b.len() - zero_rows;

        let terminal_dofs: Vec<TerminalDof> = (0..n)
            .filter(|&i| envelope.is_boxed(i))
            .map(|i| TerminalDof {
                q: layout.q(stages, i),
                qd: layout.qd(stages, i),
                xi: layout.xi(stages, i),
                sq: envelope.half_ranges(i).0,
                bounds: envelope.qp_bounds(i),
            })
            .collect();
        let mut cones = vec![
            SupportedConeT::ZeroConeT(zero_rows),
            SupportedConeT::NonnegativeConeT(nonneg_rows),
        ];
        cones.extend(push_terminal_cones(&mut a, &mut b, &terminal_dofs));

        if let Some(rows) = &mut leg_rows {
            rows.push_cones(&layout, &mut a, &mut b);
        }

        let rows = b.len();
        let (mut a_matrix, position) = a.build(rows, layout.vars());
        let rest = Trajectory::new(n, stages);
        if let (Some(rows), Some(legs)) = (&mut leg_rows, legs) {
            // The leg rows at rest before Clarabel sees (and equilibrates) A.
            rows.locate(&position);
            rows.update(legs, &rest, &mut a_matrix.nzval, &mut b);
        }
        for (slot, &t) in jac_pos.iter_mut().zip(&triplet_of) {
            if t != NOT_A_VARIABLE {
                *slot = position[t];
            }
        }
        if leg_rows.is_some() {
            cones.extend((0..leg_rows::CONES).map(|_| SupportedConeT::SecondOrderConeT(3)));
        }
        let qp = QpData {
            p: &p,
            q: &lin,
            a: &a_matrix,
            b: &b,
            cones: &cones,
        };
        let solver = ClarabelQp::new(&clarabel_settings(settings), &qp).map_err(Error::Solver)?;
        let a_nz = a_matrix.nzval;

        let mut problem = Problem {
            last_times: Default::default(),
            layout,
            objective: objective.clone(),
            durations: (0..stages).map(|k| grid.duration(k)).collect(),
            node_spacing: (0..stages).map(|k| grid.node_spacing(k)).collect(),
            first_spacing: grid.input_spacing(0),
            solver,
            a_nz,
            b,
            lin,
            jac_rows: jac_rows.to_vec(),
            jac_cols: jac_cols.to_vec(),
            jac_pos,
            rotation_row,
            rotation_limit,
            leg_rows,
            perceived,
            deadline: None,
        };
        for k in 0..stages {
            problem.set_stage(k, y0, jac, &rest, &rest_state(n));
        }
        Ok(problem)
    }

    /// Linearises the leg rows along `traj` (nodes from the current state);
    /// nothing without leg rows.
    pub fn set_legs(&mut self, legs: &dyn Legs, traj: &Trajectory) {
        if let Some(rows) = &mut self.leg_rows {
            rows.update(legs, traj, &mut self.a_nz, &mut self.b);
        }
    }

    /// Sets the initial state in the dynamics of stage 0.
    pub fn set_initial_state(&mut self, x0: &State) {
        for i in 0..self.layout.dof {
            let row = self.layout.dynamics_row(0, i);
            let (q1, qd1) = integrator::step(x0.q()[i], x0.qd()[i], 0.0, self.durations[0]);
            self.b[row] = q1;
            self.b[row + 1] = qd1;
        }
    }

    /// Linearises stage `k` about `w̄_k` of `traj` with outputs `ybar` and
    /// Jacobian values `jac`; at `k = 0` the state columns use `x0`.
    pub fn set_stage(
        &mut self,
        k: usize,
        ybar: &[f64; 6],
        jac: &[f64],
        traj: &Trajectory,
        x0: &State,
    ) {
        let n = self.layout.dof;
        let nnz = self.jac_rows.len();
        let mut offset = *ybar;
        for e in 0..nnz {
            let col = self.jac_cols[e];
            let (i, value) = (col % n, jac[e]);
            let bar = match col / n {
                0 => traj.q(k)[i],
                1 => traj.qd(k)[i],
                _ => traj.qdd(k)[i],
            };
            offset[self.jac_rows[e]] -= value * bar;
            let pos = self.jac_pos[k * nnz + e];
            if pos == NOT_A_VARIABLE {
                let x = if col < n { x0.q()[i] } else { x0.qd()[i] };
                offset[self.jac_rows[e]] += value * x;
            } else {
                self.a_nz[pos] = -value;
            }
        }
        for (c, &o) in offset.iter().enumerate() {
            self.b[self.layout.output_row(k, c)] = o;
        }
    }

    /// Sets the references of every stage and the tracking error `e_prev`
    /// the last command left (the error-rate term of stage 0).
    pub fn set_references(&mut self, refs: &[[f64; 6]], e_prev: &[f64; 6]) {
        for (k, r) in refs.iter().enumerate() {
            self.set_reference(k, r);
        }
        if let Some(rows) = &self.perceived {
            rows.set(&self.layout, refs, &mut self.b, &mut self.lin);
        }
        // `w (e_k − e_{k−1})² / s_k` with `e = y − r`: linear in `y_k`,
        // `y_{k−1}` through the reference's change (and `e_prev` at k = 0).
        for (k, r) in refs.iter().enumerate() {
            let spacing = self.node_spacing[k];
            for c in 0..6 {
                let rate = self.objective.error_rate[c] / spacing;
                let y = self.layout.y(k, c);
                if k == 0 {
                    self.lin[y] -= 2.0 * rate * (r[c] + e_prev[c]);
                } else {
                    let change = r[c] - refs[k - 1][c];
                    self.lin[y] -= 2.0 * rate * change;
                    self.lin[self.layout.y(k - 1, c)] += 2.0 * rate * change;
                }
            }
        }
    }

    /// Sets the tracking and false-rotation reference of stage `k`.
    fn set_reference(&mut self, k: usize, r: &[f64; 6]) {
        let h = self.durations[k];
        for (c, &rc) in r.iter().enumerate() {
            self.lin[self.layout.y(k, c)] = -2.0 * h * self.objective.output[c] * rc;
        }
        if let Some((_, rho)) = self.objective.rotation {
            for (a, &axis) in ROTATION_AXES.iter().enumerate() {
                let row = self.rotation_row + 3 * (ROTATION_AXES.len() * k + a);
                self.b[row] = self.rotation_limit + r[axis];
                self.b[row + 1] = self.rotation_limit - r[axis];
                self.lin[self.layout.sigma(k, a)] = h * rho;
            }
        }
    }

    /// With the perceived objective, advances the driver's vestibular state
    /// with the output `y` of the applied command and the vehicle's with
    /// its reference sample `r` (`again`: replacing the last advance, the
    /// step's command having been replaced); nothing otherwise.
    pub fn advance_perception(&mut self, y: &[f64; 6], r: &[f64; 6], again: bool) {
        if let Some(rows) = &mut self.perceived {
            rows.advance(y, r, again);
        }
    }

    /// With the perceived objective, both vestibular states back to rest.
    pub fn reset_perception(&mut self) {
        if let Some(rows) = &mut self.perceived {
            rows.reset();
        }
    }

    /// Sets the last applied command (the jerk term of stage 0).
    pub fn set_previous_input(&mut self, u_prev: &[f64]) {
        for (i, &u) in u_prev.iter().enumerate() {
            self.lin[self.layout.u(0, i)] =
                -2.0 * self.objective.input_rate[i] / self.first_spacing * u;
        }
    }

    /// Arms the deadline for the coming solves.
    pub fn arm_deadline(&mut self, at: Instant) {
        self.deadline = Some(at);
    }

    /// Pushes the data into the solver and solves. Returns the outcome and
    /// the solver's iterations.
    pub fn solve(&mut self) -> (QpOutcome, u32) {
        let start = Instant::now();
        if !self.solver.update(&self.a_nz, &self.b, &self.lin) {
            return (QpOutcome::Failed(QpFailure::Numerical), 0);
        }
        let solve_start = Instant::now();
        let result = self.solver.solve(self.deadline);
        self.last_times = (solve_start - start, solve_start.elapsed());
        result
    }

    /// Durations of the last QP update and solve.
    pub fn last_times(&self) -> (Duration, Duration) {
        self.last_times
    }

    /// Copies the solved inputs into `traj` (states are left to the caller,
    /// who rolls them out exactly).
    pub fn read_inputs(&self, traj: &mut Trajectory) {
        let x = self.solver.x();
        for k in 0..self.layout.stages {
            for (i, u) in traj.qdd_mut(k).iter_mut().enumerate() {
                *u = x[self.layout.u(k, i)];
            }
        }
    }

    /// The solved linearised output of stage `k`.
    #[cfg(test)]
    pub fn output(&self, k: usize) -> [f64; 6] {
        std::array::from_fn(|c| self.solver.x()[self.layout.y(k, c)])
    }

    /// The solved state `(q_k, qd_k)` of DoF `i`, `k ∈ 1..=M`.
    #[cfg(test)]
    pub fn state(&self, k: usize, i: usize) -> (f64, f64) {
        let x = self.solver.x();
        (x[self.layout.q(k, i)], x[self.layout.qd(k, i)])
    }

    /// The solved state-bound slack `ξ_k` of DoF `i`, `k ∈ 1..=M`.
    #[cfg(test)]
    pub fn slack(&self, k: usize, i: usize) -> f64 {
        self.solver.x()[self.layout.xi(k, i)]
    }

    /// The solver's primal objective `½zᵀPz + qᵀz`.
    #[cfg(test)]
    pub fn objective_value(&self) -> f64 {
        self.solver.objective_value()
    }
}

/// Clarabel's settings from the MPC's.
pub(crate) fn clarabel_settings(settings: &Settings) -> ClarabelSettings {
    ClarabelSettings {
        max_iterations: settings.solver_max_iterations(),
        tolerance: settings.solver_tolerance(),
        iterative_refinement: settings.iterative_refinement(),
        deadlines: settings.deadline().is_some(),
    }
}

fn rest_state(n: usize) -> State {
    State::neutral(n).expect("n <= MAX_DOF was checked")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_model::{self, COLS, G, JAC, ROWS, Y0};

    /// The test QP: two DoFs, `horizon` steps on the default grid.
    fn setup(horizon: usize, jac: &[f64]) -> (TimeGrid, Envelope, Objective, Problem) {
        let (settings, grid, envelope, objective) = test_model::setup(horizon);
        let problem = Problem::new(
            &settings, &grid, &envelope, &objective, &ROWS, &COLS, &Y0, jac, None,
        )
        .unwrap();
        (grid, envelope, objective, problem)
    }

    /// Solves from a moving state toward a strong sustained reference on
    /// the growing grid (blocks of 1 to 8 steps) and checks the solution
    /// against independent evaluations: exact dynamics over each stage,
    /// the output linearisation, the cost of `Objective` (the solver's
    /// `½zᵀPz + qᵀz` plus the dropped constants), the terminal cones and
    /// zero state slacks (the hard bounds are feasible here), to 1e-6
    /// (absolute, and relative for the cost): ten times Clarabel's
    /// tolerance scaled by the problem's magnitudes.
    #[test]
    fn solution_satisfies_model_and_cost() {
        let (tol, cost_tol) = (1e-6, 1e-6);
        let (grid, envelope, objective, mut problem) = setup(30, &JAC);
        let stages = grid.stages();
        assert_eq!(stages, 8); // 1, 1, 2, 2, 4, 4, 8, 8
        let test_model::MovingStart {
            x0,
            u_prev,
            e_prev,
            refs,
        } = test_model::moving_start(stages);
        problem.set_initial_state(&x0);
        problem.set_previous_input(&u_prev);
        problem.set_references(&refs, &e_prev);
        let rest = Trajectory::new(2, stages);
        for k in 0..stages {
            problem.set_stage(k, &Y0, &JAC, &rest, &x0);
        }
        let (outcome, iterations) = problem.solve();
        assert_eq!(outcome, QpOutcome::Solved);
        assert!(iterations > 0);
        let mut traj = Trajectory::new(2, stages);
        problem.read_inputs(&mut traj);
        traj.rollout(&x0, &grid);
        let mut outputs = vec![[0.0; 6]; stages];
        for (k, out) in outputs.iter_mut().enumerate() {
            for i in 0..2 {
                let (q, qd) = problem.state(k + 1, i);
                assert!((q - traj.q(k + 1)[i]).abs() < tol && (qd - traj.qd(k + 1)[i]).abs() < tol);
                assert!(problem.slack(k + 1, i).abs() < tol);
            }
            *out = problem.output(k);
            let f_x = traj.qdd(k)[0] - G * traj.q(k)[1];
            assert!((out[0] - f_x).abs() < tol, "stage {k}");
            assert!((out[4] - traj.qd(k)[1]).abs() < tol);
            assert!((out[2] - G).abs() < tol);
        }
        // The terms of the cost without variables, which Clarabel drops:
        // tracking `Σ h w r²`, jerk `w u_prev² / s_0` and error rate
        // `w (r_k − r_{k−1})² / s_k` (at k = 0, `w (r_0 + e_prev)² / s_0`).
        let mut constant: f64 = (0..2)
            .map(|i| objective.input_rate[i] / grid.input_spacing(0) * u_prev[i] * u_prev[i])
            .sum();
        for (k, r) in refs.iter().enumerate() {
            for c in 0..6 {
                let change = if k == 0 {
                    r[c] + e_prev[c]
                } else {
                    r[c] - refs[k - 1][c]
                };
                constant += grid.duration(k) * objective.output[c] * r[c] * r[c]
                    + objective.error_rate[c] / grid.node_spacing(k) * change * change;
            }
        }
        let qp = problem.objective_value() + constant;
        let direct = objective.evaluate(&traj, &grid, &outputs, &refs, &u_prev, &e_prev);
        assert!(
            (qp - direct).abs() < cost_tol * direct.max(1.0),
            "{qp} vs {direct}"
        );
        for i in 0..2 {
            let b = envelope.qp_bounds(i);
            let (q, qd) = problem.state(stages, i);
            assert!(qd * qd <= 2.0 * b.brake_up * (b.q.1 - q) + tol);
            assert!(qd * qd <= 2.0 * b.brake_down * (q - b.q.0) + tol);
        }
    }

    /// From a state the hard bounds cannot hold (x at 0.29 m moving out at
    /// 0.5 m/s: braking at 5 m/s² needs 0.025 m, the QP bound is 0.2999 m)
    /// the QP still solves, brakes x at full deceleration and pays slack
    /// only where it must: at node 1 the position bound is exceeded by
    /// exactly what full braking cannot avoid (checked against the exact
    /// step), no slack appears on θ, whose bounds hold, and every slack is
    /// the one `Objective::slack` computes from the state (bounds and, at
    /// the last node, the stoppability cones).
    #[test]
    fn unreachable_bounds_cost_slack_not_infeasibility() {
        let (grid, envelope, objective, mut problem) = setup(10, &JAC);
        let x0 = State::new(&[0.29, 0.0], &[0.5, 0.0]).unwrap();
        problem.set_initial_state(&x0);
        let rest = Trajectory::new(2, grid.stages());
        problem.set_references(&vec![Y0; grid.stages()], &[0.0; 6]);
        for k in 0..grid.stages() {
            problem.set_stage(k, &Y0, &JAC, &rest, &x0);
        }
        assert_eq!(problem.solve().0, QpOutcome::Solved);
        let mut traj = Trajectory::new(2, grid.stages());
        problem.read_inputs(&mut traj);
        let bounds = envelope.qp_bounds(0);
        assert!(
            (traj.qdd(0)[0] - bounds.qdd.0).abs() < 1e-5,
            "{}",
            traj.qdd(0)[0]
        );
        let (q1, _) = integrator::step(0.29, 0.5, bounds.qdd.0, grid.duration(0));
        let (sq, _, _) = envelope.half_ranges(0);
        let excess = (q1 - bounds.q.1) / sq;
        assert!(excess > 0.0);
        assert!(
            (problem.slack(1, 0) - excess).abs() < 1e-5,
            "{} vs {excess}",
            problem.slack(1, 0)
        );
        for k in 1..=grid.stages() {
            assert!(problem.slack(k, 1).abs() < 1e-6);
        }
        // At the optimum every slack is the smallest that admits the
        // rolled-out state, which is what the nonlinear cost charges.
        traj.rollout(&x0, &grid);
        for k in 1..=grid.stages() {
            for i in 0..2 {
                let terminal = k == grid.stages();
                let needed = objective.slack(i, traj.q(k)[i], traj.qd(k)[i], terminal);
                assert!(
                    (problem.slack(k, i) - needed).abs() < 1e-5,
                    "node {k} dof {i}: {} vs {needed}",
                    problem.slack(k, i)
                );
            }
        }
    }

    /// Updating the data in place (after a first solve) gives the same
    /// solution as a QP built with that Jacobian from the start: the
    /// pattern is fixed and nothing is dropped.
    #[test]
    fn in_place_update_matches_fresh_build() {
        let (grid, _, _, mut updated) = setup(10, &JAC);
        let stages = grid.stages();
        let rest = Trajectory::new(2, stages);
        let x0 = State::new(&[0.0, 0.1], &[0.2, 0.0]).unwrap();
        let jac = [1.0, -9.0, 0.8];
        let r = [0.8, 0.0, G, 0.0, 0.0, 0.0];
        let mut fresh = setup(10, &jac).3;
        updated.solve();
        for p in [&mut updated, &mut fresh] {
            p.set_initial_state(&x0);
            p.set_references(&vec![r; stages], &[0.0; 6]);
            for k in 0..stages {
                p.set_stage(k, &Y0, &jac, &rest, &x0);
            }
            assert_eq!(p.solve().0, QpOutcome::Solved);
        }
        let (mut a, mut b) = (Trajectory::new(2, stages), Trajectory::new(2, stages));
        updated.read_inputs(&mut a);
        fresh.read_inputs(&mut b);
        let diff = a.max_input_change(&b, &[1.0, 1.0]);
        // Both are solved to 1e-7 but equilibrated differently (Clarabel
        // keeps the first data's scaling on update): measured difference
        // 5e-5 m/s² with the 1e6 exact penalty in the cost (2e-8 with 1e4);
        // a misplaced entry would change inputs by O(0.1).
        assert!(diff < 1e-3, "{diff}");
    }
}
