//! Classical washout filter with tilt coordination: the baseline that
//! motion-cueing studies compare against.
//!
//! Per translational axis (`x_h`, `y_h`, `z_h`) the reference specific force
//! minus gravity (`f_x`, `f_y`, `f_z − g`), scaled, passes a second-order
//! and a first-order high-pass filter (third-order washout) and is the
//! desired acceleration, integrated into a desired position and velocity.
//! Per tilt axis (`phi`, `theta`) the low-passed lateral/longitudinal
//! specific force gives the tilt angle `φ = asin(f_y/g)`,
//! `θ = −asin(f_x/g)` (capped at 90 % of the range), rate-limited to the
//! perception threshold, plus the
//! integral of the second-order high-passed body rate; `psi` gets only the
//! high-passed yaw rate. Each DoF then tracks its desired trajectory with
//! feed-forward plus a PD term; any other DoF is held at neutral. Filters
//! are discretised with the bilinear transform. The command passes the
//! same safety check as the MPC and falls back to braking.

use crate::chain::Chain;
use crate::command::{Command, FallbackAction, FallbackReason, Status};
use crate::cueing::MotionCueing;
use crate::error::Error;
use crate::integrator;
use crate::safety::Envelope;
use crate::state::{State, MAX_DOF};

/// Gravity assumed by the tilt coordination, m/s².
const G: f64 = 9.81;

/// Parameters of [`Washout`] (frequencies in rad/s).
#[derive(Clone, Debug, PartialEq)]
pub struct WashoutSettings {
    /// Step in s. Default `0.05`.
    pub dt: f64,
    /// Gain on the translational specific force. Default `0.6`.
    pub scale: f64,
    /// Natural frequency of the second-order translational high-pass per
    /// axis x, y, z. Default `[2.5, 2.5, 4.0]`.
    pub hp_frequency: [f64; 3],
    /// Damping of the translational high-pass. Default `1`.
    pub hp_damping: f64,
    /// Break frequency of the first-order translational high-pass.
    /// Default `0.5`.
    pub hp_break: f64,
    /// Natural frequency of the second-order tilt low-pass (damping 1).
    /// Default `2`.
    pub tilt_frequency: f64,
    /// Tilt-rate limit in rad/s. Default `3°/s`.
    pub tilt_rate_limit: f64,
    /// Natural frequency of the second-order body-rate high-pass (damping 1).
    /// Default `1`.
    pub rate_frequency: f64,
    /// Bandwidth of the tracking PD (critically damped). Default `5`.
    pub tracking_frequency: f64,
}

impl Default for WashoutSettings {
    fn default() -> Self {
        WashoutSettings {
            dt: 0.05,
            scale: 0.6,
            hp_frequency: [2.5, 2.5, 4.0],
            hp_damping: 1.0,
            hp_break: 0.5,
            tilt_frequency: 2.0,
            tilt_rate_limit: 3f64.to_radians(),
            rate_frequency: 1.0,
            tracking_frequency: 5.0,
        }
    }
}

impl WashoutSettings {
    fn validate(&self) -> Result<(), Error> {
        let fields = [
            ("dt", self.dt),
            ("scale", self.scale),
            ("hp_frequency[0]", self.hp_frequency[0]),
            ("hp_frequency[1]", self.hp_frequency[1]),
            ("hp_frequency[2]", self.hp_frequency[2]),
            ("hp_damping", self.hp_damping),
            ("hp_break", self.hp_break),
            ("tilt_frequency", self.tilt_frequency),
            ("tilt_rate_limit", self.tilt_rate_limit),
            ("rate_frequency", self.rate_frequency),
            ("tracking_frequency", self.tracking_frequency),
        ];
        for (field, value) in fields {
            if !(value.is_finite() && value > 0.0) {
                return Err(Error::InvalidSetting {
                    field,
                    value,
                    reason: "must be finite and > 0",
                });
            }
        }
        Ok(())
    }
}

/// A second-order IIR section, transposed direct form II.
#[derive(Clone, Copy, Debug, Default)]
struct Biquad {
    b: [f64; 3],
    a: [f64; 2],
    z: [f64; 2],
}

