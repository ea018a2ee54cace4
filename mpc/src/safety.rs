//! The safe set of the motion system and the braking command that keeps a
//! state inside it.
//!
//! A state `(q, qd)` of one DoF is *stoppable* if the braking law
//! `qdd = −sign(qd)·min(a, |qd|/dt)` (full deceleration `a` toward rest,
//! held per step, with the last step just stopping) brings it to rest
//! inside `[q_min, q_max]`. With `qd = a·dt·(m + f)`, `m` integer and
//! `0 ≤ f < 1`, braking travels exactly
//!
//! ```text
//! D(qd) = qd²/(2a) + a·dt²·f(1 − f)/2  ≤  qd²/(2a) + a·dt²/8,
//! ```
//!
//! and the state one braking step later is on the same braking path, so
//! `q + D(qd)` is invariant under braking: braking from a stoppable state
//! stays stoppable and inside the limits, also between samples (braking is
//! monotone). A command is *admissible* if it is within the acceleration
//! limits, the continuous trajectory of the step stays within the position
//! limits, the next velocity is within its limits and the next state is
//! stoppable. The MPC applies only admissible commands, else falls back.

use cuegen_runtime::{HexapodLimits, LegOutputs, Legs};

use crate::chain::Limits;
use crate::error::Error;
use crate::integrator;
use crate::state::{State, MAX_DOF};

/// Relative shrink of the position limits in the admissibility check, so
/// that rounding in the braking invariant cannot touch the real limits.
const SAFE_SHRINK: f64 = 1e-9;

/// Relative margin of the QP bounds inside the safe set, larger than the
/// solver's feasibility tolerance so a solved plan passes the exact check.
pub(crate) const QP_MARGIN: f64 = 1e-5;

/// Per-DoF bounds of the QP (already shrunk by the margins).
#[derive(Clone, Copy, Debug)]
pub struct QpBounds {
    /// Position bounds at the samples.
    pub q: (f64, f64),
    /// Velocity bounds.
    pub qd: (f64, f64),
    /// Acceleration bounds.
    pub qdd: (f64, f64),
    /// Deceleration available toward `q.1` (`> 0`).
    pub brake_up: f64,
    /// Acceleration available toward `q.0` (`> 0`).
    pub brake_down: f64,
}

/// Limits, step and the derived safe set of every DoF: the exact safety
/// check ([`Envelope::is_safe`]) and the braking command
/// ([`Envelope::brake`]) of the MPC, which other [`crate::MotionCueing`]
/// implementations (the washout) apply too.
#[derive(Clone, Debug)]
pub struct Envelope {
    dof: usize,
    dt: f64,
    q_min: [f64; MAX_DOF],
    q_max: [f64; MAX_DOF],
    qd_min: [f64; MAX_DOF],
    qd_max: [f64; MAX_DOF],
    qdd_min: [f64; MAX_DOF],
    qdd_max: [f64; MAX_DOF],
    /// Whether the position box of each DoF is a limit (not for the DoFs
    /// of a hexapod in [`HexapodLimits::Legs`]).
    boxed: [bool; MAX_DOF],
}

