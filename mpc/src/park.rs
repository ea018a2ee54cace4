//! Bringing the motion system back to neutral within its limits, at the end
//! of a live run.

use crate::chain::Chain;
use crate::command::{Command, FallbackAction, FallbackReason, Status};
use crate::cueing::MotionCueing;
use crate::error::Error;
use crate::safety::Envelope;
use crate::state::{State, MAX_DOF};

/// A controller that drives every DoF to neutral (`q = 0`, `qd = 0`) at a
/// fraction of its velocity and acceleration limits, ignoring the
/// reference: per DoF the velocity follows the braking curve toward zero,
/// `qd* = −sign(q)·min(v, √(2a|q|), |q|/(4 dt))` (the last term captures
/// the target without overshoot), and the acceleration follows `qd*`
/// within `±a`. Every command passes the MPC's admissibility check, else
/// the step brakes, so the motion system stays inside its limits from any
/// stoppable state.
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
/// use mpc::{integrate, MotionCueing, Park, State};
/// let chain = Point(limits);
/// let mut park = Park::new(&chain, 0.01, 0.25).unwrap();
/// let mut s = State::new(&[0.4], &[0.2]).unwrap();
/// for _ in 0..500 {
///     let u = park.step(&s, &[]).qdd()[0];
///     let (q, qd) = integrate(s.q()[0], s.qd()[0], u, 0.01);
///     s = State::new(&[q], &[qd]).unwrap();
/// }
/// assert!(park.is_parked(&s));
/// ```
#[derive(Clone, Debug)]
pub struct Park<C> {
    chain: C,
    envelope: Envelope,
    dt: f64,
    velocity: [f64; MAX_DOF],
    acceleration: [f64; MAX_DOF],
}

/// Position (m or rad) and velocity below which a DoF counts as parked.
const PARKED: f64 = 1e-4;

impl<C: Chain> Park<C> {
    /// Parking `chain` at step `dt` with `fraction ∈ (0, 1]` of its
    /// velocity and acceleration limits (its legs too, if it has a hexapod
    /// geometry: every command passes [`crate::Mpc`]'s safety check).
    pub fn new(chain: C, dt: f64, fraction: f64) -> Result<Self, Error> {
        if !(fraction > 0.0 && fraction <= 1.0) {
            return Err(Error::InvalidSetting {
                field: "fraction",
                value: fraction,
                reason: "must be in (0, 1]",
            });
        }
        crate::timing::check_dt(dt)?;
        let envelope =
            Envelope::new(chain.limits(), chain.dof_names(), dt)?.with_legs(chain.legs());
        let limits = chain.limits();
        let (mut velocity, mut acceleration) = ([0.0; MAX_DOF], [0.0; MAX_DOF]);
        for i in 0..chain.dof() {
            velocity[i] = fraction * limits.qd_max[i].min(-limits.qd_min[i]);
            acceleration[i] = fraction * limits.qdd_max[i].min(-limits.qdd_min[i]);
        }
        Ok(Park {
            chain,
            envelope,
            dt,
            velocity,
            acceleration,
        })
    }

    /// Whether every DoF is at neutral and at rest (within 1e-4).
    pub fn is_parked(&self, state: &State) -> bool {
        state.q().iter().chain(state.qd()).all(|x| x.abs() < PARKED)
    }
}

impl<C: Chain> MotionCueing for Park<C> {
    fn dt(&self) -> f64 {
        self.dt
    }

    fn step(&mut self, state: &State, _reference: &[[f64; 6]]) -> Command {
        let n = self.envelope.dof();
        let mut u = [0.0; MAX_DOF];
        if state.dof() != n {
            return Command::wrong_dof(n, state.dof());
        }
        for (i, u) in u.iter_mut().enumerate().take(n) {
            let (q, qd, a) = (state.q()[i], state.qd()[i], self.acceleration[i]);
            let toward = (self.velocity[i])
                .min((2.0 * a * q.abs()).sqrt())
                .min(q.abs() / (4.0 * self.dt));
            let target = -q.signum() * toward;
            *u = ((target - qd) / self.dt).clamp(-a, a);
        }
        if self.envelope.is_safe(self.chain.legs(), state, &u[..n]) {
            return Command::new(&u[..n], Status::Solved, 0, 0);
        }
        self.envelope.brake(state, &mut u[..n]);
        let status = Status::Fallback {
            reason: FallbackReason::UnsafeCommand,
            action: FallbackAction::Brake,
        };
        Command::new(&u[..n], status, 0, 0)
    }
}
