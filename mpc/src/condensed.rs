//! Condensed QP (evaluation): the states are eliminated, the inputs and
//! tilt slacks are the only variables; `P = P_const + 2 MᵀWM` with the
//! output sensitivities `M` (6N × nN) formed each step and multiplied with
//! faer. Same cost and constraints as [`crate::problem`].

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;
use std::time::Instant;

use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use faer::{linalg::matmul::matmul, Accum, Mat, Par};

use crate::command::QpFailure;
use crate::csc::Triplets;
use crate::error::Error;
use crate::objective::{Objective, TILT_AXES};
use crate::plan::Trajectory;
use crate::problem::QpOutcome;
use crate::safety::{Envelope, QpBounds};
use crate::settings::Settings;
use crate::state::{State, MAX_DOF};

pub(crate) struct Condensed {
    n: usize,
    horizon: usize,
    dt: f64,
    tilt: Option<(f64, f64)>,
    objective: Objective,
    bounds: Vec<QpBounds>,
    jac_rows: Vec<usize>,
    jac_cols: Vec<usize>,
    jac: Vec<f64>,
    base: Vec<[f64; 6]>,
    refs: Vec<[f64; 6]>,
    x0: State,
    u_prev: [f64; MAX_DOF],
    p_const: Mat<f64>,
    m: Mat<f64>,
    wm: Mat<f64>,
    p: Mat<f64>,
    p_nz: Vec<f64>,
    a_nz: Vec<f64>,
    b: Vec<f64>,
    lin: Vec<f64>,
    /// Positions in `a_nz` of the tilt rows' input entries: per (k, axis,
    /// upper/lower), the entries over (j ≤ k, i).
    tilt_pos: Vec<usize>,
    tilt_row: usize,
    soc_row: usize,
    solver: DefaultSolver<f64>,
    deadline: Option<(Instant, Arc<AtomicU64>)>,
}

fn gq(k: usize, j: usize, dt: f64) -> f64 {
    if j < k {
        dt * dt * (k - j) as f64 - 0.5 * dt * dt
    } else {
        0.0
    }
}

