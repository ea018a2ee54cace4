//! The sparse QP of the MPC, built once with a fixed sparsity pattern and
//! updated in place each step.
//!
//! Stages `k = 0..M` are the intervals of the [`TimeGrid`], of `h_k`
//! seconds each. Variables, stage by stage: `u_k` (n), `y_k` (6, the
//! linearised outputs at node `k`), `σ_k` (2 tilt-rate slacks, if the tilt
//! limit is on), `ξ_{k+1}` (n state-bound slacks), `q_{k+1}` (n),
//! `qd_{k+1}` (n). The initial state is data. Constraints in Clarabel form
//! `A z + s = b`, `s ∈ K`:
//!
//! * zero cone: exact double-integrator dynamics over `h_k`
//!   `x_{k+1} = Φ x_k + Γ u_k`, and the output linearisation
//!   `y_k − J_k w_k = ȳ_k − J_k w̄_k` with `w = [q, qd, qdd]`;
//! * nonnegative cone: box bounds of `u` (hard), `q` and `qd` (soft: each
//!   DoF's bounds at a node share one slack `ξ ≥ 0` in units of its
//!   half-ranges, with the exact penalty [`STATE_SLACK_PENALTY`]), two rows
//!   each (bounds from [`Envelope::qp_bounds`]; Clarabel 0.11 has no box
//!   cone, and all bounds are finite so presolve never removes rows), and
//!   the soft tilt limit `|y_ω,a − r_a| ≤ ω_tilt + σ_a`, `σ ≥ 0`;
//! * second-order cones: the terminal stoppability
//!   `qd_M² ≤ 2 a (q_hi + s_q ξ_M − q_M)` and its mirror per DoF, each the
//!   rotated cone `‖(2 qd, h − 2a)‖ ≤ h + 2a` with `h` the distance to the
//!   (relaxed) bound. This is exact continuous braking at full deceleration
//!   (no inner approximation, no forced stop `qd_M = 0`), and convex, so it
//!   costs two 3-dimensional cones per DoF.
//!
//! Only the inputs' bounds are hard, and they always admit a solution, so
//! the QP is feasible from every state: a state the exact safety check
//! admits but the QP's margins do not (after a reduced-accuracy solve, or
//! when a shifted plan no longer fits the grid) costs slack instead of an
//! infeasible QP. The penalty is exact: where the hard bounds are
//! feasible, the slacks are zero. Safety never rests on the QP: every
//! command passes [`Envelope::is_admissible`] before it is applied.
//!
//! Only `A`'s Jacobian entries, `b` (initial state, linearisation offsets,
//! tilt references) and `q` (references, last command) change; `P` is
//! constant. Presolve is off and zeros are kept, so Clarabel's
//! `update_A/update_b/update_q` reuse the symbolic factorisation.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;
use std::time::Instant;

use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};

use crate::command::QpFailure;
use crate::csc::Triplets;
use crate::error::Error;
use crate::grid::TimeGrid;
use crate::integrator;
use crate::objective::{Objective, STATE_SLACK_PENALTY, TILT_AXES};
use crate::plan::Trajectory;
use crate::safety::Envelope;
use crate::settings::Settings;
use crate::state::{State, MAX_DOF};

/// Marks a Jacobian entry of stage 0 whose column is a state (data, not a
/// variable).
const NOT_A_VARIABLE: usize = usize::MAX;

/// Result of one QP solve.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum QpOutcome {
    /// Solved to full accuracy.
    Solved,
    /// Solved to Clarabel's reduced accuracy.
    Reduced,
    /// Stopped by the deadline.
    Deadline,
    /// Failed.
    Failed(QpFailure),
}

/// Variable indices.
#[derive(Clone, Copy, Debug)]
struct Layout {
    dof: usize,
    horizon: usize,
    slacks: usize,
}

impl Layout {
    fn stage(&self) -> usize {
        4 * self.dof + 6 + self.slacks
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
        self.horizon * self.stage()
    }
    /// Row of the dynamics of `q` (`qd` is the next row) at stage `k`.
    fn dynamics_row(&self, k: usize, i: usize) -> usize {
        2 * (k * self.dof + i)
    }
    fn output_row(&self, k: usize, c: usize) -> usize {
        2 * self.dof * self.horizon + 6 * k + c
    }
}

