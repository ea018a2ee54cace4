//! The hexapod's legs in the QP: length, velocity and acceleration limits
//! linearised along the shifted plan, and the stoppability of every leg at
//! the end of the horizon.
//!
//! With `l(q)` the leg lengths, `J = ∂l/∂q` and `(q̄, q̄d, ū)` the plan the
//! QP is linearised along, the rows of stage `k` (input `u_k`, next node
//! `k+1`, slack `η_{k+1} ≥ 0` shared by all of them) are, for every leg,
//!
//! ```text
//! l_lo − s_l η ≤ l(q̄_{k+1}) + J(q̄_{k+1}) (q_{k+1} − q̄_{k+1}) ≤ l_hi + s_l η
//!        |J qd_{k+1} + K (q_{k+1} − q̄_{k+1})|               ≤ v_max + s_v η
//!        |J(q̄_k) u_k + c_k|                                 ≤ a_max + s_a η
//! ```
//!
//! with `K = ∂(J q̄d)/∂q` at node `k+1` and `c_k = l̈(q̄_k, q̄d_k, ū_k) −
//! J(q̄_k) ū_k` the velocity-product term `J̇ q̇` held at the plan (exact at
//! stage 0, where the state is data). With `H_j` the (symmetric) Hessian
//! of `l_j`, row `j` of `K` is `(H_j q̄d)ᵀ`, which is also the derivative
//! of row `j` of `J` along `q̄d`: `K = dJ/dt`, computed as the central
//! difference `(J(q̄ + ε q̄d) − J(q̄ − ε q̄d)) / 2ε` (two leg evaluations per
//! node, `ε` a step of 1e-5 in the fastest DoF; `K` has the pattern of
//! `J`). The polarisation of the legs' velocity products it replaces
//! (`2n` evaluations, exact for the quadratic form) agrees to 2e-10 of
//! `K`'s largest entry. At the last
//! node each leg must be able to stop inside its stroke at the leg
//! deceleration `a_max`: `l̇_M² ≤ 2 a_max (l_hi + s_l η_M − l_M)` and the
//! mirror, each the rotated cone of the DoFs' terminal condition
//! ([`crate::problem`]) written in leg space, with `l_M` and `l̇_M`
//! linearised as above.
//!
//! The slack `η` is in units of the half stroke `s_l`, the velocity limit
//! `s_v` and the acceleration limit `s_a`, and costs
//! [`STATE_SLACK_PENALTY`] per unit and node, the exact penalty of the DoF
//! bounds. The length bounds keep `a_max·dt²/4` (plus [`QP_MARGIN`] of the
//! half stroke) from the stroke's ends, as the DoF bounds do: one eighth
//! covers the bulge between samples, the rest the margin of the exact check
//! ([`crate::safety::Envelope::is_safe`]), which decides; the speed bound
//! keeps [`LEG_SPEED_MARGIN`] below the limit.
//!
//! The pattern of `J` is the legs' own ([`Legs::leg_jacobian_rows`]); the
//! position in `A`'s values of every entry is recorded at set-up, so
//! [`LegRows::update`] writes values in place and allocates nothing.

use cuegen_runtime::{LegLimits, LegOutputs, Legs};

use crate::objective::STATE_SLACK_PENALTY;
use crate::plan::Trajectory;
use crate::safety::QP_MARGIN;
use crate::state::MAX_DOF;
use qp::Triplets;

/// Legs of a hexapod.
pub(crate) const LEGS: usize = 6;

/// Relative margin of the QP's leg speed bound below the limit: it covers
/// what the exact check finds beyond the linearised speed at node 1 (the
/// speed between samples, along the braking path and the linearisation's
/// error). Measured on moog-class, whose 0.3 m/s legs bind in most
/// manoeuvres: plans at `1e-5` below the limit fell back on 6–29 % of the
/// steps of a lane change or slalom, exceeding it by up to 8e-4 m/s; at
/// 1 % the Ruby Space at 100 Hz still fell back on the slalom and the lane
/// change, where braking every DoF at its own limit (the safety check's
/// path to rest) raised a leg's speed by 1.4 % within one step.
const LEG_SPEED_MARGIN: f64 = 5e-2;

