//! The MPC's QP in stage form for the Riccati solver of `cuegen-qp`: the
//! same problem as [`crate::problem`] (same cost, rows, slacks and
//! terminal conditions), written on the augmented state
//! `x̃_k = (q_k, q̇_k, u_{k−1})` so that every term is local to one stage.
//!
//! Stage `k` owns `z_k = (u_k, q_k, q̇_k, u_{k−1})`; `x̃_0 = (q_0, q̇_0,
//! u_prev)` is data. The output `y_k = J_k (q_k, q̇_k, u_k) + c_k` is
//! substituted into the cost; the error-rate term's `y_{k−1}` comes from
//! `x̃_k` by inverting one integrator step (`q̇_{k−1} = q̇_k − h u_{k−1}`,
//! `q_{k−1} = q_k − h q̇_k + h²/2 u_{k−1}`), exact on the dynamics. The
//! node rows of `k` (state bounds with `ξ_k`, leg rows with `η_k`, the
//! leg acceleration rows on `u_{k−1}`) and the terminal braking conditions
//! (quadratic rows `(q̇/√(2a))² ≤ hi − q + s_q ξ` per side, and per leg)
//! are rows of stage `k`; the false-rotation rows of `y_k` with `σ_k` too.
//! Rows are divided by their slack's scale, so every slack enters with
//! coefficient 1 and the rows are of order one.
//!
//! The linearisation is stored per stage and the QP's values are written
//! from it before every solve; nothing allocates after [`StageProblem::new`].

use std::time::{Duration, Instant};

use cuegen_runtime::Legs;
use qp::{Builder, Outcome, QuadId, RiccatiSolver, RowId, SlackId, StageQp};

use crate::error::Error;
use crate::grid::TimeGrid;
use crate::leg_rows::{LegBounds, LegLinearisation, LEGS};
use crate::objective::{Objective, ROTATION_AXES, STATE_SLACK_PENALTY};
use crate::perceived_rows::{PerceivedRows, CHANNELS, OFFSET, STATES};
use crate::plan::Trajectory;
use crate::safety::Envelope;
use crate::settings::CueObjective;
use crate::settings::Settings;
use crate::state::{State, MAX_DOF};

/// Rows and slacks of one node's legs.
struct NodeLegs {
    eta: SlackId,
    /// Length, speed and acceleration row of every leg.
    rows: [[RowId; 3]; LEGS],
}

/// The QP in stage form and the Riccati solver.
pub(crate) struct StageProblem {
    qp: StageQp,
    solver: RiccatiSolver,
    n: usize,
    objective: Objective,
    envelope_bounds: Vec<crate::safety::QpBounds>,
    half_ranges: Vec<(f64, f64, f64)>,
    durations: Vec<f64>,
    node_spacing: Vec<f64>,
    input_spacing: Vec<f64>,
    jac_rows: Vec<usize>,
    jac_cols: Vec<usize>,
    /// Per stage: the Jacobian values and the offsets `c_k = ȳ − J w̄`.
    jac: Vec<f64>,
    offsets: Vec<[f64; 6]>,
    refs: Vec<[f64; 6]>,
    e_prev: [f64; 6],
    input_rows: Vec<RowId>,
    /// Per node and DoF: the position row (boxed DoFs only) and the
    /// velocity row.
    state_rows: Vec<(Option<RowId>, RowId)>,
    rotation: Vec<Option<(SlackId, RowId)>>,
    rotation_limit: f64,
    terminal: Vec<Option<[QuadId; 2]>>,
    legs: Option<LegState>,
    perceived: Option<Vestibular>,
    deadline: Option<Instant>,
    last_times: (Duration, Duration),
    scratch: Vec<(usize, f64)>,
    /// Per index of `z`: one past its entry in the merged `scratch`, or 0
    /// (all 0 between merges).
    merged_at: Vec<usize>,
}

/// What an entry of a vestibular state's dynamics row holds.
#[derive(Clone, Copy)]
enum VestibularEntry {
    /// `Ad'[s][j]` of channel `c`.
    State { c: usize, s: usize, j: usize },
    /// `β` of channel `c` times the Jacobian entry `e` of its output (in
    /// the channel's first state's row).
    Output { c: usize, e: usize },
}

/// Channel `c` over stage `k` in the nodes' bases `w_k = H_k v_k`: `H_0 =
/// I` and `H_{k+1}` the Householder reflection with `H_{k+1} Bd_k = β e₁`,
/// so that the stage's output enters one state of each channel, not all
/// of them (on Sapphire Space 108 entries of `F` instead of 270).
#[derive(Clone, Copy, Default)]
struct ChannelStage {
    /// `H_{k+1} Ad_k H_k`, row-major.
    ad: [f64; 9],
    /// `β`.
    beta: f64,
    /// `C H_{k+1}`: the perceived signal of node `k+1` from `w_{k+1}`.
    out: [f64; 3],
}

/// The perceived objective in stage form: the driver's vestibular states
/// `v` (in the nodes' bases of [`ChannelStage`]) as the last part of `x̃`,
/// `v_{k+1} = Ad v_k + Bd (y_k − g)` in the dynamics with `y_k`
/// substituted, the tracking cost and the false-cue bands on the states
/// of node `k+1` in stage `k+1`.
struct Vestibular {
    rows: PerceivedRows,
    /// Per stage and channel, the dynamics in the nodes' bases.
    stages: Vec<[ChannelStage; CHANNELS]>,
    /// The vestibular entries of every stage's `F` (the same in every
    /// stage), from position `first` on.
    entries: Vec<VestibularEntry>,
    first: usize,
    /// The false-cue band of node `k+1` and channel `c`, at `6k + c`.
    bands: Vec<RowId>,
}