impl Biquad {
    /// Bilinear transform of `(n2 s² + n1 s + n0) / (d2 s² + d1 s + d0)`.
    fn analog(n: [f64; 3], d: [f64; 3], dt: f64) -> Self {
        let k = 2.0 / dt;
        let k2 = k * k;
        let a0 = d[0] * k2 + d[1] * k + d[2];
        Biquad {
            b: [
                (n[0] * k2 + n[1] * k + n[2]) / a0,
                (2.0 * n[2] - 2.0 * n[0] * k2) / a0,
                (n[0] * k2 - n[1] * k + n[2]) / a0,
            ],
            a: [
                (2.0 * d[2] - 2.0 * d[0] * k2) / a0,
                (d[0] * k2 - d[1] * k + d[2]) / a0,
            ],
            z: [0.0; 2],
        }
    }
    fn high_pass2(w: f64, zeta: f64, dt: f64) -> Self {
        Biquad::analog([1.0, 0.0, 0.0], [1.0, 2.0 * zeta * w, w * w], dt)
    }
    fn high_pass1(w: f64, dt: f64) -> Self {
        Biquad::analog([0.0, 1.0, 0.0], [0.0, 1.0, w], dt)
    }
    fn low_pass2(w: f64, dt: f64) -> Self {
        Biquad::analog([0.0, 0.0, w * w], [1.0, 2.0 * w, w * w], dt)
    }
    fn apply(&mut self, x: f64) -> f64 {
        let y = self.b[0] * x + self.z[0];
        self.z[0] = self.b[1] * x - self.a[0] * y + self.z[1];
        self.z[1] = self.b[2] * x - self.a[1] * y;
        y
    }
}

/// Desired-trajectory generator of one DoF.
#[derive(Clone, Copy, Debug)]
enum Channel {
    /// Specific-force channel `axis` (0..3) through the third-order washout.
    Translation {
        axis: usize,
        hp2: Biquad,
        hp1: Biquad,
    },
    /// Tilt from specific-force channel `force` (sign `sign`) plus the
    /// high-passed body rate `rate`; `tilt` is `None` for yaw.
    Rotation {
        rate: usize,
        hp: Biquad,
        tilt: Option<(usize, f64, Biquad)>,
        tilt_angle: f64,
        rate_angle: f64,
    },
    /// Held at neutral.
    Neutral,
}

/// Classical washout with tilt coordination (see the module docs), for a
/// chain with DoF named `x_h, y_h, z_h, phi, theta, psi` (others held at
/// neutral).
///
/// # Example
///
/// ```
/// # use mpc::{Chain, Limits};
/// # struct Hex(Limits);
/// # impl Chain for Hex {
/// #     fn dof(&self) -> usize { 6 }
/// #     fn dof_names(&self) -> &[&str] { &["x_h", "y_h", "z_h", "phi", "theta", "psi"] }
/// #     fn limits(&self) -> &Limits { &self.0 }
/// #     fn jacobian_rows(&self) -> &[usize] { &[] }
/// #     fn jacobian_cols(&self) -> &[usize] { &[] }
/// #     fn eval(&self, _: &[f64], _: &[f64], _: &[f64], y: &mut [f64; 6]) { *y = [0.0, 0.0, 9.81, 0.0, 0.0, 0.0]; }
/// #     fn eval_with_jacobian(&self, q: &[f64], v: &[f64], a: &[f64], y: &mut [f64; 6], _: &mut [f64]) { self.eval(q, v, a, y); }
/// # }
/// # let (lo, hi) = (vec![-0.3; 6], vec![0.3; 6]);
/// # let limits = Limits { q_min: lo.clone(), q_max: hi.clone(), qd_min: lo.clone(), qd_max: hi.clone(), qdd_min: lo, qdd_max: hi };
/// use mpc::{MotionCueing, State, Washout, WashoutSettings};
/// let mut w = Washout::new(&Hex(limits), WashoutSettings::default()).unwrap();
/// let cmd = w.step(&State::neutral(6).unwrap(), &[[1.0, 0.0, 9.81, 0.0, 0.0, 0.0]]);
/// assert!(cmd.qdd()[0] > 0.0); // surge onset
/// ```
#[derive(Clone, Debug)]
pub struct Washout {
    settings: WashoutSettings,
    envelope: Envelope,
    channels: Vec<Channel>,
    /// Desired position and velocity per DoF.
    desired: Vec<(f64, f64)>,
}

impl Washout {
    /// Maps the chain's DoF to channels and validates the settings.
    pub fn new(chain: &dyn Chain, settings: WashoutSettings) -> Result<Self, Error> {
        settings.validate()?;
        let names = chain.dof_names();
        let envelope = Envelope::new(chain.limits(), names, settings.dt)?;
        for name in ["x_h", "y_h", "z_h", "phi", "theta", "psi"] {
            if !names.contains(&name) {
                return Err(Error::MissingDof { name });
            }
        }
        let dt = settings.dt;
        let channels = names
            .iter()
            .map(|&name| {
                let translation = |axis: usize| Channel::Translation {
                    axis,
                    hp2: Biquad::high_pass2(settings.hp_frequency[axis], settings.hp_damping, dt),
                    hp1: Biquad::high_pass1(settings.hp_break, dt),
                };
                let rotation = |rate: usize, tilt: Option<(usize, f64)>| Channel::Rotation {
                    rate,
                    hp: Biquad::high_pass2(settings.rate_frequency, 1.0, dt),
                    tilt: tilt
                        .map(|(f, sign)| (f, sign, Biquad::low_pass2(settings.tilt_frequency, dt))),
                    tilt_angle: 0.0,
                    rate_angle: 0.0,
                };
                match name {
                    "x_h" => translation(0),
                    "y_h" => translation(1),
                    "z_h" => translation(2),
                    "phi" => rotation(3, Some((1, 1.0))),
                    "theta" => rotation(4, Some((0, -1.0))),
                    "psi" => rotation(5, None),
                    _ => Channel::Neutral,
                }
            })
            .collect();
        Ok(Washout {
            desired: vec![(0.0, 0.0); names.len()],
            settings,
            envelope,
            channels,
        })
    }