/// Wall-clock deadline shared with Clarabel's termination callback.
struct Deadline {
    epoch: Instant,
    at_nanos: Arc<AtomicU64>,
}

/// The QP and its Clarabel solver.
pub(crate) struct Problem {
    /// Time of the last in-place update and of the last Clarabel solve.
    last_times: (std::time::Duration, std::time::Duration),
    layout: Layout,
    /// Length of the first interval, s.
    first_interval: f64,
    /// Steps spanned by each interval, the weight of its stage cost.
    stage_weight: Vec<f64>,
    solver: DefaultSolver<f64>,
    a_nz: Vec<f64>,
    b: Vec<f64>,
    lin: Vec<f64>,
    jac_rows: Vec<usize>,
    jac_cols: Vec<usize>,
    /// Position in `a_nz` of Jacobian entry `e` of stage `k`, at `k·nnz + e`.
    jac_pos: Vec<usize>,
    /// First row of the tilt constraints (three per stage and axis).
    tilt_row: usize,
    tilt_limit: f64,
    output_weights: [f64; 6],
    input_rate: [f64; MAX_DOF],
    deadline: Option<Deadline>,
}

impl Problem {
    /// Builds the QP. `jac_rows`/`jac_cols` must be a validated pattern and
    /// `jac` its values for the initial `A` (the fixed Jacobian in
    /// [`crate::Mode::Lti`]); every stage is linearised with `jac` about
    /// `y0` at rest until [`Problem::set_stage`] says otherwise.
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
    ) -> Result<Self, Error> {
        let n = envelope.dof();
        let horizon = grid.intervals();
        let stage_weight: Vec<f64> = (0..horizon).map(|k| grid.steps(k) as f64).collect();
        let layout = Layout {
            dof: n,
            horizon,
            slacks: if objective.tilt.is_some() { 2 } else { 0 },
        };
        let nnz = jac_rows.len();

        // Cost.
        let mut p = Triplets::default();
        let mut lin = vec![0.0; layout.vars()];
        for k in 0..horizon {
            let weight = stage_weight[k];
            for c in 0..6 {
                p.push(
                    layout.y(k, c),
                    layout.y(k, c),
                    2.0 * weight * objective.output[c],
                );
            }
            for i in 0..n {
                let u = layout.u(k, i);
                p.push(
                    u,
                    u,
                    2.0 * (weight * objective.input[i] + objective.input_rate[i]),
                );
                if k > 0 && objective.has_input_rate() {
                    let before = layout.u(k - 1, i);
                    p.push(before, before, 2.0 * objective.input_rate[i]);
                    p.push(before, u, -2.0 * objective.input_rate[i]);
                }
                let terminal = k + 1 == horizon;
                let (q, qd) = (layout.q(k + 1, i), layout.qd(k + 1, i));
                let tp = if terminal {
                    objective.terminal_position[i]
                } else {
                    0.0
                };
                let tv = if terminal {
                    objective.terminal_velocity[i]
                } else {
                    0.0
                };
                p.push(q, q, 2.0 * (weight * objective.position[i] + tp));
                p.push(qd, qd, 2.0 * (weight * objective.velocity[i] + tv));
                lin[layout.xi(k + 1, i)] = STATE_SLACK_PENALTY;
            }
            if let Some((_, rho)) = objective.tilt {
                for a in 0..2 {
                    lin[layout.sigma(k, a)] = weight * rho;
                }
            }
        }
        let (p, _) = p.build(layout.vars(), layout.vars());

        // Constraints.
        let mut a = Triplets::default();
        let mut b = Vec::new();
        for k in 0..horizon {
            let dt = grid.duration(k);
            let dt2 = 0.5 * dt * dt;
            for i in 0..n {
                let row = layout.dynamics_row(k, i);
                a.push(row, layout.q(k + 1, i), 1.0);
                a.push(row, layout.u(k, i), -dt2);
                a.push(row + 1, layout.qd(k + 1, i), 1.0);
                a.push(row + 1, layout.u(k, i), -dt);
                if k > 0 {
                    a.push(row, layout.q(k, i), -1.0);
                    a.push(row, layout.qd(k, i), -dt);
                    a.push(row + 1, layout.qd(k, i), -1.0);
                }
            }
        }
        b.resize(2 * n * horizon, 0.0);
        let mut jac_pos = vec![NOT_A_VARIABLE; horizon * nnz];
        let mut triplet_of = vec![NOT_A_VARIABLE; horizon * nnz];
        for k in 0..horizon {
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
        b.resize(b.len() + 6 * horizon, 0.0);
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
        for k in 0..horizon {
            for i in 0..n {
                let bounds = envelope.qp_bounds(i);
                let (sq, sqd, _) = envelope.half_ranges(i);
                let xi = layout.xi(k + 1, i);
                push_bounds(&mut a, &mut b, layout.u(k, i), bounds.qdd, None);
                push_bounds(&mut a, &mut b, layout.q(k + 1, i), bounds.q, Some((xi, sq)));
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
        let tilt_row = b.len();
        let tilt_limit = objective.tilt.map_or(0.0, |(limit, _)| limit);
        if objective.tilt.is_some() {
            for k in 0..horizon {
                for (a_idx, &axis) in TILT_AXES.iter().enumerate() {
                    let (y, s) = (layout.y(k, axis), layout.sigma(k, a_idx));
                    a.push(b.len(), y, 1.0);
                    a.push(b.len(), s, -1.0);
                    b.push(tilt_limit);
                    a.push(b.len(), y, -1.0);
                    a.push(b.len(), s, -1.0);
                    b.push(tilt_limit);
                    a.push(b.len(), s, -1.0);
                    b.push(0.0);
                }
            }
        }
        let nonneg_rows = b.len() - zero_rows;

        for i in 0..n {
            let bounds = envelope.qp_bounds(i);
            let sq = envelope.half_ranges(i).0;
            let (q, qd, xi) = (
                layout.q(horizon, i),
                layout.qd(horizon, i),
                layout.xi(horizon, i),
            );
            for (sign, edge, accel) in [
                (1.0, bounds.q.1, bounds.brake_up),
                (-1.0, -bounds.q.0, bounds.brake_down),
            ] {
                a.push(b.len(), q, sign);
                a.push(b.len(), xi, -sq);
                b.push(edge + 2.0 * accel);
                a.push(b.len(), qd, -2.0);
                b.push(0.0);
                a.push(b.len(), q, sign);
                a.push(b.len(), xi, -sq);
                b.push(edge - 2.0 * accel);
            }
        }

        let rows = b.len();
        let (a_matrix, position) = a.build(rows, layout.vars());
        for (slot, &t) in jac_pos.iter_mut().zip(&triplet_of) {
            if t != NOT_A_VARIABLE {
                *slot = position[t];
            }
        }
        let mut cones = vec![
            SupportedConeT::ZeroConeT(zero_rows),
            SupportedConeT::NonnegativeConeT(nonneg_rows),
        ];
        cones.extend((0..2 * n).map(|_| SupportedConeT::SecondOrderConeT(3)));

        let clarabel_settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .presolve_enable(false)
            .input_sparse_dropzeros(false)
            .max_iter(settings.solver_max_iterations())
            .tol_gap_abs(settings.solver_tolerance())
            .tol_gap_rel(settings.solver_tolerance())
            .tol_feas(settings.solver_tolerance())
            .direct_solve_method("qdldl".to_string())
            .iterative_refinement_enable(settings.iterative_refinement())
            .build()
            .map_err(|e| Error::Solver(e.to_string()))?;
        let a_nz = a_matrix.nzval.clone();
        let mut solver = DefaultSolver::new(&p, &lin, &a_matrix, &b, &cones, clarabel_settings)
            .map_err(|e| Error::Solver(e.to_string()))?;

        let deadline = settings.deadline().map(|_| {
            let epoch = Instant::now();
            let at_nanos = Arc::new(AtomicU64::new(u64::MAX));
            let shared = Arc::clone(&at_nanos);
            solver.set_termination_callback(move |_| {
                epoch.elapsed().as_nanos() as u64 > shared.load(Ordering::Relaxed)
            });
            Deadline { epoch, at_nanos }
        });

        let mut problem = Problem {
            last_times: Default::default(),
            layout,
            first_interval: grid.duration(0),
            stage_weight,
            solver,
            a_nz,
            b,
            lin,
            jac_rows: jac_rows.to_vec(),
            jac_cols: jac_cols.to_vec(),
            jac_pos,
            tilt_row,
            tilt_limit,
            output_weights: objective.output,
            input_rate: objective.input_rate,
            deadline,
        };
        let rest = Trajectory::new(n, horizon);
        for k in 0..horizon {
            problem.set_stage(k, y0, jac, &rest, &rest_state(n));
        }
        Ok(problem)
    }

    /// Sets the initial state in the dynamics of stage 0.
    pub fn set_initial_state(&mut self, x0: &State) {
        for i in 0..self.layout.dof {
            let row = self.layout.dynamics_row(0, i);
            let (q1, qd1) = integrator::step(x0.q()[i], x0.qd()[i], 0.0, self.first_interval);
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

    /// Sets the reference of stage `k`.
    pub fn set_reference(&mut self, k: usize, r: &[f64; 6]) {
        let weight = self.stage_weight[k];
        for (c, &rc) in r.iter().enumerate() {
            self.lin[self.layout.y(k, c)] = -2.0 * weight * self.output_weights[c] * rc;
        }
        if self.layout.slacks > 0 {
            for (a, &axis) in TILT_AXES.iter().enumerate() {
                let row = self.tilt_row + 3 * (2 * k + a);
                self.b[row] = self.tilt_limit + r[axis];
                self.b[row + 1] = self.tilt_limit - r[axis];
            }
        }
    }

    /// Sets the last applied command (the jerk term of stage 0).
    pub fn set_previous_input(&mut self, u_prev: &[f64]) {
        for (i, &u) in u_prev.iter().enumerate() {
            self.lin[self.layout.u(0, i)] = -2.0 * self.input_rate[i] * u;
        }
    }

    /// Arms the deadline for the coming solves.
    pub fn arm_deadline(&self, at: Instant) {
        if let Some(d) = &self.deadline {
            let nanos = at.saturating_duration_since(d.epoch).as_nanos();
            d.at_nanos
                .store(nanos.min(u64::MAX as u128) as u64, Ordering::Relaxed);
        }
    }

    /// Pushes the data into Clarabel (`A` only if `update_a`) and solves.
    /// Returns the outcome and the interior-point iterations.
    pub fn solve(&mut self, update_a: bool) -> (QpOutcome, u32) {
        let start = Instant::now();
        let updated = (if update_a {
            self.solver.update_A(&self.a_nz)
        } else {
            Ok(())
        })
        .and_then(|()| self.solver.update_b(&self.b))
        .and_then(|()| self.solver.update_q(&self.lin));
        if updated.is_err() {
            // Unreachable with presolve off and zeros kept; reported, not hidden.
            return (QpOutcome::Failed(QpFailure::Numerical), 0);
        }
        let solve_start = Instant::now();
        self.solver.solve();
        self.last_times = (solve_start - start, solve_start.elapsed());
        let outcome = match self.solver.solution.status {
            SolverStatus::Solved => QpOutcome::Solved,
            SolverStatus::AlmostSolved => QpOutcome::Reduced,
            SolverStatus::CallbackTerminated | SolverStatus::MaxTime => QpOutcome::Deadline,
            SolverStatus::MaxIterations => QpOutcome::Failed(QpFailure::MaxIterations),
            SolverStatus::PrimalInfeasible
            | SolverStatus::DualInfeasible
            | SolverStatus::AlmostPrimalInfeasible
            | SolverStatus::AlmostDualInfeasible => QpOutcome::Failed(QpFailure::Infeasible),
            _ => QpOutcome::Failed(QpFailure::Numerical),
        };
        (outcome, self.solver.solution.iterations)
    }

    /// Durations of the last QP update and Clarabel solve.
    pub fn last_times(&self) -> (std::time::Duration, std::time::Duration) {
        self.last_times
    }

    /// Copies the solved inputs into `traj` (states are left to the caller,
    /// who rolls them out exactly).
    pub fn read_inputs(&self, traj: &mut Trajectory) {
        let x = &self.solver.solution.x;
        for k in 0..self.layout.horizon {
            for (i, u) in traj.qdd_mut(k).iter_mut().enumerate() {
                *u = x[self.layout.u(k, i)];
            }
        }
    }

    /// The solved linearised output of stage `k`.
    #[cfg(test)]
    pub fn output(&self, k: usize) -> [f64; 6] {
        std::array::from_fn(|c| self.solver.solution.x[self.layout.y(k, c)])
    }

    /// The solved state `(q_k, qd_k)` of DoF `i`, `k ∈ 1..=N`.
    #[cfg(test)]
    pub fn state(&self, k: usize, i: usize) -> (f64, f64) {
        let x = &self.solver.solution.x;
        (x[self.layout.q(k, i)], x[self.layout.qd(k, i)])
    }

    /// The solved state-bound slack `ξ_k` of DoF `i`, `k ∈ 1..=M`.
    #[cfg(test)]
    pub fn slack(&self, k: usize, i: usize) -> f64 {
        self.solver.solution.x[self.layout.xi(k, i)]
    }

    /// Clarabel's primal objective `½zᵀPz + qᵀz`.
    #[cfg(test)]
    pub fn objective_value(&self) -> f64 {
        self.solver.solution.obj_val
    }
}

fn rest_state(n: usize) -> State {
    State::neutral(n).expect("n <= MAX_DOF was checked")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::chain::Limits;

    const G: f64 = 9.81;

    /// Linear two-DoF model `[x, θ]`: `f_x = ẍ − g θ`, `f_z = g`, `ω_y = θ̇`.
    const ROWS: [usize; 3] = [0, 0, 4];
    const COLS: [usize; 3] = [4, 1, 3];
    const JAC: [f64; 3] = [1.0, -G, 1.0];
    const Y0: [f64; 6] = [0.0, 0.0, G, 0.0, 0.0, 0.0];

    fn setup(horizon: usize, jac: &[f64]) -> (TimeGrid, Envelope, Objective, Problem) {
        let limits = Limits {
            q_min: vec![-0.3, -0.35],
            q_max: vec![0.3, 0.35],
            qd_min: vec![-0.5, -0.5],
            qd_max: vec![0.5, 0.5],
            qdd_min: vec![-5.0, -3.0],
            qdd_max: vec![5.0, 3.0],
        };
        let settings = Settings::builder().horizon(horizon).build().unwrap();
        let grid = TimeGrid::new(settings.blocks(), settings.dt());
        let envelope = Envelope::new(&limits, &["x", "theta"], settings.dt()).unwrap();
        let objective = Objective::new(&settings, &envelope);
        let problem = Problem::new(
            &settings, &grid, &envelope, &objective, &ROWS, &COLS, &Y0, jac,
        )
        .unwrap();
        (grid, envelope, objective, problem)
    }

    /// Solves from a moving state toward a strong sustained reference on
    /// the growing grid (blocks of 1 to 8 steps) and checks the solution
    /// against independent evaluations: exact dynamics over each interval,
    /// the output linearisation, the cost of `Objective` (Clarabel's
    /// `½zᵀPz + qᵀz` plus the dropped constants), the terminal cones and
    /// zero state slacks (the hard bounds are feasible here). Tolerances are
    /// 1e-6, ten times the solver tolerance scaled by the problem's
    /// magnitudes.
    #[test]
    fn solution_satisfies_model_and_cost() {
        let (grid, envelope, objective, mut problem) = setup(30, &JAC);
        let horizon = grid.intervals();
        assert_eq!(horizon, 8); // 1, 1, 2, 2, 4, 4, 8, 8
        let x0 = State::new(&[0.1, -0.05], &[0.3, 0.1]).unwrap();
        let u_prev = [1.0, -0.5];
        let mut refs = vec![[1.5, 0.0, G, 0.0, 0.2, 0.0]; horizon];
        refs[0][0] = 0.5;
        problem.set_initial_state(&x0);
        problem.set_previous_input(&u_prev);
        let rest = Trajectory::new(2, horizon);
        for (k, r) in refs.iter().enumerate() {
            problem.set_reference(k, r);
            problem.set_stage(k, &Y0, &JAC, &rest, &x0);
        }
        let (outcome, iterations) = problem.solve(true);
        assert_eq!(outcome, QpOutcome::Solved);
        assert!(iterations > 0);
        let mut traj = Trajectory::new(2, horizon);
        problem.read_inputs(&mut traj);
        traj.rollout(&x0, &grid);
        let mut outputs = vec![[0.0; 6]; horizon];
        for (k, out) in outputs.iter_mut().enumerate() {
            for i in 0..2 {
                let (q, qd) = problem.state(k + 1, i);
                assert!(
                    (q - traj.q(k + 1)[i]).abs() < 1e-6 && (qd - traj.qd(k + 1)[i]).abs() < 1e-6
                );
                assert!(problem.slack(k + 1, i).abs() < 1e-6);
            }
            *out = problem.output(k);
            let f_x = traj.qdd(k)[0] - G * traj.q(k)[1];
            assert!((out[0] - f_x).abs() < 1e-6, "stage {k}");
            assert!((out[4] - traj.qd(k)[1]).abs() < 1e-6);
            assert!((out[2] - G).abs() < 1e-6);
        }
        let constant: f64 = refs
            .iter()
            .enumerate()
            .map(|(k, r)| {
                grid.steps(k) as f64
                    * (0..6)
                        .map(|c| objective.output[c] * r[c] * r[c])
                        .sum::<f64>()
            })
            .sum::<f64>()
            + (0..2)
                .map(|i| objective.input_rate[i] * u_prev[i] * u_prev[i])
                .sum::<f64>();
        let qp = problem.objective_value() + constant;
        let direct = objective.evaluate(&traj, &grid, &outputs, &refs, &u_prev);
        assert!(
            (qp - direct).abs() < 1e-6 * direct.max(1.0),
            "{qp} vs {direct}"
        );
        for i in 0..2 {
            let b = envelope.qp_bounds(i);
            let (q, qd) = problem.state(horizon, i);
            assert!(qd * qd <= 2.0 * b.brake_up * (b.q.1 - q) + 1e-6);
            assert!(qd * qd <= 2.0 * b.brake_down * (q - b.q.0) + 1e-6);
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
        let rest = Trajectory::new(2, grid.intervals());
        for k in 0..grid.intervals() {
            problem.set_reference(k, &Y0);
            problem.set_stage(k, &Y0, &JAC, &rest, &x0);
        }
        assert_eq!(problem.solve(true).0, QpOutcome::Solved);
        let mut traj = Trajectory::new(2, grid.intervals());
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
        for k in 1..=grid.intervals() {
            assert!(problem.slack(k, 1).abs() < 1e-6);
        }
        // At the optimum every slack is the smallest that admits the
        // rolled-out state, which is what the nonlinear cost charges.
        traj.rollout(&x0, &grid);
        for k in 1..=grid.intervals() {
            for i in 0..2 {
                let terminal = k == grid.intervals();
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
        let horizon = grid.intervals();
        let rest = Trajectory::new(2, horizon);
        let x0 = State::new(&[0.0, 0.1], &[0.2, 0.0]).unwrap();
        let jac = [1.0, -9.0, 0.8];
        let r = [0.8, 0.0, G, 0.0, 0.0, 0.0];
        let mut fresh = setup(10, &jac).3;
        updated.solve(true);
        for p in [&mut updated, &mut fresh] {
            p.set_initial_state(&x0);
            for k in 0..horizon {
                p.set_reference(k, &r);
                p.set_stage(k, &Y0, &jac, &rest, &x0);
            }
            assert_eq!(p.solve(true).0, QpOutcome::Solved);
        }
        let (mut a, mut b) = (Trajectory::new(2, horizon), Trajectory::new(2, horizon));
        updated.read_inputs(&mut a);
        fresh.read_inputs(&mut b);
        let diff = a.max_input_change(&b, &[1.0, 1.0]);
        // Both are solved to 1e-7 but equilibrated differently (measured
        // difference 2e-8 m/s²); a misplaced entry would change inputs by O(0.1).
        assert!(diff < 1e-6, "{diff}");
    }
}