/// Fraction of the half stroke the QP keeps the leg lengths inside their
/// bounds at every rate: room for the braking law of the safety check,
/// which stops each DoF at its own limit and so leaves the plan's path.
/// (2 % left one fallback on the Sapphire Space braking at 20 Hz.)
const LEG_LENGTH_MARGIN: f64 = 5e-2;

/// Nonnegative rows per stage: length, velocity and acceleration (upper
/// and lower) of every leg, and `η ≥ 0`.
const STAGE_ROWS: usize = 6 * LEGS + 1;

/// Second-order cones of the terminal condition: two per leg.
pub(crate) const CONES: usize = 2 * LEGS;

/// The leg limits as the QP bounds them, and the scales of the slack.
#[derive(Clone, Copy, Debug)]
pub(crate) struct LegBounds {
    /// Length bounds at the nodes, m (shrunk by the margins).
    pub length: (f64, f64),
    /// Speed bound, m/s.
    pub velocity: f64,
    /// Acceleration bound, m/s².
    pub acceleration: f64,
    /// Deceleration of the terminal stoppability condition, m/s².
    pub brake: f64,
    /// Units of the slack `η`: half stroke (m), speed and acceleration
    /// limits.
    pub scale: (f64, f64, f64),
}

impl LegBounds {
    /// The bounds of `limits` at step `dt`.
    pub fn new(limits: &LegLimits, dt: f64) -> Self {
        let half = 0.5 * (limits.length_max - limits.length_min);
        let a = limits.acceleration_max;
        let margin = a * dt * dt / 4.0 + (QP_MARGIN + LEG_LENGTH_MARGIN) * half;
        LegBounds {
            length: (limits.length_min + margin, limits.length_max - margin),
            velocity: limits.velocity_max * (1.0 - LEG_SPEED_MARGIN),
            acceleration: a * (1.0 - QP_MARGIN),
            brake: a,
            scale: (half, limits.velocity_max, a),
        }
    }

    /// The smallest slack `η ≥ 0` that admits the exact legs at a node
    /// (`node`: lengths and speeds) after a stage whose leg accelerations
    /// are `stage.acceleration`, and at the last node the stoppability
    /// condition: what the QP's rows charge, on the nonlinear legs.
    pub fn slack(&self, node: &LegOutputs, stage: &LegOutputs, terminal: bool) -> f64 {
        let (sl, sv, sa) = self.scale;
        let (lo, hi) = self.length;
        let mut eta: f64 = 0.0;
        for j in 0..LEGS {
            let (l, v) = (node.length[j], node.velocity[j]);
            eta = eta
                .max((l - hi) / sl)
                .max((lo - l) / sl)
                .max((v.abs() - self.velocity) / sv)
                .max((stage.acceleration[j].abs() - self.acceleration) / sa);
            if terminal {
                let stop = v * v / (2.0 * self.brake);
                eta = eta.max((l + stop - hi) / sl).max((lo - (l - stop)) / sl);
            }
        }
        eta
    }
}

/// Where the QP's variables are, for the leg rows.
pub(crate) trait Variables {
    /// `q_k` of DoF `i`, `k ∈ 1..=M`.
    fn q(&self, k: usize, i: usize) -> usize;
    /// `qd_k` of DoF `i`, `k ∈ 1..=M`.
    fn qd(&self, k: usize, i: usize) -> usize;
    /// `u_k` of DoF `i`, `k ∈ 0..M`.
    fn u(&self, k: usize, i: usize) -> usize;
    /// The leg slack `η_k`, `k ∈ 1..=M`.
    fn eta(&self, k: usize) -> usize;
}

/// The leg rows of a QP: their place in `A` and `b`, updated in place.
pub(crate) struct LegRows {
    bounds: LegBounds,
    stages: usize,
    lin: LegLinearisation,
    /// First of the `STAGE_ROWS` nonnegative rows of every stage.
    first_row: usize,
    /// First row of the terminal cones (`3·CONES` rows).
    cone_row: usize,
    /// Triplet ids, then positions in `A`'s values, of entry `e` of the
    /// pattern at stage `k` (`k·nnz + e`): `J` in length upper and lower
    /// (on `q_{k+1}`), velocity upper and lower (on `qd_{k+1}`),
    /// acceleration upper and lower (on `u_k`), then `K` in velocity upper
    /// and lower (on `q_{k+1}`).
    stage_pos: Vec<[usize; 8]>,
    /// The same for the terminal cones of entry `e`, per cone (upper,
    /// lower): `J` in rows 0 and 2 (on `q_M`), `J` and `K` in row 1 (on
    /// `qd_M`, `q_M`).
    cone_pos: Vec<[usize; 8]>,
}