/// The Householder reflection `H` (`n × n`, row-major, `n = b.len() ≤ 3`)
/// with `H b = β e₁`, and `β`.
fn reflector(b: &[f64]) -> ([f64; 9], f64) {
    let n = b.len();
    let norm = b.iter().map(|x| x * x).sum::<f64>().sqrt();
    let beta = if b[0] >= 0.0 { -norm } else { norm };
    let mut u = [0.0; 3];
    u[..n].copy_from_slice(b);
    u[0] -= beta;
    let uu: f64 = u.iter().map(|x| x * x).sum();
    let mut h = [0.0; 9];
    for i in 0..n {
        h[i * n + i] = 1.0;
        if uu > 0.0 {
            for j in 0..n {
                h[i * n + j] -= 2.0 * u[i] * u[j] / uu;
            }
        }
    }
    (h, if uu > 0.0 { beta } else { b[0] })
}

/// `a b` of two `n × n` row-major matrices.
fn product(a: &[f64; 9], b: &[f64; 9], n: usize) -> [f64; 9] {
    let mut p = [0.0; 9];
    for i in 0..n {
        for j in 0..n {
            p[i * n + j] = (0..n).map(|l| a[i * n + l] * b[l * n + j]).sum();
        }
    }
    p
}

/// The channels' dynamics of every stage of `rows` in the nodes' bases.
fn node_bases(rows: &PerceivedRows, stages: usize) -> Vec<[ChannelStage; CHANNELS]> {
    let identity = |n: usize| {
        let mut h = [0.0; 9];
        for i in 0..n {
            h[i * n + i] = 1.0;
        }
        h
    };
    let mut before: [[f64; 9]; CHANNELS] = std::array::from_fn(|c| identity(rows.stage(0, c).n));
    (0..stages)
        .map(|k| {
            let mut out = [ChannelStage::default(); CHANNELS];
            for (c, slot) in out.iter_mut().enumerate() {
                let d = rows.stage(k, c);
                let n = d.n;
                let (after, beta) = reflector(&d.bd);
                let mut ad = [0.0; 9];
                ad[..n * n].copy_from_slice(&d.ad);
                slot.ad = product(&product(&after, &ad, n), &before[c], n);
                slot.beta = beta;
                for j in 0..n {
                    // `H` is symmetric.
                    slot.out[j] = (0..n).map(|i| d.c[i] * after[i * n + j]).sum();
                }
                before[c] = after;
            }
            out
        })
        .collect()
}

/// The leg rows and their linearisation.
struct LegState {
    bounds: LegBounds,
    lin: LegLinearisation,
    nodes: Vec<NodeLegs>,
    terminal: [[QuadId; 2]; LEGS],
}