impl Condensed {
    pub fn new(
        settings: &Settings,
        envelope: &Envelope,
        objective: &Objective,
        jac_rows: &[usize],
        jac_cols: &[usize],
        y0: &[f64; 6],
        jac: &[f64],
    ) -> Result<Self, Error> {
        let n = envelope.dof();
        let horizon = settings.horizon();
        let dt = settings.dt();
        let nu = n * horizon;
        let ns = if objective.tilt.is_some() {
            2 * horizon
        } else {
            0
        };
        let nz = nu + ns;
        let u = |k: usize, i: usize| k * n + i;
        let bounds: Vec<QpBounds> = (0..n).map(|i| envelope.qp_bounds(i)).collect();

        let mut p_const = Mat::<f64>::zeros(nu, nu);
        for i in 0..n {
            for k in 0..horizon {
                p_const[(u(k, i), u(k, i))] += 2.0 * (objective.input[i] + objective.input_rate[i]);
                if k > 0 {
                    p_const[(u(k - 1, i), u(k - 1, i))] += 2.0 * objective.input_rate[i];
                    p_const[(u(k - 1, i), u(k, i))] -= 2.0 * objective.input_rate[i];
                    p_const[(u(k, i), u(k - 1, i))] -= 2.0 * objective.input_rate[i];
                }
            }
            for k in 1..=horizon {
                let terminal = k == horizon;
                let wq = objective.position[i]
                    + if terminal {
                        objective.terminal_position[i]
                    } else {
                        0.0
                    };
                let wv = objective.velocity[i]
                    + if terminal {
                        objective.terminal_velocity[i]
                    } else {
                        0.0
                    };
                for j in 0..k {
                    for l in 0..k {
                        p_const[(u(j, i), u(l, i))] +=
                            2.0 * (wq * gq(k, j, dt) * gq(k, l, dt) + wv * dt * dt);
                    }
                }
            }
        }
        let mut p_tri = Triplets::default();
        for c in 0..nu {
            for r in 0..=c {
                p_tri.push(r, c, p_const[(r, c)]);
            }
        }
        let (p_matrix, _) = p_tri.build(nz, nz);

        let mut a = Triplets::default();
        let mut b = Vec::new();
        for k in 0..horizon {
            for i in 0..n {
                let bd = bounds[i];
                a.push(b.len(), u(k, i), 1.0);
                b.push(bd.qdd.1);
                a.push(b.len(), u(k, i), -1.0);
                b.push(-bd.qdd.0);
            }
        }
        for k in 1..=horizon {
            for i in 0..n {
                for sign in [1.0, -1.0] {
                    for j in 0..k {
                        a.push(b.len(), u(j, i), sign * gq(k, j, dt));
                    }
                    b.push(0.0);
                }
                for sign in [1.0, -1.0] {
                    for j in 0..k {
                        a.push(b.len(), u(j, i), sign * dt);
                    }
                    b.push(0.0);
                }
            }
        }
        let tilt_row = b.len();
        let mut tilt_ids = Vec::new();
        if objective.tilt.is_some() {
            for k in 0..horizon {
                for a_idx in 0..2 {
                    let s = nu + 2 * k + a_idx;
                    for sign in [1.0, -1.0] {
                        for j in 0..=k {
                            for i in 0..n {
                                tilt_ids.push(a.push(b.len(), u(j, i), sign));
                            }
                        }
                        a.push(b.len(), s, -1.0);
                        b.push(0.0);
                    }
                    a.push(b.len(), s, -1.0);
                    b.push(0.0);
                }
            }
        }
        let nonneg = b.len();
        let soc_row = b.len();
        for i in 0..n {
            for sign in [1.0, -1.0] {
                for j in 0..horizon {
                    a.push(b.len(), u(j, i), sign * gq(horizon, j, dt));
                }
                b.push(0.0);
                for j in 0..horizon {
                    a.push(b.len(), u(j, i), -2.0 * dt);
                }
                b.push(0.0);
                for j in 0..horizon {
                    a.push(b.len(), u(j, i), sign * gq(horizon, j, dt));
                }
                b.push(0.0);
            }
        }
        let (a_matrix, position) = a.build(b.len(), nz);
        let tilt_pos = tilt_ids.iter().map(|&t| position[t]).collect();
        let mut cones = vec![SupportedConeT::NonnegativeConeT(nonneg)];
        cones.extend((0..2 * n).map(|_| SupportedConeT::SecondOrderConeT(3)));
        let mut lin = vec![0.0; nz];
        if let Some((_, rho)) = objective.tilt {
            lin[nu..].fill(rho);
        }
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
        let p_nz = p_matrix.nzval.clone();
        let mut solver =
            DefaultSolver::new(&p_matrix, &lin, &a_matrix, &b, &cones, clarabel_settings)
                .map_err(|e| Error::Solver(e.to_string()))?;
        let deadline = settings.deadline().map(|_| {
            let epoch = Instant::now();
            let at = Arc::new(AtomicU64::new(u64::MAX));
            let shared = Arc::clone(&at);
            solver.set_termination_callback(move |_| {
                epoch.elapsed().as_nanos() as u64 > shared.load(Ordering::Relaxed)
            });
            (epoch, at)
        });
        let nnz = jac_rows.len();
        let mut c = Condensed {
            n,
            horizon,
            dt,
            tilt: objective.tilt,
            objective: objective.clone(),
            bounds,
            jac_rows: jac_rows.to_vec(),
            jac_cols: jac_cols.to_vec(),
            jac: vec![0.0; horizon * nnz],
            base: vec![[0.0; 6]; horizon],
            refs: vec![[0.0; 6]; horizon],
            x0: State::neutral(n).expect("n <= MAX_DOF"),
            u_prev: [0.0; MAX_DOF],
            p_const,
            m: Mat::zeros(6 * horizon, nu),
            wm: Mat::zeros(6 * horizon, nu),
            p: Mat::zeros(nu, nu),
            p_nz,
            a_nz,
            b,
            lin,
            tilt_pos,
            tilt_row,
            soc_row,
            solver,
            deadline,
        };
        let rest = Trajectory::new(n, horizon);
        let x0 = c.x0;
        for k in 0..horizon {
            c.set_stage(k, y0, jac, &rest, &x0);
        }
        Ok(c)
    }

