//! The perceived-motion objective in the QP
//! ([`crate::CueObjective::Perceived`]): the driver's vestibular states as
//! variables, propagated exactly over every stage, the tracking cost on the
//! perceived signals and an exact penalty on perceived false cues.
//!
//! Channel `c` of `[f_x, f_y, f_z, ω_x, ω_y, ω_z]` (otoliths, then canals;
//! [`crate::Vestibular`]) has the state `v_c` (two states per otolith,
//! three per canal) and the perceived signal `p_c = C_c v_c`. Stage `k`
//! holds its output `y_k` for its `h_k` seconds, so (zero cone)
//!
//! ```text
//! v_{k+1} = Ad_c(h_k) v_k + Bd_c(h_k) (y_{k,c} − g_c)
//! ```
//!
//! with `g_c` gravity on the z otolith and 0 elsewhere, and `v_0` the state
//! the applied commands left: data, carried from step to step, as is the
//! vehicle's `v̄`, whose propagation through the window's references gives
//! the perceived reference `p̄_{k+1} = C_c v̄_{k+1}`. Stage `k` costs
//! `h_k w_c (p_{k+1,c} − p̄_{k+1,c})²`, with the tracking weights of the
//! physical objective, and `h_k ρ_c τ_{k+1,c}`: the slack `τ ≥ 0` relaxes
//! the false-cue band of node `k+1`, `|p_c| ≤ T_c` where `|p̄_c| ≤ T_c` and
//! otherwise no cue beyond `T_c` against the vehicle's sign (the false cue
//! of [`crate::perception`], `T` its thresholds). The discretisations depend
//! on `h_k` only, so `A` and `P` are constant; each step writes the stage-0
//! offsets and the bands into `b` and the references into `q`.

use crate::grid::TimeGrid;
use crate::perception::Perception;
use crate::vestibular::{input_offset, Discrete};
use crate::weights::Weights;
use qp::Triplets;

/// Channels: the three otoliths, then the three canals.
pub(crate) const CHANNELS: usize = 6;

/// Vestibular states per node.
pub(crate) const STATES: usize = 15;

/// QP variables per node: the states, then a false-cue slack per channel.
pub(crate) const NODE_VARIABLES: usize = STATES + CHANNELS;

/// First state of each channel within a node's states.
pub(crate) const OFFSET: [usize; CHANNELS + 1] = [0, 2, 4, 6, 9, 12, 15];

/// Bound of the open side of a false-cue band (m/s² or rad/s): far beyond
/// any cue, and finite, as every bound of the QP.
const FAR: f64 = 1e3;

/// Exact-penalty weights of the false-cue slacks, per unit beyond the
/// threshold and s: specific-force channels (per m/s²), rate channels (per
/// rad/s), in the ratio of the default tracking weights `w_ω / w_f`.
const FALSE_CUE_PENALTY: [f64; 2] = [200.0, 2000.0];

/// Where the QP's variables are, for the perceived rows.
pub(crate) trait Variables {
    /// The output `y_k` of channel `c`, `k ∈ 0..M`.
    fn y(&self, k: usize, c: usize) -> usize;
    /// Vestibular state `s` at node `k ∈ 1..=M`.
    fn vestibular(&self, k: usize, s: usize) -> usize;
    /// The false-cue slack of channel `c` at node `k ∈ 1..=M`.
    fn false_cue(&self, k: usize, c: usize) -> usize;
}

/// The perceived rows of a QP and the vestibular states they start from.
pub(crate) struct PerceivedRows {
    /// Per stage, the channels' discretisation over the stage's length.
    stages: Vec<[Discrete; CHANNELS]>,
    /// The channels' discretisation over one step, to carry the states.
    step: [Discrete; CHANNELS],
    durations: Vec<f64>,
    weights: [f64; CHANNELS],
    thresholds: [f64; CHANNELS],
    gravity: f64,
    /// First of the `STATES` equality rows of every stage.
    first_row: usize,
    /// First of the three band rows of every node and channel.
    band_row: usize,
    /// The simulator's (driver's) and the vehicle's states now.
    sim: [f64; STATES],
    vehicle: [f64; STATES],
    /// Both before the last [`PerceivedRows::advance`].
    before: ([f64; STATES], [f64; STATES]),
}