impl StageProblem {
    /// Builds the QP as [`crate::problem::Problem::new`] does, in stage
    /// form.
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
        let m = grid.stages();
        let (u, q, qd) = (|i| i, |i| n + i, |i| 2 * n + i);
        let up = |i| 3 * n + i;
        let vest = |s| 4 * n + s;
        let perceived = settings.objective() == CueObjective::Perceived;
        let nx = 3 * n + if perceived { STATES } else { 0 };
        let mut b = Builder::new(m, nx, n);
        for k in 0..m {
            for i in 0..n {
                for (r, c) in [
                    (i, q(i)),
                    (i, qd(i)),
                    (i, u(i)),
                    (n + i, qd(i)),
                    (n + i, u(i)),
                    (2 * n + i, u(i)),
                ] {
                    b.dynamics_entry(k, r, c);
                }
            }
        }
        // The outputs' pattern in `z`.
        let output_pattern = |row: usize| -> Vec<usize> {
            (0..jac_rows.len())
                .filter(|&e| jac_rows[e] == row)
                .map(|e| output_pattern_col(jac_cols[e], n))
                .collect()
        };
        let perceived = perceived.then(|| {
            let rows = PerceivedRows::new(
                settings.perception(),
                settings.weights(),
                grid,
                settings.dt(),
            );
            let mut entries = Vec::new();
            for c in 0..CHANNELS {
                let order = rows.stage(0, c).n;
                for s in 0..order {
                    entries.extend((0..order).map(|j| VestibularEntry::State { c, s, j }));
                }
                entries.extend(
                    (0..jac_rows.len())
                        .filter(|&e| jac_rows[e] == c)
                        .map(|e| VestibularEntry::Output { c, e }),
                );
            }
            let first = 6 * n;
            for k in 0..m {
                for &entry in &entries {
                    let (row, col) = match entry {
                        VestibularEntry::State { c, s, j } => (OFFSET[c] + s, vest(OFFSET[c] + j)),
                        VestibularEntry::Output { c, e } => {
                            (OFFSET[c], output_pattern_col(jac_cols[e], n))
                        }
                    };
                    let pos = b.dynamics_entry(k, 3 * n + row, col);
                    debug_assert!(pos >= first);
                }
            }
            let mut bands = Vec::with_capacity(CHANNELS * m);
            for k in 0..m {
                for (c, &start) in OFFSET[..CHANNELS].iter().enumerate() {
                    let tau = b.slack(k + 1, rows.penalty(k, c));
                    let pattern: Vec<usize> =
                        (0..rows.stage(k, c).n).map(|j| vest(start + j)).collect();
                    bands.push(b.row(k + 1, &pattern, Some((tau, 1.0))));
                }
            }
            Vestibular {
                stages: node_bases(&rows, m),
                rows,
                entries,
                first,
                bands,
            }
        });
        let mut input_rows = Vec::new();
        let mut rotation = Vec::new();
        let mut state_rows = Vec::new();
        let mut terminal = Vec::new();
        let rotation_on = objective.rotation.is_some();
        for k in 0..=m {
            if k < m {
                for i in 0..n {
                    input_rows.push(b.row(k, &[u(i)], None));
                }
                for &axis in &ROTATION_AXES {
                    rotation.push(rotation_on.then(|| {
                        let sigma = b.slack(k, 0.0);
                        (sigma, b.row(k, &output_pattern(axis), Some((sigma, 1.0))))
                    }));
                }
            }
            if k == 0 {
                continue;
            }
            for i in 0..n {
                let xi = b.slack(k, STATE_SLACK_PENALTY);
                let position = envelope
                    .is_boxed(i)
                    .then(|| b.row(k, &[q(i)], Some((xi, 1.0))));
                let velocity = b.row(k, &[qd(i)], Some((xi, 1.0)));
                state_rows.push((position, velocity));
                if k == m {
                    terminal.push(
                        envelope
                            .is_boxed(i)
                            .then(|| [0, 1].map(|_| b.quad(k, &[qd(i)], &[q(i)], Some((xi, 1.0))))),
                    );
                }
            }
        }
        let leg_state = legs.map(|legs| {
            let lin = LegLinearisation::new(legs);
            let leg_pattern = |j: usize, at: &dyn Fn(usize) -> usize| -> Vec<usize> {
                (0..lin.jac_rows.len())
                    .filter(|&e| lin.jac_rows[e] == j)
                    .map(|e| at(lin.jac_cols[e]))
                    .collect()
            };
            let mut nodes = Vec::new();
            for k in 1..=m {
                let eta = b.slack(k, STATE_SLACK_PENALTY);
                let rows = std::array::from_fn(|j| {
                    let on_q = leg_pattern(j, &q);
                    let speed: Vec<usize> =
                        on_q.iter().copied().chain(leg_pattern(j, &qd)).collect();
                    [
                        b.row(k, &on_q, Some((eta, 1.0))),
                        b.row(k, &speed, Some((eta, 1.0))),
                        b.row(k, &leg_pattern(j, &up), Some((eta, 1.0))),
                    ]
                });
                nodes.push(NodeLegs { eta, rows });
            }
            let eta = nodes[m - 1].eta;
            let terminal = std::array::from_fn(|j| {
                let on_q = leg_pattern(j, &q);
                let speed: Vec<usize> = on_q.iter().copied().chain(leg_pattern(j, &qd)).collect();
                [0, 1].map(|_| b.quad(m, &speed, &on_q, Some((eta, 1.0))))
            });
            LegState {
                bounds: LegBounds::new(legs.leg_limits(), settings.dt()),
                lin,
                nodes,
                terminal,
            }
        });
        let mut qp = b.build();
        for k in 0..m {
            let h = grid.duration(k);
            let (f, _) = qp.dynamics_mut(k);
            for i in 0..n {
                f[6 * i..6 * i + 6].copy_from_slice(&[1.0, h, 0.5 * h * h, 1.0, h, 1.0]);
            }
        }
        let solver = RiccatiSolver::new(
            &qp,
            qp::Settings {
                max_iterations: settings.solver_max_iterations(),
                tolerance: settings.solver_tolerance(),
                ..qp::Settings::default()
            },
        );
        let mut problem = StageProblem {
            qp,
            solver,
            n,
            objective: objective.clone(),
            envelope_bounds: (0..n).map(|i| envelope.qp_bounds(i)).collect(),
            half_ranges: (0..n).map(|i| envelope.half_ranges(i)).collect(),
            durations: (0..m).map(|k| grid.duration(k)).collect(),
            node_spacing: (0..m).map(|k| grid.node_spacing(k)).collect(),
            input_spacing: (0..m).map(|k| grid.input_spacing(k)).collect(),
            jac_rows: jac_rows.to_vec(),
            jac_cols: jac_cols.to_vec(),
            jac: vec![0.0; m * jac_rows.len()],
            offsets: vec![[0.0; 6]; m],
            refs: vec![*y0; m],
            e_prev: [0.0; 6],
            input_rows,
            state_rows,
            rotation,
            rotation_limit: objective.rotation.map_or(0.0, |(limit, _)| limit),
            terminal,
            legs: leg_state,
            perceived,
            deadline: None,
            last_times: Default::default(),
            scratch: Vec::with_capacity(8 * MAX_DOF * 6),
            merged_at: vec![0; nx + n],
        };
        problem.write_fixed_rows();
        let rest = Trajectory::new(n, m);
        for k in 0..m {
            problem.set_stage(k, y0, jac, &rest);
        }
        // The leg rows at rest until `set_legs` says otherwise (for good
        // in LTI, which never relinearises).
        if let Some(legs) = legs {
            problem.set_legs(legs, &rest);
        }
        Ok(problem)
    }

    /// The values that never change: input boxes, state bounds, the
    /// vestibular states' own dynamics and bands' rows, the DoFs' terminal
    /// conditions.
    fn write_fixed_rows(&mut self) {
        let n = self.n;
        for (r, &id) in self.input_rows.iter().enumerate() {
            let (a, lo, hi) = self.qp.row_mut(id);
            a[0] = 1.0;
            (*lo, *hi) = self.envelope_bounds[r % n].qdd;
        }
        for (r, &(position, velocity)) in self.state_rows.iter().enumerate() {
            let i = r % n;
            let (sq, sqd, _) = self.half_ranges[i];
            let b = self.envelope_bounds[i];
            if let Some(p) = position {
                let (a, lo, hi) = self.qp.row_mut(p);
                a[0] = 1.0 / sq;
                (*lo, *hi) = (b.q.0 / sq, b.q.1 / sq);
            }
            let (a, lo, hi) = self.qp.row_mut(velocity);
            a[0] = 1.0 / sqd;
            (*lo, *hi) = (b.qd.0 / sqd, b.qd.1 / sqd);
        }
        if let Some(v) = &self.perceived {
            for k in 0..self.durations.len() {
                let (f, _) = self.qp.dynamics_mut(k);
                for (slot, entry) in f[v.first..].iter_mut().zip(&v.entries) {
                    if let VestibularEntry::State { c, s, j } = *entry {
                        *slot = v.stages[k][c].ad[s * v.rows.stage(k, c).n + j];
                    }
                }
            }
            for (i, &id) in v.bands.iter().enumerate() {
                let (a, _, _) = self.qp.row_mut(id);
                a.copy_from_slice(&v.stages[i / CHANNELS][i % CHANNELS].out[..a.len()]);
            }
        }
        // `(q̇/√(2a s_q))² ≤ (hi − q)/s_q + ξ` and `(q̇/√(2a s_q))² ≤ (q − lo)/s_q + ξ`.
        for (i, quads) in self.terminal.iter().enumerate() {
            let Some([up, down]) = quads else { continue };
            let (sq, _, _) = self.half_ranges[i];
            let b = self.envelope_bounds[i];
            for (id, sign, edge, accel) in [
                (up, -1.0, b.q.1, b.brake_up),
                (down, 1.0, -b.q.0, b.brake_down),
            ] {
                let quad = self.qp.quad_mut(*id);
                quad.v[0] = 1.0 / (2.0 * accel * sq).sqrt();
                quad.d[0] = sign / sq;
                *quad.e = edge / sq;
            }
        }
    }

    /// Writes the perceived objective's dynamics, offsets, costs and bands
    /// from the stored linearisation, and the driver's states into `x̃_0`.
    fn write_vestibular(&mut self) {
        let Some(v) = &self.perceived else { return };
        let n = self.n;
        let nnz = self.jac_rows.len();
        self.qp.x0_mut()[3 * n..].copy_from_slice(v.rows.driver());
        for k in 0..self.durations.len() {
            let (f, b) = self.qp.dynamics_mut(k);
            // The `Ad'` entries are fixed (`write_fixed_rows`); the output
            // enters each channel's first state only.
            for (slot, entry) in f[v.first..].iter_mut().zip(&v.entries) {
                if let VestibularEntry::Output { c, e } = *entry {
                    *slot = v.stages[k][c].beta * self.jac[k * nnz + e];
                }
            }
            for c in 0..CHANNELS {
                let y = self.offsets[k][c] - v.rows.input_offset(c);
                b[3 * n + OFFSET[c]] = v.stages[k][c].beta * y;
            }
        }
        let (qp, durations) = (&mut self.qp, &self.durations);
        v.rows.targets(&self.refs, |k, c, p, (lo, hi)| {
            let order = v.rows.stage(k, c).n;
            let mut a = [(0, 0.0); 3];
            for (j, (slot, &cj)) in a.iter_mut().zip(&v.stages[k][c].out).enumerate() {
                *slot = (4 * n + OFFSET[c] + j, cj);
            }
            qp.add_square(k + 1, &a[..order], -p, durations[k] * v.rows.weight(c));
            let (_, l, h) = qp.row_mut(v.bands[CHANNELS * k + c]);
            (*l, *h) = (lo, hi);
        });
    }

    /// With the perceived objective, advances the driver's vestibular
    /// states (see [`PerceivedRows::advance`]).
    pub fn advance_perception(&mut self, y: &[f64; 6], r: &[f64; 6], again: bool) {
        if let Some(v) = &mut self.perceived {
            v.rows.advance(y, r, again);
        }
    }

    /// With the perceived objective, both vestibular states back to rest.
    pub fn reset_perception(&mut self) {
        if let Some(v) = &mut self.perceived {
            v.rows.reset();
        }
    }

    /// Linearises the leg rows along `traj` (nodes from the current state).
    pub fn set_legs(&mut self, legs: &dyn Legs, traj: &Trajectory) {
        let Some(state) = &mut self.legs else { return };
        let m = self.durations.len();
        let (lo, hi) = state.bounds.length;
        let (sl, sv, sa) = state.bounds.scale;
        let (v_max, a_max, brake) = (
            state.bounds.velocity,
            state.bounds.acceleration,
            state.bounds.brake,
        );
        for node in 0..=m {
            let at = state.lin.node(legs, traj, node, m);
            let (jac, k_jac, rows_of) = (&state.lin.jac, &state.lin.k_jac, &state.lin.jac_rows);
            for j in 0..LEGS {
                let entries = || (0..jac.len()).filter(move |&e| rows_of[e] == j);
                if node > 0 {
                    let rows = state.nodes[node - 1].rows[j];
                    let offset = at.out.length[j] - at.jq[j];
                    let (a, l, h) = self.qp.row_mut(rows[0]);
                    for (slot, e) in a.iter_mut().zip(entries()) {
                        *slot = jac[e] / sl;
                    }
                    (*l, *h) = ((lo - offset) / sl, (hi - offset) / sl);
                    let (a, l, h) = self.qp.row_mut(rows[1]);
                    let count = entries().count();
                    for (slot, e) in a[..count].iter_mut().zip(entries()) {
                        *slot = k_jac[e] / sv;
                    }
                    for (slot, e) in a[count..].iter_mut().zip(entries()) {
                        *slot = jac[e] / sv;
                    }
                    (*l, *h) = ((-v_max + at.kq[j]) / sv, (v_max + at.kq[j]) / sv);
                }
                if node < m {
                    // The acceleration row of stage `node` acts on `u_node`,
                    // which is `x̃_{node+1}`'s last block.
                    let c = at.out.acceleration[j] - at.ju[j];
                    let (a, l, h) = self.qp.row_mut(state.nodes[node].rows[j][2]);
                    for (slot, e) in a.iter_mut().zip(entries()) {
                        *slot = jac[e] / sa;
                    }
                    (*l, *h) = ((-a_max - c) / sa, (a_max - c) / sa);
                } else {
                    // `l̇² ≤ 2a (hi + s_l η − l)` per side, with `l̇ = K q + J q̇ − K q̄`
                    // and `l = offset + J q`, divided by `s_l`.
                    let offset = at.out.length[j] - at.jq[j];
                    let scale = 1.0 / (2.0 * brake * sl).sqrt();
                    let count = entries().count();
                    for (side, (sign, edge)) in [(-1.0, hi - offset), (1.0, offset - lo)]
                        .into_iter()
                        .enumerate()
                    {
                        let quad = self.qp.quad_mut(state.terminal[j][side]);
                        for (slot, e) in quad.v[..count].iter_mut().zip(entries()) {
                            *slot = k_jac[e] * scale;
                        }
                        for (slot, e) in quad.v[count..].iter_mut().zip(entries()) {
                            *slot = jac[e] * scale;
                        }
                        *quad.v0 = -at.kq[j] * scale;
                        for (slot, e) in quad.d.iter_mut().zip(entries()) {
                            *slot = sign * jac[e] / sl;
                        }
                        *quad.e = edge / sl;
                    }
                }
            }
        }
    }

    /// Sets the initial state `(q_0, q̇_0)`.
    pub fn set_initial_state(&mut self, x0: &State) {
        let n = self.n;
        let x = self.qp.x0_mut();
        x[..n].copy_from_slice(x0.q());
        x[n..2 * n].copy_from_slice(x0.qd());
    }

    /// Sets the last applied command (the jerk term of stage 0).
    pub fn set_previous_input(&mut self, u_prev: &[f64]) {
        let n = self.n;
        self.qp.x0_mut()[2 * n..3 * n].copy_from_slice(u_prev);
    }

    /// Stores the linearisation of stage `k` about `w̄_k` of `traj` with
    /// outputs `ybar` and Jacobian values `jac`, and `traj`'s input as the
    /// solver's start.
    pub fn set_stage(&mut self, k: usize, ybar: &[f64; 6], jac: &[f64], traj: &Trajectory) {
        let n = self.n;
        let nnz = self.jac_rows.len();
        let mut offset = *ybar;
        for e in 0..nnz {
            let col = self.jac_cols[e];
            let i = col % n;
            // At `k = 0` the state part is `x_0`'s, which is in `z_0`: the
            // offset is about `traj`'s node 0 as in `Problem::set_stage`.
            let bar = match col / n {
                0 => traj.q(k)[i],
                1 => traj.qd(k)[i],
                _ => traj.qdd(k)[i],
            };
            offset[self.jac_rows[e]] -= jac[e] * bar;
        }
        self.offsets[k] = offset;
        self.jac[k * nnz..(k + 1) * nnz].copy_from_slice(jac);
        self.solver.input_mut(k).copy_from_slice(traj.qdd(k));
    }

    /// Sets the references of every stage and the tracking error `e_prev`.
    pub fn set_references(&mut self, refs: &[[f64; 6]], e_prev: &[f64; 6]) {
        self.refs.copy_from_slice(refs);
        self.e_prev = *e_prev;
    }

    /// Arms the deadline for the coming solves.
    pub fn arm_deadline(&mut self, at: Instant) {
        self.deadline = Some(at);
    }

    /// Pushes `w (y_k,c − r)²`-type terms: `a` of output `c` of stage
    /// `k`'s linearisation scaled by `f`, onto `self.scratch`.
    fn push_output(
        &mut self,
        k: usize,
        c: usize,
        f: f64,
        map: impl Fn(usize, usize) -> [(usize, f64); 3],
    ) {
        let nnz = self.jac_rows.len();
        for e in 0..nnz {
            if self.jac_rows[e] == c {
                let v = f * self.jac[k * nnz + e];
                for (idx, w) in map(self.jac_cols[e] / self.n, self.jac_cols[e] % self.n) {
                    if w != 0.0 {
                        self.scratch.push((idx, v * w));
                    }
                }
            }
        }
    }

    /// Writes the cost and the false-rotation rows from the stored
    /// linearisation.
    fn write_cost(&mut self) {
        let n = self.n;
        let m = self.durations.len();
        let (u, q, qd, up) = (
            |i| i,
            move |i| n + i,
            move |i| 2 * n + i,
            move |i| 3 * n + i,
        );
        let o = self.objective.clone();
        self.qp.clear_costs();
        for k in 0..m {
            let h = self.durations[k];
            // `y_k` on `z_k`.
            let same = move |block: usize, i: usize| match block {
                0 => [(q(i), 1.0), (0, 0.0), (0, 0.0)],
                1 => [(qd(i), 1.0), (0, 0.0), (0, 0.0)],
                _ => [(u(i), 1.0), (0, 0.0), (0, 0.0)],
            };
            for c in 0..6 {
                let (r, cy) = (self.refs[k][c], self.offsets[k][c]);
                self.scratch.clear();
                self.push_output(k, c, 1.0, same);
                let a = std::mem::take(&mut self.scratch);
                if o.output[c] != 0.0 {
                    self.qp.add_square(k, &a, cy - r, h * o.output[c]);
                }
                self.scratch = a;
                // Error rate: `(e_k − e_{k−1})²` with `y_{k−1}` through
                // the inverse integrator step over `h_{k−1}`.
                let rate = o.error_rate[c] / self.node_spacing[k];
                if rate == 0.0 {
                    continue;
                }
                if k == 0 {
                    let a = std::mem::take(&mut self.scratch);
                    self.qp.add_square(0, &a, cy - r - self.e_prev[c], rate);
                    self.scratch = a;
                    continue;
                }
                let hb = self.durations[k - 1];
                let before = move |block: usize, i: usize| match block {
                    0 => [(q(i), 1.0), (qd(i), -hb), (up(i), 0.5 * hb * hb)],
                    1 => [(qd(i), 1.0), (up(i), -hb), (0, 0.0)],
                    _ => [(up(i), 1.0), (0, 0.0), (0, 0.0)],
                };
                self.push_output(k - 1, c, -1.0, before);
                merge_repeated(&mut self.scratch, &mut self.merged_at);
                let a = std::mem::take(&mut self.scratch);
                let change = cy - self.offsets[k - 1][c] - (r - self.refs[k - 1][c]);
                self.qp.add_square(k, &a, change, rate);
                self.scratch = a;
            }
            for i in 0..n {
                self.qp.add_square(k, &[(u(i), 1.0)], 0.0, h * o.input[i]);
                let jerk = o.input_rate[i] / self.input_spacing[k];
                self.qp
                    .add_square(k, &[(u(i), 1.0), (up(i), -1.0)], 0.0, jerk);
                let terminal = k + 1 == m;
                let (tp, tv) = if terminal {
                    (o.terminal_position[i], o.terminal_velocity[i])
                } else {
                    (0.0, 0.0)
                };
                self.qp
                    .add_square(k + 1, &[(q(i), 1.0)], 0.0, h * o.position[i] + tp);
                self.qp
                    .add_square(k + 1, &[(qd(i), 1.0)], 0.0, h * o.velocity[i] + tv);
            }
            // `|y_a − r_a| ≤ ω_false + σ_a`.
            if let Some((_, rho)) = o.rotation {
                for (a_idx, &axis) in ROTATION_AXES.iter().enumerate() {
                    let Some((sigma, row)) = self.rotation[3 * k + a_idx] else {
                        continue;
                    };
                    *self.qp.penalty_mut(sigma) = h * rho;
                    let nnz = self.jac_rows.len();
                    let (a, lo, hi) = self.qp.row_mut(row);
                    let mut slot = 0;
                    for e in 0..nnz {
                        if self.jac_rows[e] == axis {
                            a[slot] = self.jac[k * nnz + e];
                            slot += 1;
                        }
                    }
                    let centre = self.refs[k][axis] - self.offsets[k][axis];
                    (*lo, *hi) = (centre - self.rotation_limit, centre + self.rotation_limit);
                }
            }
        }
    }

    /// Writes the QP and solves. Returns the outcome and the iterations.
    pub fn solve(&mut self) -> (Outcome, u32) {
        let start = Instant::now();
        self.write_cost();
        self.write_vestibular();
        let solve_start = Instant::now();
        let outcome = self.solver.solve(&self.qp, self.deadline);
        self.last_times = (solve_start - start, solve_start.elapsed());
        (outcome, self.solver.iterations())
    }

    /// Durations of the last QP update and solve.
    pub fn last_times(&self) -> (Duration, Duration) {
        self.last_times
    }

    /// Copies the solved inputs into `traj`.
    pub fn read_inputs(&self, traj: &mut Trajectory) {
        for k in 0..self.durations.len() {
            traj.qdd_mut(k).copy_from_slice(self.solver.input(k));
        }
    }
}