    pub fn set_initial_state(&mut self, x0: &State) {
        self.x0 = *x0;
    }

    pub fn set_stage(
        &mut self,
        k: usize,
        ybar: &[f64; 6],
        jac: &[f64],
        traj: &Trajectory,
        _x0: &State,
    ) {
        let n = self.n;
        let nnz = self.jac_rows.len();
        let mut base = *ybar;
        for e in 0..nnz {
            let col = self.jac_cols[e];
            let i = col % n;
            let bar = match col / n {
                0 => traj.q(k)[i],
                1 => traj.qd(k)[i],
                _ => traj.qdd(k)[i],
            };
            base[self.jac_rows[e]] -= jac[e] * bar;
        }
        self.base[k] = base;
        self.jac[k * nnz..(k + 1) * nnz].copy_from_slice(jac);
    }

    pub fn set_reference(&mut self, k: usize, r: &[f64; 6]) {
        self.refs[k] = *r;
    }

    pub fn set_previous_input(&mut self, u_prev: &[f64]) {
        self.u_prev[..u_prev.len()].copy_from_slice(u_prev);
    }

    pub fn arm_deadline(&self, at: Instant) {
        if let Some((epoch, shared)) = &self.deadline {
            let nanos = at.saturating_duration_since(*epoch).as_nanos();
            shared.store(nanos.min(u64::MAX as u128) as u64, Ordering::Relaxed);
        }
    }

