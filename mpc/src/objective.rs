//! The MPC cost of [`crate::Weights`], with the DoF weights already divided
//! by the squared half-ranges. The QP's `P` and `q` are built from these
//! same numbers, and the nonlinear cost (SQP merit, [`crate::Mpc::plan_cost`])
//! is evaluated with them.

use crate::grid::TimeGrid;
use crate::plan::Trajectory;
use crate::safety::{Envelope, QpBounds};
use crate::settings::{CueObjective, Settings};
use crate::state::MAX_DOF;

/// Indices of the body rates in `y`, the axes of the false-rotation
/// penalty.
pub(crate) const ROTATION_AXES: [usize; 3] = [3, 4, 5];

/// Relative margin of the QP's false-rotation limit below
/// [`crate::Settings::false_rotation_limit`]: the plant's exact rates differ
/// from the QP's linearised ones by a little, and a plan riding the limit
/// exactly would cross the perception threshold by that little.
const ROTATION_MARGIN: f64 = 0.02;

/// Cost per unit of a state-bound slack `ξ` (a violation of one half-range
/// of position or velocity) per node: larger than any multiplier of the
/// bounds in these QPs, so the penalty is exact.
pub(crate) const STATE_SLACK_PENALTY: f64 = 1e6;

/// Scaled weights of the cost.
#[derive(Clone, Debug)]
pub(crate) struct Objective {
    pub dof: usize,
    /// Output tracking weights `[w_f, w_ω]`.
    pub output: [f64; 6],
    /// Weights of the rate of the tracking error, `[w_ḟ, w_ω̇]`.
    pub error_rate: [f64; 6],
    pub position: [f64; MAX_DOF],
    pub velocity: [f64; MAX_DOF],
    pub input: [f64; MAX_DOF],
    pub input_rate: [f64; MAX_DOF],
    pub terminal_position: [f64; MAX_DOF],
    pub terminal_velocity: [f64; MAX_DOF],
    /// `(threshold, penalty per s)` of the false-rotation excess.
    pub rotation: Option<(f64, f64)>,
    /// QP bounds and `(q, qd)` half-ranges of every DoF, for the penalty
    /// of [`STATE_SLACK_PENALTY`].
    bounds: [Option<(QpBounds, f64, f64)>; MAX_DOF],
    /// Whether each DoF's position bounds are in the QP
    /// ([`Envelope::is_boxed`]).
    boxed: [bool; MAX_DOF],
}

impl Objective {
    pub fn new(settings: &Settings, envelope: &Envelope) -> Self {
        let w = settings.weights();
        let mut o = Objective {
            dof: envelope.dof(),
            // The perceived objective tracks the perceived signals instead
            // (`crate::perceived_rows`).
            output: if settings.objective() == CueObjective::Perceived {
                [0.0; 6]
            } else {
                w.tracking()
            },
            error_rate: w.error_rate(),
            position: [0.0; MAX_DOF],
            velocity: [0.0; MAX_DOF],
            input: [0.0; MAX_DOF],
            input_rate: [0.0; MAX_DOF],
            terminal_position: [0.0; MAX_DOF],
            terminal_velocity: [0.0; MAX_DOF],
            rotation: settings.false_rotation_limit().map(|limit| {
                (
                    limit * (1.0 - ROTATION_MARGIN),
                    settings.false_rotation_penalty(),
                )
            }),
            bounds: [None; MAX_DOF],
            boxed: [true; MAX_DOF],
        };
        for i in 0..o.dof {
            let (sq, sqd, sqdd) = envelope.half_ranges(i);
            o.bounds[i] = Some((envelope.qp_bounds(i), sq, sqd));
            o.boxed[i] = envelope.is_boxed(i);
            o.position[i] = w.position / (sq * sq);
            o.velocity[i] = w.velocity / (sqd * sqd);
            o.input[i] = w.input / (sqdd * sqdd);
            o.input_rate[i] = w.input_rate / (sqdd * sqdd);
            o.terminal_position[i] = w.terminal_position / (sq * sq);
            o.terminal_velocity[i] = w.terminal_velocity / (sqd * sqd);
        }
        o
    }

