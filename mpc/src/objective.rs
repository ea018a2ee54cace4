//! The MPC cost of [`crate::Weights`], with the DoF weights already divided
//! by the squared half-ranges. The QP's `P` and `q` are built from these
//! same numbers, and the nonlinear cost (SQP merit, [`crate::Mpc::plan_cost`])
//! is evaluated with them.

use crate::grid::TimeGrid;
use crate::plan::Trajectory;
use crate::safety::{Envelope, QpBounds};
use crate::settings::Settings;
use crate::state::MAX_DOF;

/// Indices of the roll and pitch body rates in `y`, the axes of the
/// tilt-rate penalty.
pub(crate) const TILT_AXES: [usize; 2] = [3, 4];

/// Cost per unit of a state-bound slack `ξ` (a violation of one half-range
/// of position or velocity) per node: larger than any multiplier of the
/// bounds in these QPs, so the penalty is exact.
pub(crate) const STATE_SLACK_PENALTY: f64 = 1e4;

/// Scaled weights of the cost.
#[derive(Clone, Debug)]
pub(crate) struct Objective {
    pub dof: usize,
    /// Output tracking weights `[w_f, w_ω]`.
    pub output: [f64; 6],
    pub position: [f64; MAX_DOF],
    pub velocity: [f64; MAX_DOF],
    pub input: [f64; MAX_DOF],
    pub input_rate: [f64; MAX_DOF],
    pub terminal_position: [f64; MAX_DOF],
    pub terminal_velocity: [f64; MAX_DOF],
    /// `(threshold, penalty)` of the tilt-rate excess.
    pub tilt: Option<(f64, f64)>,
    /// QP bounds and `(q, qd)` half-ranges of every DoF, for the penalty
    /// of [`STATE_SLACK_PENALTY`].
    bounds: [Option<(QpBounds, f64, f64)>; MAX_DOF],
}

impl Objective {
    pub fn new(settings: &Settings, envelope: &Envelope) -> Self {
        let w = settings.weights();
        let mut o = Objective {
            dof: envelope.dof(),
            output: [
                w.specific_force[0],
                w.specific_force[1],
                w.specific_force[2],
                w.body_rate[0],
                w.body_rate[1],
                w.body_rate[2],
            ],
            position: [0.0; MAX_DOF],
            velocity: [0.0; MAX_DOF],
            input: [0.0; MAX_DOF],
            input_rate: [0.0; MAX_DOF],
            terminal_position: [0.0; MAX_DOF],
            terminal_velocity: [0.0; MAX_DOF],
            tilt: settings
                .tilt_rate_limit()
                .map(|limit| (limit, settings.tilt_rate_penalty())),
            bounds: [None; MAX_DOF],
        };
        for i in 0..o.dof {
            let (sq, sqd, sqdd) = envelope.half_ranges(i);
            o.bounds[i] = Some((envelope.qp_bounds(i), sq, sqd));
            o.position[i] = w.position / (sq * sq);
            o.velocity[i] = w.velocity / (sqd * sqd);
            o.input[i] = w.input / (sqdd * sqdd);
            o.input_rate[i] = w.input_rate / (sqdd * sqdd);
            o.terminal_position[i] = w.terminal_position / (sq * sq);
            o.terminal_velocity[i] = w.terminal_velocity / (sqd * sqd);
        }
        o
    }

    /// Whether the jerk term is present.
    pub fn has_input_rate(&self) -> bool {
        self.input_rate[..self.dof].iter().any(|&w| w > 0.0)
    }

    /// Tracking cost plus tilt-rate penalty of one output sample.
    pub fn output_cost(&self, y: &[f64; 6], r: &[f64; 6]) -> f64 {
        let mut c: f64 = (0..6).map(|j| self.output[j] * (y[j] - r[j]).powi(2)).sum();
        if let Some((limit, rho)) = self.tilt {
            for a in TILT_AXES {
                c += rho * ((y[a] - r[a]).abs() - limit).max(0.0);
            }
        }
        c
    }

    /// The smallest slack `ξ ≥ 0` that admits `(q, qd)` of DoF `i` in the
    /// QP's soft bounds (and, at the last node, in its stoppability cones).
    pub fn slack(&self, i: usize, q: f64, qd: f64, terminal: bool) -> f64 {
        let Some((b, sq, sqd)) = self.bounds[i] else {
            return 0.0;
        };
        let mut xi = ((q - b.q.1) / sq)
            .max((b.q.0 - q) / sq)
            .max((qd - b.qd.1) / sqd)
            .max((b.qd.0 - qd) / sqd);
        if terminal {
            let up = q + qd * qd / (2.0 * b.brake_up) - b.q.1;
            let down = b.q.0 - (q - qd * qd / (2.0 * b.brake_down));
            xi = xi.max(up / sq).max(down / sq);
        }
        xi.max(0.0)
    }

    /// Full cost of a trajectory on `grid` whose outputs at the nodes are
    /// `outputs[k]`, against the references `refs[k]`, after the command
    /// `u_prev`. Each interval's stage cost counts once per step it spans
    /// (the jerk term once per input change); state-bound violations cost
    /// [`STATE_SLACK_PENALTY`] per unit of [`Objective::slack`], as in the QP.
    pub fn evaluate(
        &self,
        traj: &Trajectory,
        grid: &TimeGrid,
        outputs: &[[f64; 6]],
        refs: &[[f64; 6]],
        u_prev: &[f64],
    ) -> f64 {
        let n = self.dof;
        let horizon = outputs.len();
        let mut cost = 0.0;
        for k in 0..horizon {
            let weight = grid.steps(k) as f64;
            let mut stage = self.output_cost(&outputs[k], &refs[k]);
            let u = traj.qdd(k);
            let before = if k == 0 { u_prev } else { traj.qdd(k - 1) };
            let (q, qd) = (traj.q(k + 1), traj.qd(k + 1));
            for i in 0..n {
                stage += self.input[i] * u[i] * u[i]
                    + self.position[i] * q[i] * q[i]
                    + self.velocity[i] * qd[i] * qd[i];
                cost += self.input_rate[i] * (u[i] - before[i]).powi(2)
                    + STATE_SLACK_PENALTY * self.slack(i, q[i], qd[i], k + 1 == horizon);
            }
            cost += weight * stage;
        }
        let (q, qd) = (traj.q(horizon), traj.qd(horizon));
        for i in 0..n {
            cost +=
                self.terminal_position[i] * q[i] * q[i] + self.terminal_velocity[i] * qd[i] * qd[i];
        }
        cost
    }
}