/// The legs at one node of a plan, linearised: their lengths, speeds and
/// accelerations there, and `J q̄`, `J ū`, `K q̄` per leg (`J` and `K` in
/// [`LegLinearisation::jac`] and [`LegLinearisation::k_jac`]).
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct LegNode {
    pub out: LegOutputs,
    pub jq: [f64; LEGS],
    pub ju: [f64; LEGS],
    pub kq: [f64; LEGS],
}

/// Linearises the legs node by node along a plan (see the module docs):
/// `J` and `K = dJ/dt` on the legs' pattern, allocation-free after `new`.
pub(crate) struct LegLinearisation {
    pub jac_rows: Vec<usize>,
    pub jac_cols: Vec<usize>,
    /// `J` at the last node.
    pub jac: Vec<f64>,
    /// `K` at the last node (zero at node 0, where the state is data).
    pub k_jac: Vec<f64>,
    scratch: Vec<f64>,
}

impl LegLinearisation {
    /// For the pattern of `legs`.
    pub fn new(legs: &dyn Legs) -> Self {
        let nnz = legs.leg_jacobian_rows().len();
        LegLinearisation {
            jac_rows: legs.leg_jacobian_rows().to_vec(),
            jac_cols: legs.leg_jacobian_cols().to_vec(),
            jac: vec![0.0; nnz],
            k_jac: vec![0.0; nnz],
            scratch: vec![0.0; nnz],
        }
    }

    /// The legs at `node` of `traj` (inputs of `0..stages`, zero at the
    /// last node).
    pub fn node(
        &mut self,
        legs: &dyn Legs,
        traj: &Trajectory,
        node: usize,
        stages: usize,
    ) -> LegNode {
        let (q, qd) = (traj.q(node), traj.qd(node));
        let n = q.len();
        let zeros = [0.0; MAX_DOF];
        let u = if node < stages {
            traj.qdd(node)
        } else {
            &zeros[..n]
        };
        let mut at = LegNode::default();
        legs.eval_legs(q, qd, u, &mut at.out, &mut self.jac);
        for e in 0..self.jac.len() {
            let (j, i) = (self.jac_rows[e], self.jac_cols[e]);
            at.jq[j] += self.jac[e] * q[i];
            at.ju[j] += self.jac[e] * u[i];
        }
        if node > 0 {
            let mut k_jac = std::mem::take(&mut self.k_jac);
            self.velocity_gradient(legs, q, qd, &mut k_jac);
            self.k_jac = k_jac;
            for e in 0..self.jac.len() {
                at.kq[self.jac_rows[e]] += self.k_jac[e] * q[self.jac_cols[e]];
            }
        } else {
            self.k_jac.fill(0.0);
        }
        at
    }

    /// `K = ∂(J(q) qd)/∂q` at `(q, qd)` on the pattern of `J`: the
    /// derivative of `J` along `qd` (see the module doc), by a central
    /// difference over the step `±ε qd` (two leg evaluations; zero at rest).
    fn velocity_gradient(&mut self, legs: &dyn Legs, q: &[f64], qd: &[f64], k_jac: &mut [f64]) {
        let n = q.len();
        let speed = qd.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        if speed == 0.0 {
            k_jac.fill(0.0);
            return;
        }
        // A step of `K_STEP` in the fastest DoF (m or rad): truncation
        // error `O(ε²)` of `J`'s third derivatives, rounding `O(1e-16/ε)`.
        let eps = K_STEP / speed;
        let zeros = [0.0; MAX_DOF];
        let mut out = LegOutputs::default();
        let (mut plus, mut minus) = ([0.0; MAX_DOF], [0.0; MAX_DOF]);
        for i in 0..n {
            plus[i] = q[i] + eps * qd[i];
            minus[i] = q[i] - eps * qd[i];
        }
        legs.eval_legs(&plus[..n], &zeros[..n], &zeros[..n], &mut out, k_jac);
        legs.eval_legs(
            &minus[..n],
            &zeros[..n],
            &zeros[..n],
            &mut out,
            &mut self.scratch,
        );
        let scale = 0.5 / eps;
        for (k, &m) in k_jac.iter_mut().zip(&self.scratch) {
            *k = (*k - m) * scale;
        }
    }
}