impl Envelope {
    /// Validates the limits (lengths, finite, `min < 0 < max`) and stores them.
    pub fn new(limits: &Limits, names: &[&str], dt: f64) -> Result<Self, Error> {
        let dof = names.len();
        if dof > MAX_DOF {
            return Err(Error::TooManyDof { dof, max: MAX_DOF });
        }
        let mut e = Envelope {
            dof,
            dt,
            q_min: [0.0; MAX_DOF],
            q_max: [0.0; MAX_DOF],
            qd_min: [0.0; MAX_DOF],
            qd_max: [0.0; MAX_DOF],
            qdd_min: [0.0; MAX_DOF],
            qdd_max: [0.0; MAX_DOF],
            boxed: [true; MAX_DOF],
        };
        let fields: [(&'static str, &[f64], &mut [f64; MAX_DOF], bool); 6] = [
            ("q_min", &limits.q_min, &mut e.q_min, false),
            ("q_max", &limits.q_max, &mut e.q_max, true),
            ("qd_min", &limits.qd_min, &mut e.qd_min, false),
            ("qd_max", &limits.qd_max, &mut e.qd_max, true),
            ("qdd_min", &limits.qdd_min, &mut e.qdd_min, false),
            ("qdd_max", &limits.qdd_max, &mut e.qdd_max, true),
        ];
        for (field, values, store, upper) in fields {
            if values.len() != dof {
                return Err(Error::DimensionMismatch {
                    what: field,
                    expected: dof,
                    got: values.len(),
                });
            }
            for (i, &value) in values.iter().enumerate() {
                let ok = value.is_finite() && if upper { value > 0.0 } else { value < 0.0 };
                if !ok {
                    return Err(Error::InvalidLimit {
                        dof: i,
                        name: names[i].to_string(),
                        field,
                        value,
                        reason: if upper {
                            "an upper limit must be finite and > 0"
                        } else {
                            "a lower limit must be finite and < 0"
                        },
                    });
                }
                store[i] = value;
            }
        }
        for i in 0..dof {
            let q = e.qp_bounds(i).q;
            if !(q.0 < 0.0 && q.1 > 0.0) {
                return Err(Error::InvalidSetting {
                    field: "dt",
                    value: dt,
                    reason: "the braking margin a*dt^2/4 leaves no position range around neutral",
                });
            }
        }
        Ok(e)
    }

    /// The envelope of a chain with `legs`: in [`HexapodLimits::Legs`] the
    /// position boxes of the DoFs the legs depend on are no limits (the
    /// legs are, in [`Envelope::is_safe`] and the QP's leg rows).
    pub fn with_legs(mut self, legs: Option<&dyn Legs>) -> Self {
        if let Some(legs) = legs.filter(|l| l.hexapod_limits() == HexapodLimits::Legs) {
            for &i in legs.leg_jacobian_cols() {
                if i < self.dof {
                    self.boxed[i] = false;
                }
            }
        }
        self
    }

    /// Whether the position box of DoF `i` is a limit.
    pub fn is_boxed(&self, i: usize) -> bool {
        self.boxed[i]
    }

    /// Number of DoF.
    pub fn dof(&self) -> usize {
        self.dof
    }

    /// Half-ranges `(q, qd, qdd)` of DoF `i`, the scales of the cost.
    pub fn half_ranges(&self, i: usize) -> (f64, f64, f64) {
        (
            0.5 * (self.q_max[i] - self.q_min[i]),
            0.5 * (self.qd_max[i] - self.qd_min[i]),
            0.5 * (self.qdd_max[i] - self.qdd_min[i]),
        )
    }

    /// QP bounds of DoF `i`. Positions are shrunk by `2·a·dt²/8` (plus a
    /// tiny margin): one `a·dt²/8` covers the peak between samples, the
    /// other the gap between continuous braking (which the QP's terminal
    /// cone models) and the discrete braking law, so that a QP-feasible
    /// next state is stoppable in the exact sense of this module.
    pub fn qp_bounds(&self, i: usize) -> QpBounds {
        let (sq, sqd, sqdd) = self.half_ranges(i);
        let dt2 = self.dt * self.dt;
        let brake_up = -self.qdd_min[i];
        let brake_down = self.qdd_max[i];
        QpBounds {
            q: (
                self.q_min[i] + brake_down * dt2 / 4.0 + QP_MARGIN * sq,
                self.q_max[i] - brake_up * dt2 / 4.0 - QP_MARGIN * sq,
            ),
            qd: (
                self.qd_min[i] + QP_MARGIN * sqd,
                self.qd_max[i] - QP_MARGIN * sqd,
            ),
            qdd: (
                self.qdd_min[i] + QP_MARGIN * sqdd,
                self.qdd_max[i] - QP_MARGIN * sqdd,
            ),
            brake_up,
            brake_down,
        }
    }

    /// Clamps accelerations into their limits.
    pub fn clamp(&self, qdd: &mut [f64]) {
        for (i, u) in qdd.iter_mut().enumerate() {
            *u = u.clamp(self.qdd_min[i], self.qdd_max[i]);
        }
    }

    /// The braking command of `state` (full deceleration toward rest).
    pub fn brake(&self, state: &State, qdd: &mut [f64]) {
        for (i, (u, &v)) in qdd.iter_mut().zip(state.qd()).enumerate() {
            *u = (-v / self.dt).clamp(self.qdd_min[i], self.qdd_max[i]);
        }
    }

    /// Whether `qdd` is admissible from `state` (see the module doc).
    pub fn is_admissible(&self, state: &State, qdd: &[f64]) -> bool {
        (0..self.dof).all(|i| self.is_admissible_dof(i, state.q()[i], state.qd()[i], qdd[i]))
    }

    fn is_admissible_dof(&self, i: usize, q: f64, v: f64, u: f64) -> bool {
        let (sq, _, _) = self.half_ranges(i);
        let lo = self.q_min[i] + SAFE_SHRINK * sq;
        let hi = self.q_max[i] - SAFE_SHRINK * sq;
        if !(u >= self.qdd_min[i] && u <= self.qdd_max[i]) {
            return false;
        }
        let (q_lo, q_hi) = integrator::position_range(q, v, u, self.dt);
        let (q1, v1) = integrator::step(q, v, u, self.dt);
        if !(v1 >= self.qd_min[i] && v1 <= self.qd_max[i]) {
            return false;
        }
        if !self.boxed[i] {
            return true;
        }
        if !(q_lo >= lo && q_hi <= hi) {
            return false;
        }
        if v1 > 0.0 {
            q1 + braking_distance(v1, -self.qdd_min[i], self.dt) <= hi
        } else {
            q1 - braking_distance(-v1, self.qdd_max[i], self.dt) >= lo
        }
    }
}

impl Envelope {
    /// [`Envelope::is_admissible`] and, for a chain with a hexapod
    /// geometry, the legs: from `state` under `qdd` and then along the whole
    /// braking path to rest (the braking law of [`Envelope::brake`], step
    /// by step), the exact leg lengths stay inside their limits and the
    /// leg speeds within theirs. Each step is checked at its middle and its
    /// end; between those samples a leg can bulge by at most `A (dt/2)²/8`
    /// if its acceleration stays below `A`, and the lengths keep twice that
    /// margin with `A` the largest of the sampled leg accelerations and the
    /// leg acceleration limit; the speeds, sampled at the start too, keep
    /// twice the peak a speed can reach between samples at the jerk of the
    /// sampled accelerations. So braking from a state this admits is
    /// admitted again (its path is the tail of the one checked), and the
    /// braking fallback keeps every leg within its stroke. Allocates
    /// nothing.
    pub fn is_safe(&self, legs: Option<&dyn Legs>, state: &State, qdd: &[f64]) -> bool {
        self.is_admissible(state, qdd)
            && legs.is_none_or(|legs| self.legs_stay_inside(legs, state, qdd))
    }