impl PerceivedRows {
    /// The discretisations of `perception`'s models over `grid`'s stages
    /// and over its step.
    pub fn new(perception: &Perception, weights: &Weights, grid: &TimeGrid, dt: f64) -> Self {
        let models = perception.vestibular();
        let durations: Vec<f64> = (0..grid.stages()).map(|k| grid.duration(k)).collect();
        let step = models.discretise(dt);
        for (c, d) in step.iter().enumerate() {
            debug_assert_eq!(d.n, OFFSET[c + 1] - OFFSET[c]);
        }
        // An otolith's sustained output is its DC gain times the input:
        // the weights are divided by the gain squared, so a sustained
        // perceived error costs what the same physical one does.
        let mut tracking = weights.tracking();
        for (w, o) in tracking.iter_mut().zip(models.otolith()) {
            *w /= o.gain * o.gain;
        }
        PerceivedRows {
            stages: durations.iter().map(|&h| models.discretise(h)).collect(),
            step,
            durations,
            weights: tracking,
            thresholds: perception.thresholds().channels(),
            gravity: perception.gravity(),
            first_row: 0,
            band_row: 0,
            sim: [0.0; STATES],
            vehicle: [0.0; STATES],
            before: ([0.0; STATES], [0.0; STATES]),
        }
    }

    /// Appends the tracking cost of the perceived signals to `p` (upper
    /// triangle) and the slacks' penalties to `lin`.
    pub fn push_cost(&self, vars: &dyn Variables, p: &mut Triplets, lin: &mut [f64]) {
        for (k, &h) in self.durations.iter().enumerate() {
            for c in 0..CHANNELS {
                let w = 2.0 * h * self.weights[c];
                let out = &self.stages[k][c].c;
                for a in 0..out.len() {
                    for b in a..out.len() {
                        let (va, vb) = (
                            vars.vestibular(k + 1, OFFSET[c] + a),
                            vars.vestibular(k + 1, OFFSET[c] + b),
                        );
                        p.push(va, vb, w * out[a] * out[b]);
                    }
                }
                lin[vars.false_cue(k + 1, c)] = h * FALSE_CUE_PENALTY[c / 3];
            }
        }
    }

    /// Appends the state equations of every stage to `a`, `b` (where the
    /// zero cone's block continues); the offsets come with
    /// [`PerceivedRows::set`].
    pub fn push_equalities(&mut self, vars: &dyn Variables, a: &mut Triplets, b: &mut Vec<f64>) {
        self.first_row = b.len();
        for (k, stage) in self.stages.iter().enumerate() {
            for (c, d) in stage.iter().enumerate() {
                for s in 0..d.n {
                    let row = b.len();
                    a.push(row, vars.vestibular(k + 1, OFFSET[c] + s), 1.0);
                    if k > 0 {
                        for j in 0..d.n {
                            a.push(row, vars.vestibular(k, OFFSET[c] + j), -d.ad[s * d.n + j]);
                        }
                    }
                    a.push(row, vars.y(k, c), -d.bd[s]);
                    b.push(0.0);
                }
            }
        }
    }

    /// Appends the false-cue bands and `τ ≥ 0` of every node (three
    /// nonnegative rows per channel) to `a`, `b`; the bounds come with
    /// [`PerceivedRows::set`].
    pub fn push_bands(&mut self, vars: &dyn Variables, a: &mut Triplets, b: &mut Vec<f64>) {
        self.band_row = b.len();
        for (k, stage) in self.stages.iter().enumerate() {
            for (c, d) in stage.iter().enumerate() {
                let tau = vars.false_cue(k + 1, c);
                let row = b.len();
                for (side, sign) in [(0, 1.0), (1, -1.0)] {
                    for (j, &cj) in d.c.iter().enumerate() {
                        a.push(row + side, vars.vestibular(k + 1, OFFSET[c] + j), sign * cj);
                    }
                    a.push(row + side, tau, -1.0);
                }
                a.push(row + 2, tau, -1.0);
                b.extend([0.0; 3]);
            }
        }
    }