/// Where the Jacobian's column `col` (of `(q, q̇, q̈)`) is in a stage's `z`
/// (`(u, q, q̇, u_prev, …)`).
fn output_pattern_col(col: usize, n: usize) -> usize {
    match col / n {
        0 => n + col % n,
        1 => 2 * n + col % n,
        _ => col % n,
    }
}

/// Sums the entries of `entries` with the same index into the first of
/// them, in place (`merged_at`: one slot per index, all 0, and left so):
/// the error rate's `y_k − y_{k−1}` repeats most of its indices, and a
/// square's cost update is quadratic in the entries.
fn merge_repeated(entries: &mut Vec<(usize, f64)>, merged_at: &mut [usize]) {
    let mut len = 0;
    for e in 0..entries.len() {
        let (i, v) = entries[e];
        match merged_at[i] {
            0 => {
                entries[len] = (i, v);
                len += 1;
                merged_at[i] = len;
            }
            at => entries[at - 1].1 += v,
        }
    }
    entries.truncate(len);
    for &(i, _) in entries.iter() {
        merged_at[i] = 0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrator;
    use crate::test_model::{self, COLS, G, JAC, ROWS, Y0};

    /// Merging repeated indices leaves a square's cost as it was, and
    /// its slots at 0.
    #[test]
    fn merged_entries_give_the_same_square() {
        let entries = vec![
            (3, 0.5),
            (1, -2.0),
            (3, 1.25),
            (0, 4.0),
            (1, 0.75),
            (3, -0.5),
        ];
        let mut merged = entries.clone();
        let mut at = vec![0; 4];
        merge_repeated(&mut merged, &mut at);
        assert_eq!(merged, vec![(3, 1.25), (1, -1.25), (0, 4.0)]);
        assert!(at.iter().all(|&a| a == 0));
        let mut b = qp::Builder::new(1, 3, 1);
        b.dynamics_entry(0, 0, 0);
        let mut want = b.build();
        let mut got = want.clone();
        want.add_square(0, &entries, 0.3, 2.0);
        got.add_square(0, &merged, 0.3, 2.0);
        let (hw, gw) = want.cost(0);
        let (hg, gg) = got.cost(0);
        for (a, b) in hw.iter().chain(gw).zip(hg.iter().chain(gg)) {
            assert!((a - b).abs() < 1e-12, "{a} {b}");
        }
    }

    /// The test QP: two DoFs, `horizon` steps on the default grid.
    fn setup(horizon: usize, jac: &[f64]) -> (TimeGrid, Envelope, Objective, StageProblem) {
        let (settings, grid, envelope, objective) = test_model::setup(horizon);
        let problem = StageProblem::new(
            &settings, &grid, &envelope, &objective, &ROWS, &COLS, &Y0, jac, None,
        )
        .unwrap();
        (grid, envelope, objective, problem)
    }

    /// Writes the initial state, references and the linearisation at rest.
    fn write(
        p: &mut StageProblem,
        x0: &State,
        u_prev: &[f64],
        refs: &[[f64; 6]],
        e_prev: &[f64; 6],
        jac: &[f64],
    ) {
        p.set_initial_state(x0);
        p.set_previous_input(u_prev);
        p.set_references(refs, e_prev);
        let rest = Trajectory::new(2, refs.len());
        for k in 0..refs.len() {
            p.set_stage(k, &Y0, jac, &rest);
        }
    }

    /// The solver's solution: `z_k` and the slacks of every stage.
    fn solution(p: &StageProblem) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
        (0..=p.qp.horizon())
            .map(|k| (p.solver.z(k).to_vec(), p.solver.slacks(k).to_vec()))
            .unzip()
    }

    /// The QP's point of `traj` (inputs, states rolled out from `x_0`,
    /// `u_prev` before the first input) with, per stage, the least slacks
    /// that admit it in every row and quadratic row.
    fn point(qp: &StageQp, traj: &Trajectory, u_prev: &[f64]) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
        let n = u_prev.len();
        assert_eq!(qp.nz(), 4 * n);
        let m = qp.horizon();
        let z: Vec<Vec<f64>> = (0..=m)
            .map(|k| {
                let mut z = vec![0.0; 4 * n];
                if k < m {
                    z[..n].copy_from_slice(traj.qdd(k));
                }
                z[n..2 * n].copy_from_slice(traj.q(k));
                z[2 * n..3 * n].copy_from_slice(traj.qd(k));
                z[3 * n..].copy_from_slice(if k == 0 { u_prev } else { traj.qdd(k - 1) });
                z
            })
            .collect();
        let dot = |z: &[f64], idx: &[usize], val: &[f64]| -> f64 {
            idx.iter().zip(val).map(|(&i, &v)| v * z[i]).sum()
        };
        let slacks = (0..=m)
            .map(|k| {
                let (rows, quads, slacks) = qp.counts(k);
                let view = qp.probe(k);
                let mut zeta = vec![0.0_f64; slacks];
                for r in 0..rows {
                    let (idx, val, lo, hi, slack) = view.row(r);
                    if let Some((j, c)) = slack {
                        let a = dot(&z[k], idx, val);
                        zeta[j] = zeta[j].max((a - hi) / c).max((lo - a) / c);
                    }
                }
                for q in 0..quads {
                    let (vi, vv, v0, di, dv, e, slack) = view.quad(q);
                    if let Some((j, c)) = slack {
                        let w = dot(&z[k], vi, vv) + v0;
                        zeta[j] = zeta[j].max((w * w - e - dot(&z[k], di, dv)) / c);
                    }
                }
                zeta
            })
            .collect();
        (z, slacks)
    }

    /// The test model's outputs along `traj`, evaluated directly.
    fn outputs(traj: &Trajectory, stages: usize) -> Vec<[f64; 6]> {
        (0..stages)
            .map(|k| {
                [
                    traj.qdd(k)[0] - G * traj.q(k)[1],
                    0.0,
                    G,
                    0.0,
                    traj.qd(k)[1],
                    0.0,
                ]
            })
            .collect()
    }

    /// Solves from a moving state toward a strong sustained reference on
    /// the growing grid (blocks of 1 to 8 steps) and
    /// checks the solution against independent evaluations: the states
    /// against the exact dynamics over each stage, every slack against
    /// the least that admits the rolled-out state (the penalty is exact),
    /// the terminal conditions, and the QP's cost against
    /// `Objective::evaluate` on the directly evaluated outputs: equal up
    /// to one constant (the terms without variables) at the solution and at
    /// two other plans, and no lower than the solution's there.
    #[test]
    fn solution_satisfies_model_and_cost() {
        let (grid, envelope, objective, mut problem) = setup(30, &JAC);
        let stages = grid.stages();
        assert_eq!(stages, 8); // 1, 1, 2, 2, 4, 4, 8, 8
        let test_model::MovingStart {
            x0,
            u_prev,
            e_prev,
            refs,
        } = test_model::moving_start(stages);
        write(&mut problem, &x0, &u_prev, &refs, &e_prev, &JAC);
        let (outcome, iterations) = problem.solve();
        assert_eq!(outcome, Outcome::Solved);
        assert!(iterations > 0);
        let mut traj = Trajectory::new(2, stages);
        problem.read_inputs(&mut traj);
        traj.rollout(&x0, &grid);
        let (z, slacks) = solution(&problem);
        let (z_roll, least) = point(&problem.qp, &traj, &u_prev);
        for k in 0..=stages {
            for (i, (a, b)) in z[k].iter().zip(&z_roll[k]).enumerate() {
                assert!((a - b).abs() < 1e-6, "stage {k} entry {i}: {a} vs {b}");
            }
            for (j, (a, b)) in slacks[k].iter().zip(&least[k]).enumerate() {
                assert!((a - b).abs() < 1e-6, "stage {k} slack {j}: {a} vs {b}");
            }
        }
        let qp_cost = |traj: &Trajectory| {
            let (z, zeta) = point(&problem.qp, traj, &u_prev);
            problem.qp.objective(&z, &zeta)
        };
        let direct = |traj: &Trajectory| {
            objective.evaluate(traj, &grid, &outputs(traj, stages), &refs, &u_prev, &e_prev)
        };
        let best = direct(&traj);
        let constant = best - qp_cost(&traj);
        let solver_cost = problem.solver.objective();
        // The solver's own objective is the QP's at its solution.
        let at_solution = problem.qp.objective(&z, &slacks);
        assert!(
            (solver_cost - at_solution).abs() < 1e-9 * best,
            "{solver_cost} vs {at_solution}"
        );
        for (scale, phase) in [(0.3, 0.0), (1.0, 1.3)] {
            let mut other = Trajectory::new(2, stages);
            for k in 0..stages {
                for i in 0..2 {
                    let du = scale * (0.7 * k as f64 + phase + i as f64).sin();
                    other.qdd_mut(k)[i] = traj.qdd(k)[i] + du;
                }
            }
            other.rollout(&x0, &grid);
            let (qp, exact) = (qp_cost(&other) + constant, direct(&other));
            assert!((qp - exact).abs() < 1e-9 * exact, "{qp} vs {exact}");
            assert!(exact > best, "{exact} vs the optimum {best}");
        }
        for i in 0..2 {
            let b = envelope.qp_bounds(i);
            let (q, qd) = (traj.q(stages)[i], traj.qd(stages)[i]);
            assert!(qd * qd <= 2.0 * b.brake_up * (b.q.1 - q) + 1e-6);
            assert!(qd * qd <= 2.0 * b.brake_down * (q - b.q.0) + 1e-6);
        }
    }

    /// The state-bound slack `ξ` of DoF `i` at node `k ≥ 1` in `slacks`.
    fn state_slack(p: &StageProblem, slacks: &[Vec<f64>], k: usize, i: usize) -> f64 {
        let (_, velocity) = p.state_rows[(k - 1) * p.n + i];
        let (j, _) = p.qp.row_slack(velocity).expect("state rows are soft");
        slacks[k][j]
    }

    /// From a state the hard bounds cannot hold (x at 0.29 m moving out at
    /// 0.5 m/s: braking at 5 m/s² needs 0.025 m, the QP bound is 0.2999 m)
    /// the QP still solves, brakes x at full
    /// deceleration and pays slack only where it must: at node 1 the
    /// position bound is exceeded by exactly what full braking cannot avoid
    /// (checked against the exact step), no slack appears on θ, whose
    /// bounds hold, and every slack is the one `Objective::slack` computes
    /// from the state (bounds and, at the last node, the stoppability
    /// conditions).
    #[test]
    fn unreachable_bounds_cost_slack_not_infeasibility() {
        let (grid, envelope, objective, mut problem) = setup(10, &JAC);
        let m = grid.stages();
        let x0 = State::new(&[0.29, 0.0], &[0.5, 0.0]).unwrap();
        write(&mut problem, &x0, &[0.0; 2], &vec![Y0; m], &[0.0; 6], &JAC);
        assert_eq!(problem.solve().0, Outcome::Solved);
        let mut traj = Trajectory::new(2, m);
        problem.read_inputs(&mut traj);
        let bounds = envelope.qp_bounds(0);
        assert!(
            (traj.qdd(0)[0] - bounds.qdd.0).abs() < 1e-5,
            "{}",
            traj.qdd(0)[0]
        );
        let (_, slacks) = solution(&problem);
        let (q1, _) = integrator::step(0.29, 0.5, bounds.qdd.0, grid.duration(0));
        let (sq, _, _) = envelope.half_ranges(0);
        let excess = (q1 - bounds.q.1) / sq;
        assert!(excess > 0.0);
        let xi = state_slack(&problem, &slacks, 1, 0);
        assert!((xi - excess).abs() < 1e-5, "{xi} vs {excess}");
        for k in 1..=m {
            assert!(state_slack(&problem, &slacks, k, 1).abs() < 1e-6, "");
        }
        // At the optimum every slack is the smallest that admits the
        // rolled-out state, which is what the nonlinear cost charges.
        traj.rollout(&x0, &grid);
        for k in 1..=m {
            for i in 0..2 {
                let needed = objective.slack(i, traj.q(k)[i], traj.qd(k)[i], k == m);
                let xi = state_slack(&problem, &slacks, k, i);
                assert!(
                    (xi - needed).abs() < 1e-5,
                    "node {k} dof {i}: {xi} vs {needed}"
                );
            }
        }
    }

    /// Updating the data in place (after a first solve) gives the same
    /// solution as a QP built with that Jacobian from the start: the
    /// structure is fixed and nothing is dropped.
    #[test]
    fn in_place_update_matches_fresh_build() {
        let tolerance = 1e-5;
        let (grid, _, _, mut updated) = setup(10, &JAC);
        let m = grid.stages();
        let x0 = State::new(&[0.0, 0.1], &[0.2, 0.0]).unwrap();
        let jac = [1.0, -9.0, 0.8];
        let r = [0.8, 0.0, G, 0.0, 0.0, 0.0];
        let mut fresh = setup(10, &jac).3;
        updated.solve();
        for p in [&mut updated, &mut fresh] {
            write(p, &x0, &[0.0; 2], &vec![r; m], &[0.0; 6], &jac);
            assert_eq!(p.solve().0, Outcome::Solved);
        }
        let (mut a, mut b) = (Trajectory::new(2, m), Trajectory::new(2, m));
        updated.read_inputs(&mut a);
        fresh.read_inputs(&mut b);
        let diff = a.max_input_change(&b, &[1.0, 1.0]);
        // Both are solved to 1e-7 from different starts; a misplaced
        // entry would change inputs by O(0.1).
        assert!(diff < tolerance, "{diff}");
    }
}