    /// Tracking cost plus false-rotation penalty of one output sample, per s.
    pub fn output_cost(&self, y: &[f64; 6], r: &[f64; 6]) -> f64 {
        let mut c: f64 = (0..6).map(|j| self.output[j] * (y[j] - r[j]).powi(2)).sum();
        if let Some((limit, rho)) = self.rotation {
            for a in ROTATION_AXES {
                c += rho * ((y[a] - r[a]).abs() - limit).max(0.0);
            }
        }
        c
    }

    /// The smallest slack `ξ ≥ 0` that admits `(q, qd)` of DoF `i` in the
    /// QP's soft bounds (and, at the last node, in its stoppability cones;
    /// velocity only for a DoF without a position box).
    pub fn slack(&self, i: usize, q: f64, qd: f64, terminal: bool) -> f64 {
        let Some((b, sq, sqd)) = self.bounds[i] else {
            return 0.0;
        };
        let mut xi = ((qd - b.qd.1) / sqd).max((b.qd.0 - qd) / sqd);
        if !self.boxed[i] {
            return xi.max(0.0);
        }
        xi = xi.max((q - b.q.1) / sq).max((b.q.0 - q) / sq);
        if terminal {
            let up = q + qd * qd / (2.0 * b.brake_up) - b.q.1;
            let down = b.q.0 - (q - qd * qd / (2.0 * b.brake_down));
            xi = xi.max(up / sq).max(down / sq);
        }
        xi.max(0.0)
    }

    /// Full cost of a trajectory on `grid` whose outputs at the nodes are
    /// `outputs[k]`, against the references `refs[k]`, after the command
    /// `u_prev` that left the tracking error `e_prev`. Each stage's cost is
    /// weighted by its length in s (the cost is an integral over time), the
    /// jerk term of each input change by one over the spacing of the two
    /// inputs (so it is `∫ (dqdd/dt)² dt` of the inputs joined at their
    /// middles); state-bound violations cost [`STATE_SLACK_PENALTY`] per
    /// unit of [`Objective::slack`], as in the QP.
    pub fn evaluate(
        &self,
        traj: &Trajectory,
        grid: &TimeGrid,
        outputs: &[[f64; 6]],
        refs: &[[f64; 6]],
        u_prev: &[f64],
        e_prev: &[f64; 6],
    ) -> f64 {
        let n = self.dof;
        let stages = outputs.len();
        let mut cost = 0.0;
        let mut e_before = *e_prev;
        for k in 0..stages {
            let weight = grid.duration(k);
            let spacing = grid.input_spacing(k);
            let node_spacing = grid.node_spacing(k);
            for c in 0..6 {
                let e = outputs[k][c] - refs[k][c];
                cost += self.error_rate[c] / node_spacing * (e - e_before[c]).powi(2);
                e_before[c] = e;
            }
            let mut stage = self.output_cost(&outputs[k], &refs[k]);
            let u = traj.qdd(k);
            let before = if k == 0 { u_prev } else { traj.qdd(k - 1) };
            let (q, qd) = (traj.q(k + 1), traj.qd(k + 1));
            for i in 0..n {
                stage += self.input[i] * u[i] * u[i]
                    + self.position[i] * q[i] * q[i]
                    + self.velocity[i] * qd[i] * qd[i];
                cost += self.input_rate[i] / spacing * (u[i] - before[i]).powi(2)
                    + STATE_SLACK_PENALTY * self.slack(i, q[i], qd[i], k + 1 == stages);
            }
            cost += weight * stage;
        }
        let (q, qd) = (traj.q(stages), traj.qd(stages));
        for i in 0..n {
            cost +=
                self.terminal_position[i] * q[i] * q[i] + self.terminal_velocity[i] * qd[i] * qd[i];
        }
        cost
    }
}