    /// Walks the window `refs` (stage references): for every stage `k`
    /// and channel `c`, `each(k, c, p̄, (lo, hi))` with `p̄` the perceived
    /// reference of node `k+1` (the vehicle's state now propagated through
    /// the references) and `(lo, hi)` its false-cue band.
    pub fn targets(&self, refs: &[[f64; 6]], mut each: impl FnMut(usize, usize, f64, (f64, f64))) {
        let mut vehicle = self.vehicle;
        for (k, (stage, r)) in self.stages.iter().zip(refs).enumerate() {
            for (c, d) in stage.iter().enumerate() {
                let range = OFFSET[c]..OFFSET[c + 1];
                d.propagate(&mut vehicle[range.clone()], r[c] - self.input_offset(c));
                let p = d.output(&vehicle[range]);
                let t = self.thresholds[c];
                let band = if p > t {
                    (-t, FAR)
                } else if p < -t {
                    (-FAR, t)
                } else {
                    (-t, t)
                };
                each(k, c, p, band);
            }
        }
    }

    /// Writes the stage-0 offsets (from the driver's state now), the
    /// perceived references of the window `refs` (stage references, from
    /// the vehicle's state now) into `lin`, and the bands into `b`.
    pub fn set(&self, vars: &dyn Variables, refs: &[[f64; 6]], b: &mut [f64], lin: &mut [f64]) {
        for (k, stage) in self.stages.iter().enumerate() {
            for (c, d) in stage.iter().enumerate() {
                // The equations' data: `Ad v_0 − Bd g` at stage 0 (`v_0`
                // the driver's state now), `−Bd g` after it.
                let row = self.first_row + k * STATES + OFFSET[c];
                let offset = &mut b[row..row + d.n];
                if k == 0 {
                    offset.copy_from_slice(&self.sim[OFFSET[c]..OFFSET[c + 1]]);
                } else {
                    offset.fill(0.0);
                }
                d.propagate(offset, -self.input_offset(c));
            }
        }
        self.targets(refs, |k, c, p, (lo, hi)| {
            let w = -2.0 * self.durations[k] * self.weights[c] * p;
            for (j, &cj) in self.stages[k][c].c.iter().enumerate() {
                lin[vars.vestibular(k + 1, OFFSET[c] + j)] = w * cj;
            }
            let row = self.band_row + 3 * (k * CHANNELS + c);
            b[row] = hi;
            b[row + 1] = -lo;
        });
    }

    /// The discretisation of channel `c` over stage `k`.
    pub fn stage(&self, k: usize, c: usize) -> &Discrete {
        &self.stages[k][c]
    }

    /// The tracking weight of channel `c` per s.
    pub fn weight(&self, c: usize) -> f64 {
        self.weights[c]
    }

    /// The penalty of channel `c`'s false-cue slack over stage `k`.
    pub fn penalty(&self, k: usize, c: usize) -> f64 {
        self.durations[k] * FALSE_CUE_PENALTY[c / 3]
    }

    /// What channel `c`'s model subtracts from its input (gravity on the
    /// z otolith).
    pub fn input_offset(&self, c: usize) -> f64 {
        input_offset(c, self.gravity)
    }

    /// The driver's vestibular states now.
    pub fn driver(&self) -> &[f64; STATES] {
        &self.sim
    }

    /// Advances the driver's state with the output `y` applied over one
    /// step, and the vehicle's with its reference sample `r` of the step;
    /// `again`: the step's command was replaced, so the last advance is
    /// undone first.
    pub fn advance(&mut self, y: &[f64; 6], r: &[f64; 6], again: bool) {
        if again {
            (self.sim, self.vehicle) = self.before;
        } else {
            self.before = (self.sim, self.vehicle);
        }
        for (c, d) in self.step.iter().enumerate() {
            let g = input_offset(c, self.gravity);
            let range = OFFSET[c]..OFFSET[c + 1];
            d.propagate(&mut self.sim[range.clone()], y[c] - g);
            d.propagate(&mut self.vehicle[range], r[c] - g);
        }
    }