impl LegRows {
    /// Appends the nonnegative leg rows of every stage to `a`, `b` (call
    /// where the nonnegative block continues) with `J = 0`; the values come
    /// with [`LegRows::update`].
    pub fn push_rows(
        legs: &dyn Legs,
        dt: f64,
        stages: usize,
        vars: &dyn Variables,
        a: &mut Triplets,
        b: &mut Vec<f64>,
    ) -> Self {
        let bounds = LegBounds::new(legs.leg_limits(), dt);
        let lin = LegLinearisation::new(legs);
        let (jac_rows, jac_cols) = (&lin.jac_rows, &lin.jac_cols);
        let nnz = jac_rows.len();
        let (sl, sv, sa) = bounds.scale;
        let first_row = b.len();
        let mut stage_pos = vec![[0; 8]; stages * nnz];
        for k in 0..stages {
            let row = first_row + k * STAGE_ROWS;
            let eta = vars.eta(k + 1);
            for (block, scale) in [(0, sl), (1, sv), (2, sa)] {
                for j in 0..LEGS {
                    for side in 0..2 {
                        a.push(row + 2 * LEGS * block + 2 * j + side, eta, -scale);
                    }
                }
            }
            a.push(row + 6 * LEGS, eta, -1.0);
            for e in 0..nnz {
                let (j, i) = (jac_rows[e], jac_cols[e]);
                let slots = &mut stage_pos[k * nnz + e];
                for (slot, (block, var)) in [
                    (0, vars.q(k + 1, i)),
                    (1, vars.qd(k + 1, i)),
                    (2, vars.u(k, i)),
                    (1, vars.q(k + 1, i)),
                ]
                .into_iter()
                .enumerate()
                {
                    for side in 0..2 {
                        slots[2 * slot + side] =
                            a.push(row + 2 * LEGS * block + 2 * j + side, var, 0.0);
                    }
                }
            }
            b.extend(std::iter::repeat_n(0.0, STAGE_ROWS));
        }
        LegRows {
            bounds,
            stages,
            lin,
            first_row,
            cone_row: 0,
            stage_pos,
            cone_pos: vec![[0; 8]; nnz],
        }
    }

    /// Appends the terminal cones (`CONES` cones of dimension 3) to `a`,
    /// `b`, with `J = 0`.
    pub fn push_cones(&mut self, vars: &dyn Variables, a: &mut Triplets, b: &mut Vec<f64>) {
        let m = self.stages;
        self.cone_row = b.len();
        let eta = vars.eta(m);
        let sl = self.bounds.scale.0;
        for cone in 0..CONES {
            let row = self.cone_row + 3 * cone;
            a.push(row, eta, -sl);
            a.push(row + 2, eta, -sl);
        }
        for e in 0..self.lin.jac_rows.len() {
            let (j, i) = (self.lin.jac_rows[e], self.lin.jac_cols[e]);
            let slots = &mut self.cone_pos[e];
            for side in 0..2 {
                let row = self.cone_row + 3 * (2 * j + side);
                slots[4 * side] = a.push(row, vars.q(m, i), 0.0);
                slots[4 * side + 1] = a.push(row + 1, vars.qd(m, i), 0.0);
                slots[4 * side + 2] = a.push(row + 2, vars.q(m, i), 0.0);
                slots[4 * side + 3] = a.push(row + 1, vars.q(m, i), 0.0);
            }
        }
        b.extend(std::iter::repeat_n(0.0, 3 * CONES));
    }