    fn assemble(&mut self) {
        let (n, horizon, dt) = (self.n, self.horizon, self.dt);
        let nu = n * horizon;
        let nnz = self.jac_rows.len();
        let o = &self.objective;
        let x0 = self.x0;
        let free_q = |k: usize, i: usize| x0.q()[i] + k as f64 * dt * x0.qd()[i];
        let free_qd = |i: usize| x0.qd()[i];
        // Output sensitivities and offsets.
        self.m.as_mut().fill(0.0);
        let mut d = vec![[0.0; 6]; horizon];
        for k in 0..horizon {
            let jac = &self.jac[k * nnz..(k + 1) * nnz];
            d[k] = self.base[k];
            for e in 0..nnz {
                let (row, col, v) = (self.jac_rows[e], self.jac_cols[e], jac[e]);
                let i = col % n;
                let r = 6 * k + row;
                match col / n {
                    0 => {
                        d[k][row] += v * free_q(k, i);
                        for j in 0..k {
                            self.m[(r, j * n + i)] += v * gq(k, j, dt);
                        }
                    }
                    1 => {
                        d[k][row] += v * free_qd(i);
                        for j in 0..k {
                            self.m[(r, j * n + i)] += v * dt;
                        }
                    }
                    _ => self.m[(r, k * n + i)] += v,
                }
            }
        }
        // P = P_const + 2 MᵀWM via faer.
        for r in 0..6 * horizon {
            let w = (2.0 * o.output[r % 6]).sqrt();
            for c in 0..nu {
                self.wm[(r, c)] = w * self.m[(r, c)];
            }
        }
        self.p.copy_from(&self.p_const);
        matmul(
            self.p.as_mut(),
            Accum::Add,
            self.wm.transpose(),
            self.wm.as_ref(),
            1.0,
            Par::Seq,
        );
        let mut idx = 0;
        for c in 0..nu {
            for r in 0..=c {
                self.p_nz[idx] = self.p[(r, c)];
                idx += 1;
            }
        }
        // q = 2 MᵀW(d − r) + washout and jerk terms.
        for c in 0..nu {
            let mut acc = 0.0;
            for k in 0..horizon {
                for row in 0..6 {
                    acc += self.m[(6 * k + row, c)]
                        * 2.0
                        * o.output[row]
                        * (d[k][row] - self.refs[k][row]);
                }
            }
            let (j, i) = (c / n, c % n);
            for k in (j + 1)..=horizon {
                let terminal = k == horizon;
                let wq = o.position[i]
                    + if terminal {
                        o.terminal_position[i]
                    } else {
                        0.0
                    };
                let wv = o.velocity[i]
                    + if terminal {
                        o.terminal_velocity[i]
                    } else {
                        0.0
                    };
                acc += 2.0 * (wq * free_q(k, i) * gq(k, j, dt) + wv * free_qd(i) * dt);
            }
            if j == 0 {
                acc -= 2.0 * o.input_rate[i] * self.u_prev[i];
            }
            self.lin[c] = acc;
        }
        // b: state bounds, tilt rows, terminal cones.
        let mut row = 2 * nu;
        for k in 1..=horizon {
            for i in 0..n {
                let bd = self.bounds[i];
                self.b[row] = bd.q.1 - free_q(k, i);
                self.b[row + 1] = -(bd.q.0 - free_q(k, i));
                self.b[row + 2] = bd.qd.1 - free_qd(i);
                self.b[row + 3] = -(bd.qd.0 - free_qd(i));
                row += 4;
            }
        }
        if let Some((limit, _)) = self.tilt {
            let mut pos = 0;
            for k in 0..horizon {
                for (a_idx, &axis) in TILT_AXES.iter().enumerate() {
                    let row = self.tilt_row + 3 * (2 * k + a_idx);
                    let r = 6 * k + axis;
                    for (sign, offset) in [(1.0, 0), (-1.0, 1)] {
                        for j in 0..=k {
                            for i in 0..n {
                                self.a_nz[self.tilt_pos[pos]] = sign * self.m[(r, j * n + i)];
                                pos += 1;
                            }
                        }
                        self.b[row + offset] = limit + sign * (self.refs[k][axis] - d[k][axis]);
                    }
                }
            }
        }
        for i in 0..n {
            let bd = self.bounds[i];
            let (q_n, qd_n) = (free_q(horizon, i), free_qd(i));
            let row = self.soc_row + 6 * i;
            self.b[row] = bd.q.1 + 2.0 * bd.brake_up - q_n;
            self.b[row + 1] = 2.0 * qd_n;
            self.b[row + 2] = bd.q.1 - 2.0 * bd.brake_up - q_n;
            self.b[row + 3] = -bd.q.0 + 2.0 * bd.brake_down + q_n;
            self.b[row + 4] = 2.0 * qd_n;
            self.b[row + 5] = -bd.q.0 - 2.0 * bd.brake_down + q_n;
        }
    }

    pub fn solve(&mut self, _update_a: bool) -> (QpOutcome, u32) {
        self.assemble();
        let updated = self
            .solver
            .update_P(&self.p_nz)
            .and_then(|()| self.solver.update_A(&self.a_nz))
            .and_then(|()| self.solver.update_b(&self.b))
            .and_then(|()| self.solver.update_q(&self.lin));
        if updated.is_err() {
            return (QpOutcome::Failed(QpFailure::Numerical), 0);
        }
        self.solver.solve();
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

    pub fn read_inputs(&self, traj: &mut Trajectory) {
        let x = &self.solver.solution.x;
        for k in 0..self.horizon {
            for (i, u) in traj.qdd_mut(k).iter_mut().enumerate() {
                *u = x[k * self.n + i];
            }
        }
    }
}