    fn legs_stay_inside(&self, legs: &dyn Legs, state: &State, qdd: &[f64]) -> bool {
        let n = self.dof;
        let limits = *legs.leg_limits();
        let nnz = legs.leg_jacobian_rows().len();
        let mut jac = [0.0; 6 * MAX_DOF];
        let (mut q, mut qd, mut u) = ([0.0; MAX_DOF], [0.0; MAX_DOF], [0.0; MAX_DOF]);
        q[..n].copy_from_slice(state.q());
        qd[..n].copy_from_slice(state.qd());
        u[..n].copy_from_slice(qdd);
        // Steps to rest at full braking from the speeds after the
        // commanded step (from the speeds before it, a command that speeds
        // a DoF up left the end of its braking path unchecked), plus the
        // commanded step and one.
        let steps = (0..n)
            .map(|i| {
                (qd[i] + u[i] * self.dt).abs() / (self.qdd_max[i].min(-self.qdd_min[i]) * self.dt)
            })
            .fold(0.0, f64::max)
            .min(1e5) as usize
            + 2;
        let mut out = LegOutputs::default();
        for _ in 0..steps {
            let mut accel = limits.acceleration_max;
            let (mut qs, mut vs) = ([0.0; MAX_DOF], [0.0; MAX_DOF]);
            let mut samples = [LegOutputs::default(); 3];
            for (sample, tau) in samples.iter_mut().zip([0.0, 0.5 * self.dt, self.dt]) {
                for i in 0..n {
                    (qs[i], vs[i]) = integrator::step(q[i], qd[i], u[i], tau);
                }
                legs.eval_legs(&qs[..n], &vs[..n], &u[..n], &mut out, &mut jac[..nnz]);
                accel = out.acceleration.iter().fold(accel, |a, x| a.max(x.abs()));
                *sample = out;
            }
            let margin = 2.0 * accel * (0.5 * self.dt).powi(2) / 8.0;
            let inside =
                |l: &f64| *l >= limits.length_min + margin && *l <= limits.length_max - margin;
            if !samples[1..].iter().flat_map(|s| &s.length).all(inside) {
                return false;
            }
            // A speed can peak between samples by `|l⃛| (dt/2)²/8`; twice
            // that with `l⃛` from the sampled accelerations' change.
            for leg in 0..6 {
                let jerk = (samples[1].acceleration[leg] - samples[0].acceleration[leg])
                    .abs()
                    .max((samples[2].acceleration[leg] - samples[1].acceleration[leg]).abs())
                    / (0.5 * self.dt);
                let bound = limits.velocity_max - 2.0 * jerk * (0.5 * self.dt).powi(2) / 8.0;
                // NaN (a pose the legs cannot reach) fails too.
                if !samples.iter().all(|s| s.velocity[leg].abs() <= bound) {
                    return false;
                }
            }
            q = qs;
            qd = vs;
            if qd[..n].iter().all(|&v| v.abs() <= REST_SPEED) {
                break;
            }
            let next = State::new(&q[..n], &qd[..n]).expect("finite integration of finite values");
            self.brake(&next, &mut u[..n]);
        }
        // `steps` covers the braking law to rest (each step removes a·dt of
        // speed, the last one the rest): a path that is not at rest by then
        // is not admitted.
        qd[..n].iter().all(|&v| v.abs() <= REST_SPEED)
    }
}

/// A speed (m/s or rad/s) below which the braking path is at rest: what
/// the braking law's last step leaves of a speed is rounding.
const REST_SPEED: f64 = 1e-9;

/// Distance `D(v)` travelled by the discrete braking law from speed `v ≥ 0`
/// with deceleration `a > 0` and step `dt` (see the module doc).
pub(crate) fn braking_distance(v: f64, a: f64, dt: f64) -> f64 {
    let x = v / (a * dt);
    let f = x - x.floor();
    v * v / (2.0 * a) + a * dt * dt * f * (1.0 - f) / 2.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use cuegen_runtime::LegLimits;

    /// `D(v)` equals the distance of simulating the braking law step by
    /// step (exact integration), to rounding.
    #[test]
    fn braking_distance_matches_simulation() {
        let (a, dt) = (5.0, 0.05);
        for j in 0..200 {
            let v0 = j as f64 * 0.0137;
            let (mut q, mut v) = (0.0, v0);
            while v > 0.0 {
                let u = (-v / dt).max(-a);
                (q, v) = integrator::step(q, v, u, dt);
            }
            assert!((q - braking_distance(v0, a, dt)).abs() < 1e-12, "v0 {v0}");
        }
    }

    fn envelope() -> Envelope {
        let limits = Limits {
            q_min: vec![-0.3],
            q_max: vec![0.2],
            qd_min: vec![-0.5],
            qd_max: vec![0.4],
            qdd_min: vec![-4.0],
            qdd_max: vec![5.0],
        };
        Envelope::new(&limits, &["x"], 0.05).unwrap()
    }

    /// Braking from any admissible next state keeps every later braking
    /// step admissible until rest (the invariant of the module doc).
    #[test]
    fn braking_keeps_admissible() {
        let e = envelope();
        let mut checked = 0;
        for iq in 0..=50 {
            for iv in 0..=50 {
                let q = -0.3 + 0.5 * iq as f64 / 50.0;
                let v = -0.5 + 0.9 * iv as f64 / 50.0;
                let mut s = State::new(&[q], &[v]).unwrap();
                let mut u = [0.0];
                e.brake(&s, &mut u);
                if !e.is_admissible(&s, &u) {
                    continue;
                }
                checked += 1;
                for _ in 0..100 {
                    e.brake(&s, &mut u);
                    assert!(e.is_admissible(&s, &u), "q {q} v {v}");
                    let (q1, v1) = integrator::step(s.q()[0], s.qd()[0], u[0], 0.05);
                    s = State::new(&[q1], &[v1]).unwrap();
                }
                assert!(s.qd()[0].abs() < 1e-12);
            }
        }
        assert!(checked > 1000, "{checked}");
    }

    /// Six legs of length `1 + q` on the one DoF of [`envelope`].
    struct OneDofLegs(LegLimits);

    impl Legs for OneDofLegs {
        fn leg_limits(&self) -> &LegLimits {
            &self.0
        }
        fn leg_jacobian_rows(&self) -> &[usize] {
            &[0, 1, 2, 3, 4, 5]
        }
        fn leg_jacobian_cols(&self) -> &[usize] {
            &[0; 6]
        }
        fn leg_lengths(&self, q: &[f64], length: &mut [f64; 6]) {
            *length = [1.0 + q[0]; 6];
        }
        fn eval_legs(
            &self,
            q: &[f64],
            qd: &[f64],
            qdd: &[f64],
            legs: &mut LegOutputs,
            jac: &mut [f64],
        ) {
            legs.length = [1.0 + q[0]; 6];
            legs.velocity = [qd[0]; 6];
            legs.acceleration = [qdd[0]; 6];
            jac.fill(1.0);
        }
    }

    /// A command that speeds the DoF up (0.1 → 0.35 m/s) needs two braking
    /// steps after it, where the speed before it needed one: the legs'
    /// check follows the path to rest (27.5 mm on), so a stroke ending at
    /// 26 mm refuses the command, and one at 50 mm admits it.
    #[test]
    fn leg_check_follows_the_braking_path_to_rest() {
        let e = envelope();
        let state = State::new(&[0.0], &[0.1]).unwrap();
        let legs = |length_max| {
            OneDofLegs(LegLimits {
                length_min: 0.9,
                length_max,
                velocity_max: 1.0,
                acceleration_max: 5.0,
            })
        };
        assert!(e.is_admissible(&state, &[5.0]));
        assert!(!e.is_safe(Some(&legs(1.026)), &state, &[5.0]));
        assert!(e.is_safe(Some(&legs(1.05)), &state, &[5.0]));
    }

    /// Limits with a wrong sign or length are rejected with their data.
    #[test]
    fn rejects_bad_limits() {
        let mut limits = Limits {
            q_min: vec![-0.3],
            q_max: vec![0.2],
            qd_min: vec![-0.5],
            qd_max: vec![0.4],
            qdd_min: vec![-4.0],
            qdd_max: vec![5.0],
        };
        limits.qd_max[0] = -1.0;
        let err = Envelope::new(&limits, &["x"], 0.05).unwrap_err();
        assert!(matches!(
            err,
            Error::InvalidLimit {
                dof: 0,
                field: "qd_max",
                ..
            }
        ));
        limits.qd_max = vec![];
        let err = Envelope::new(&limits, &["x"], 0.05).unwrap_err();
        assert!(matches!(
            err,
            Error::DimensionMismatch { what: "qd_max", .. }
        ));
    }
}