    /// Turns the recorded triplet ids into positions in `A`'s values
    /// (`position` from [`Triplets::build`]).
    pub fn locate(&mut self, position: &[usize]) {
        for slot in self
            .stage_pos
            .iter_mut()
            .chain(&mut self.cone_pos)
            .flatten()
        {
            *slot = position[*slot];
        }
    }

    /// Linearises every row along `traj` (nodes `0..=M`, inputs `0..M`):
    /// writes `J` and `K` into `a_nz` and the offsets into `b`.
    pub fn update(&mut self, legs: &dyn Legs, traj: &Trajectory, a_nz: &mut [f64], b: &mut [f64]) {
        let nnz = self.lin.jac_rows.len();
        let (lo, hi) = self.bounds.length;
        let (v_max, a_max, brake) = (
            self.bounds.velocity,
            self.bounds.acceleration,
            self.bounds.brake,
        );
        for node in 0..=self.stages {
            let LegNode { out, jq, ju, kq } = self.lin.node(legs, traj, node, self.stages);
            let (jac, k_jac) = (&self.lin.jac, &self.lin.k_jac);
            if node > 0 {
                // Length and velocity rows of stage `node − 1`.
                let k = node - 1;
                let row = self.first_row + k * STAGE_ROWS;
                for j in 0..LEGS {
                    let offset = out.length[j] - jq[j];
                    b[row + 2 * j] = hi - offset;
                    b[row + 2 * j + 1] = offset - lo;
                    b[row + 2 * LEGS + 2 * j] = v_max + kq[j];
                    b[row + 2 * LEGS + 2 * j + 1] = v_max - kq[j];
                }
                for (e, &kv) in k_jac.iter().enumerate() {
                    let p = &self.stage_pos[k * nnz + e];
                    for (slot, v) in [(0, jac[e]), (1, jac[e]), (3, kv)] {
                        a_nz[p[2 * slot]] = v;
                        a_nz[p[2 * slot + 1]] = -v;
                    }
                }
            }
            if node < self.stages {
                // Acceleration rows of stage `node`.
                let row = self.first_row + node * STAGE_ROWS + 4 * LEGS;
                for j in 0..LEGS {
                    let c = out.acceleration[j] - ju[j];
                    b[row + 2 * j] = a_max - c;
                    b[row + 2 * j + 1] = a_max + c;
                }
                for (e, &v) in jac.iter().enumerate() {
                    let p = &self.stage_pos[node * nnz + e];
                    a_nz[p[4]] = v;
                    a_nz[p[5]] = -v;
                }
            } else {
                // Terminal cones: `s = (h + 2a, 2 l̇, h − 2a)` with `h` the
                // distance of the linearised length to its (relaxed) bound
                // and `l̇ = J qd + K (q − q̄)`.
                for j in 0..LEGS {
                    let offset = out.length[j] - jq[j];
                    for (side, h0) in [(0, hi - offset), (1, offset - lo)] {
                        let row = self.cone_row + 3 * (2 * j + side);
                        b[row] = h0 + 2.0 * brake;
                        b[row + 1] = -2.0 * kq[j];
                        b[row + 2] = h0 - 2.0 * brake;
                    }
                }
                for (e, &kv) in k_jac.iter().enumerate() {
                    let (p, v) = (&self.cone_pos[e], jac[e]);
                    for (side, sign) in [(0, 1.0), (1, -1.0)] {
                        a_nz[p[4 * side]] = sign * v;
                        a_nz[p[4 * side + 1]] = -2.0 * v;
                        a_nz[p[4 * side + 2]] = sign * v;
                        a_nz[p[4 * side + 3]] = -2.0 * kv;
                    }
                }
            }
        }
    }
}

/// Step of the central difference of `K` in the fastest DoF, m or rad.
const K_STEP: f64 = 1e-5;