    /// Both states back to rest.
    pub fn reset(&mut self) {
        self.sim = [0.0; STATES];
        self.vehicle = [0.0; STATES];
        self.before = (self.sim, self.vehicle);
    }

    /// The driver's perceived signals now.
    #[cfg(test)]
    fn perceived(&self) -> [f64; 6] {
        std::array::from_fn(|c| self.step[c].output(&self.sim[OFFSET[c]..OFFSET[c + 1]]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Blocking;
    use crate::vestibular::Vestibular;

    /// Propagating the states stage by stage over a blocked grid, each
    /// stage's input held, is the step-by-step model of
    /// [`Vestibular::perceive`] on the same held inputs, to rounding: the
    /// zero-order hold is exact for any stage length.
    #[test]
    fn stages_compose_the_step_model() {
        let dt = 0.01;
        let blocks = Blocking::Growing(2).blocks(200).unwrap();
        let grid = TimeGrid::new(&blocks, dt);
        let perception = Perception::default();
        let rows = PerceivedRows::new(&perception, &Weights::default(), &grid, dt);
        let g = perception.gravity();
        let inputs: Vec<[f64; 6]> = (0..grid.stages())
            .map(|k| {
                let t = k as f64;
                [
                    t.sin(),
                    (0.7 * t).cos(),
                    g + 0.3 * t.sin(),
                    0.1 * t.cos(),
                    -0.05 * t,
                    0.2 * (1.3 * t).sin(),
                ]
            })
            .collect();
        let mut samples = Vec::new();
        for (k, y) in inputs.iter().enumerate() {
            samples.extend(std::iter::repeat_n(
                *y,
                grid.step_of(k + 1) - grid.step_of(k),
            ));
        }
        samples.push(inputs[0]);
        let stepwise = Vestibular::reid_nahon().perceive(&samples, dt, g);
        let mut state = [0.0; STATES];
        let mut worst: f64 = 0.0;
        for (k, (stage, y)) in rows.stages.iter().zip(&inputs).enumerate() {
            for (c, d) in stage.iter().enumerate() {
                let range = OFFSET[c]..OFFSET[c + 1];
                d.propagate(
                    &mut state[range.clone()],
                    y[c] - input_offset(c, rows.gravity),
                );
                let p = d.output(&state[range]);
                let q = stepwise[grid.step_of(k + 1)][c];
                worst = worst.max((p - q).abs());
            }
        }
        assert!(worst < 1e-10, "{worst:e}");
    }

    /// At rest (the vehicle and the driver at 1 g, level) the carried
    /// states stay at zero, and a sustained specific force settles at the
    /// otolith's DC gain.
    #[test]
    fn advance_carries_the_states() {
        let grid = TimeGrid::new(&[1, 1, 2], 0.05);
        let perception = Perception::default();
        let mut rows = PerceivedRows::new(&perception, &Weights::default(), &grid, 0.05);
        let g = perception.gravity();
        let rest = [0.0, 0.0, g, 0.0, 0.0, 0.0];
        for _ in 0..100 {
            rows.advance(&rest, &rest, false);
        }
        assert_eq!(rows.perceived(), [0.0; 6]);
        let push = [1.0, 0.0, g, 0.0, 0.0, 0.0];
        for _ in 0..20_000 {
            rows.advance(&push, &rest, false);
        }
        let p = rows.perceived();
        assert!((p[0] - 0.4).abs() < 1e-9, "{p:?}");
        // A replaced command replaces the last advance, not adds to it.
        let settled = rows.sim;
        rows.advance(&rest, &rest, false);
        rows.advance(&push, &rest, true);
        assert_eq!(rows.sim, settled);
    }
}