    /// The settings.
    pub fn settings(&self) -> &WashoutSettings {
        &self.settings
    }
}

impl MotionCueing for Washout {
    fn dt(&self) -> f64 {
        self.settings.dt
    }

    /// Uses only row 0 of the window.
    fn step(&mut self, state: &State, reference: &[[f64; 6]]) -> Command {
        let n = self.envelope.dof();
        let mut u = [0.0; MAX_DOF];
        if state.dof() != n {
            let reason = FallbackReason::StateDimension {
                expected: n,
                got: state.dof(),
            };
            return Command::new(&u[..n], fallback(reason, FallbackAction::Zero), 0, 0);
        }
        let reason = match reference.first() {
            None => Some(FallbackReason::EmptyReference),
            Some(r) if r.iter().any(|x| !x.is_finite()) => {
                Some(FallbackReason::NonFiniteReference { sample: 0 })
            }
            Some(_) => None,
        };
        if let Some(reason) = reason {
            self.envelope.brake(state, &mut u[..n]);
            return Command::new(&u[..n], fallback(reason, FallbackAction::Brake), 0, 0);
        }
        let r = reference[0];
        let dt = self.settings.dt;
        let w = self.settings.tracking_frequency;
        let limit = self.settings.tilt_rate_limit * dt;
        let channels = self.channels.iter_mut().zip(&mut self.desired);
        for (i, (channel, desired)) in channels.enumerate() {
            let (q_des, v_des) = *desired;
            let (q_next, v_next, feed_forward) = match channel {
                Channel::Translation { axis, hp2, hp1 } => {
                    let gravity = if *axis == 2 { G } else { 0.0 };
                    let a = hp1.apply(hp2.apply(self.settings.scale * (r[*axis] - gravity)));
                    let (q1, v1) = integrator::step(q_des, v_des, a, dt);
                    (q1, v1, a)
                }
                Channel::Rotation {
                    rate,
                    hp,
                    tilt,
                    tilt_angle,
                    rate_angle,
                } => {
                    let rate_hp = hp.apply(r[*rate]);
                    let mut tilt_rate = 0.0;
                    if let Some((force, sign, lp)) = tilt {
                        let (lo, hi) = self.envelope.qp_bounds(i).q;
                        let target = (*sign * (lp.apply(r[*force]) / G).clamp(-1.0, 1.0).asin())
                            .clamp(0.9 * lo, 0.9 * hi);
                        let change = (target - *tilt_angle).clamp(-limit, limit);
                        *tilt_angle += change;
                        tilt_rate = change / dt;
                    }
                    *rate_angle += rate_hp * dt;
                    let v1 = tilt_rate + rate_hp;
                    (*tilt_angle + *rate_angle, v1, (v1 - v_des) / dt)
                }
                Channel::Neutral => (0.0, 0.0, 0.0),
            };
            u[i] =
                feed_forward + 2.0 * w * (v_des - state.qd()[i]) + w * w * (q_des - state.q()[i]);
            *desired = (q_next, v_next);
        }
        self.envelope.clamp(&mut u[..n]);
        if self.envelope.is_admissible(state, &u[..n]) {
            Command::new(&u[..n], Status::Solved, 0, 0)
        } else {
            self.envelope.brake(state, &mut u[..n]);
            Command::new(
                &u[..n],
                fallback(FallbackReason::UnsafeCommand, FallbackAction::Brake),
                0,
                0,
            )
        }
    }
}

fn fallback(reason: FallbackReason, action: FallbackAction) -> Status {
    Status::Fallback { reason, action }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The bilinear high-pass removes a constant (zero DC gain) and the
    /// low-pass passes it (unit DC gain), after the transients decay.
    #[test]
    fn filter_dc_gains() {
        let dt = 0.05;
        let (mut hp2, mut hp1, mut lp) = (
            Biquad::high_pass2(2.5, 1.0, dt),
            Biquad::high_pass1(0.5, dt),
            Biquad::low_pass2(2.0, dt),
        );
        let (mut a, mut b, mut c) = (0.0, 0.0, 0.0);
        for _ in 0..2000 {
            a = hp2.apply(1.0);
            b = hp1.apply(1.0);
            c = lp.apply(1.0);
        }
        // 100 s is > 40 time constants of the slowest pole (2 s): residue < 1e-12.
        assert!(
            a.abs() < 1e-12 && b.abs() < 1e-12 && (c - 1.0).abs() < 1e-12,
            "{a} {b} {c}"
        );
    }
}