/// `K` by polarisation of the legs' velocity-product accelerations: at
/// `q̈ = 0`, `l̈_j = q̇ᵀ H_j q̇`, so column `a` of `K` is
/// `(l̈(q̇ + e_a) − l̈(q̇ − e_a))/4`, exact for the quadratic form but `2n`
/// leg evaluations (the reference of the tests).
#[cfg(test)]
fn velocity_gradient_polarised(legs: &dyn Legs, q: &[f64], qd: &[f64], k_jac: &mut [f64]) {
    let n = q.len();
    let (rows, cols) = (legs.leg_jacobian_rows(), legs.leg_jacobian_cols());
    let zeros = [0.0; MAX_DOF];
    let mut scratch = vec![0.0; rows.len()];
    let (mut plus, mut minus) = (LegOutputs::default(), LegOutputs::default());
    let mut v = [0.0; MAX_DOF];
    v[..n].copy_from_slice(qd);
    for a in 0..n {
        v[a] = qd[a] + 1.0;
        legs.eval_legs(q, &v[..n], &zeros[..n], &mut plus, &mut scratch);
        v[a] = qd[a] - 1.0;
        legs.eval_legs(q, &v[..n], &zeros[..n], &mut minus, &mut scratch);
        v[a] = qd[a];
        for e in (0..rows.len()).filter(|&e| cols[e] == a) {
            k_jac[e] = 0.25 * (plus.acceleration[rows[e]] - minus.acceleration[rows[e]]);
        }
    }
}

/// The exact-penalty cost of the legs along `traj` (nodes `1..=M`, as the
/// QP charges its slacks, but on the nonlinear legs): [`STATE_SLACK_PENALTY`]
/// times [`LegBounds::slack`] per node. Allocates nothing.
pub(crate) fn penalty(
    legs: &dyn Legs,
    bounds: &LegBounds,
    traj: &Trajectory,
    stages: usize,
) -> f64 {
    let mut jac = [0.0; LEGS * MAX_DOF];
    let jac = &mut jac[..legs.leg_jacobian_rows().len()];
    let (mut stage, mut node) = (LegOutputs::default(), LegOutputs::default());
    legs.eval_legs(traj.q(0), traj.qd(0), traj.qdd(0), &mut stage, jac);
    let mut cost = 0.0;
    for k in 1..=stages {
        let u = if k < stages {
            traj.qdd(k)
        } else {
            traj.qdd(k - 1)
        };
        legs.eval_legs(traj.q(k), traj.qd(k), u, &mut node, jac);
        cost += STATE_SLACK_PENALTY * bounds.slack(&node, &stage, k == stages);
        stage = node;
    }
    cost
}

#[cfg(test)]
mod tests {
    use super::*;
    use kinematics_gen::{Preset, Variant};

    /// The central difference of `J` along `qd` is the polarised `K` (exact
    /// for the quadratic form) within 1e-7 relative to `K`'s largest entry
    /// at moving poses of every preset with legs (measured: 2e-10), and
    /// zero at rest.
    #[test]
    fn velocity_gradient_matches_polarisation() {
        for preset in [Preset::SapphireSpace, Preset::MoogClass, Preset::RubySpace] {
            let chain =
                presets::chain(preset.name(), Variant::Exact.name()).expect("a generated preset");
            let legs = chain.legs().expect("a preset with a hexapod geometry");
            let n = chain.dof();
            let limits = chain.limits();
            let nnz = legs.leg_jacobian_rows().len();
            let mut rows = LegLinearisation::new(legs);
            let mut worst: f64 = 0.0;
            for s in 0..8 {
                let t = s as f64;
                let q: Vec<f64> = (0..n)
                    .map(|i| 0.4 * (t + 1.7 * i as f64).sin() * limits.q_max[i])
                    .collect();
                let qd: Vec<f64> = (0..n)
                    .map(|i| 0.7 * (2.3 * t - i as f64).cos() * limits.qd_max[i])
                    .collect();
                let (mut k, mut reference) = (vec![0.0; nnz], vec![0.0; nnz]);
                rows.velocity_gradient(legs, &q, &qd, &mut k);
                velocity_gradient_polarised(legs, &q, &qd, &mut reference);
                let scale = reference.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
                assert!(scale > 0.0);
                for (a, b) in k.iter().zip(&reference) {
                    worst = worst.max((a - b).abs() / scale);
                }
                rows.velocity_gradient(legs, &q, &vec![0.0; n], &mut k);
                assert!(k.iter().all(|&v| v == 0.0));
            }
            println!("{preset}: K relative difference {worst:e}");
            assert!(worst < 1e-7, "{preset}: {worst:e}");
        }
    }
}
