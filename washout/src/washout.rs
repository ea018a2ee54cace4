//! The algorithm: [`Washout`], each step from the reference to the
//! desired accelerations and the checked command (see the crate docs).

use cuegen_runtime::{Layout, Legs};
use mpc::{
    integrate, Chain, Command, Envelope, Error, FallbackAction, FallbackReason, MotionCueing,
    State, Status, MAX_DOF,
};
use nalgebra::Vector3;

use crate::filters::Biquad;
use crate::legs::HexapodLegs;
use crate::roles::{roles, Role};
use cuegen_runtime::euler_rates;

use crate::rotation::{attitude, body_rates, cross};
use crate::settings::WashoutSettings;
use crate::tilt::Tilt;

/// Fraction of a tilt DoF's range that tilt coordination may use.
const TILT_RANGE: f64 = 0.9;

/// The filter states (all per axis, see the crate docs).
#[derive(Clone, Copy, Debug)]
struct Filters {
    tilt: [Tilt; 2],
    rate_hp: [Biquad; 2],
    yaw_hp: Biquad,
    yaw_split: Biquad,
    hp2: [Biquad; 3],
    hp1: [Biquad; 3],
    rail_hp2: [Biquad; 2],
    rail_hp1: [Biquad; 2],
    rail_split: [Biquad; 2],
    hex_split: [Biquad; 2],
    /// Body rates commanded in the previous step, for `ω̇`.
    omega: [f64; 3],
}

impl Filters {
    fn new(s: &WashoutSettings) -> Self {
        let dt = s.dt;
        Filters {
            tilt: [Tilt::default(); 2],
            rate_hp: [Biquad::high_pass2(s.rate_frequency, 1.0, dt); 2],
            yaw_hp: Biquad::high_pass2(s.yaw_frequency, 1.0, dt),
            yaw_split: Biquad::complementary_low_pass(s.yaw_crossover, dt),
            hp2: std::array::from_fn(|i| Biquad::high_pass2(s.hp_frequency[i], s.hp_damping, dt)),
            hp1: [Biquad::high_pass1(s.hp_break, dt); 3],
            rail_hp2: std::array::from_fn(|i| {
                Biquad::high_pass2(s.rail_frequency[i], s.hp_damping, dt)
            }),
            rail_hp1: [Biquad::high_pass1(s.rail_break, dt); 2],
            rail_split: [Biquad::complementary_low_pass(s.rail_crossover, dt); 2],
            hex_split: [Biquad::complementary_low_pass(s.rail_crossover, dt); 2],
            omega: [0.0; 3],
        }
    }
}

/// Classical washout with tilt coordination (see the crate docs) for the
/// xy-drive, yaw-drive and hexapod of a chain's [`Layout`].
///
/// # Example
///
/// ```
/// use kinematics_gen::{Preset, Variant};
/// use mpc::{MotionCueing, State};
/// use washout::{Washout, WashoutSettings};
/// use studies::simulate;
/// let layout = Preset::SapphireSpace.chain().layout().unwrap();
/// let plant = presets::chain(Preset::SapphireSpace.name(), Variant::Exact.name()).expect("a generated preset");
/// let mut w = Washout::new(plant, &layout, WashoutSettings::default()).unwrap();
/// let cmd = w.step(&State::neutral(9).unwrap(), &[[1.0, 0.0, 9.81, 0.0, 0.0, 0.0]]);
/// assert!(cmd.qdd()[0] > 0.0 && cmd.qdd()[3] > 0.0); // rails and hexapod surge
/// let run = simulate(plant, &mut w, &[[0.0, 0.0, 9.81, 0.0, 0.0, 0.0]; 20], &State::neutral(9).unwrap());
/// assert_eq!(run.metrics().fallbacks, 0);
/// ```
#[derive(Clone, Debug)]
pub struct Washout {
    settings: WashoutSettings,
    envelope: Envelope,
    layout: Layout,
    roles: Vec<Role>,
    /// Body-frame CRP offset `r`, m.
    r: [f64; 3],
    gravity: f64,
    filters: Filters,
    /// Desired position and velocity per DoF.
    desired: Vec<(f64, f64)>,
    /// With a hexapod geometry, its legs in closed form: part of the
    /// safety check.
    legs: Option<HexapodLegs>,
    /// Commands the safety check refused.
    fallbacks: usize,
}

impl Washout {
    /// The washout of `chain` with the DoF roles, CRP offset and gravity
    /// of `layout` (limits from the chain; with the layout's hexapod
    /// joints and the chain's legs, the legs in its safety check); fails
    /// for settings that do not validate and layouts it cannot drive (see
    /// the crate docs).
    pub fn new(
        chain: &dyn Chain,
        layout: &Layout,
        settings: WashoutSettings,
    ) -> Result<Self, Error> {
        let settings = settings.to_builder().build()?;
        let roles = roles(layout, chain.dof())?;
        let legs = match (layout.hexapod_joints, layout.hexapod, chain.legs()) {
            (Some(joints), Some(hexapod), Some(chain_legs)) => Some(
                HexapodLegs::new(&joints, hexapod, chain_legs).ok_or(Error::UnsupportedChain {
                    reason: "its legs depend on DoFs other than the layout's hexapod",
                })?,
            ),
            _ => None,
        };
        let envelope = Envelope::new(chain.limits(), chain.dof_names(), settings.dt)?
            .with_legs(legs.as_ref().map(|l| l as &dyn Legs));
        Ok(Washout {
            filters: Filters::new(&settings),
            desired: vec![(0.0, 0.0); chain.dof()],
            settings,
            envelope,
            layout: *layout,
            roles,
            r: layout.crp_offset,
            gravity: layout.gravity,
            legs,
            fallbacks: 0,
        })
    }

    /// Steps whose command the safety check refused and replaced by
    /// braking (or that had no usable state or reference), since
    /// construction.
    pub fn fallbacks(&self) -> usize {
        self.fallbacks
    }

    /// The settings.
    pub fn settings(&self) -> &WashoutSettings {
        &self.settings
    }

    /// The desired accelerations of every DoF for reference sample `r`
    /// from `state` (see the crate docs).
    fn desired_accelerations(&mut self, state: &State, r: &[f64; 6], a: &mut [f64]) {
        let s = &self.settings;
        let (f, lay, g, dt) = (&mut self.filters, self.layout, self.gravity, s.dt);
        let q = state.q();
        let at = |i: Option<usize>| i.map_or(0.0, |i| q[i]);
        let psi_d = at(lay.yaw_drive);
        let (s_d, c_d) = psi_d.sin_cos();
        let hex = lay.hexapod;
        let [phi, theta, psi] = [3, 4, 5].map(|j| at(hex.map(|h| h[j])));
        // 1. Tilt coordination, in the platform frame.
        let f_t = [0, 1].map(|c| s.tilt_gain * r[c]);
        let f_p = if lay.yaw_drive_above_hexapod {
            [c_d * f_t[0] - s_d * f_t[1], s_d * f_t[0] + c_d * f_t[1]]
        } else {
            f_t
        };
        let mut tilt_rate = [0.0; 2];
        if let Some(h) = hex {
            let targets = [
                (f_p[1] / g).clamp(-1.0, 1.0).asin(),
                -(f_p[0] / g).clamp(-1.0, 1.0).asin(),
            ];
            for c in 0..2 {
                let (lo, hi) = self.envelope.qp_bounds(h[3 + c]).q;
                let target = targets[c].clamp(TILT_RANGE * lo, TILT_RANGE * hi);
                tilt_rate[c] = f.tilt[c].step(
                    target,
                    s.tilt_frequency,
                    s.tilt_rate_limit,
                    s.tilt_acceleration_limit,
                    dt,
                );
            }
        }
        // 2. Rotational channel.
        let w_hp = [0, 1].map(|c| f.rate_hp[c].apply(s.rotation_gain * r[3 + c]));
        let yaw = f.yaw_hp.apply(s.rotation_gain * r[5]);
        let yaw_drive = match (lay.yaw_drive, hex) {
            (Some(_), Some(_)) => f.yaw_split.apply(yaw),
            (Some(_), None) => yaw,
            _ => 0.0,
        };
        // The hexapod's platform rates: the body rates less the yaw-drive's
        // share. Above the hexapod the drive turns the cabin on the platform,
        // `ω = Rz(ψ_d)ᵀ ω_hex + ψ̇_d e_z`; below it the drive's axis is the
        // platform's `e_z` in the inertial frame, whose Euler rate is `ψ̇_d`.
        let mut euler = if hex.is_none() {
            [0.0; 3]
        } else if lay.yaw_drive_above_hexapod {
            let p = [c_d * w_hp[0] - s_d * w_hp[1], s_d * w_hp[0] + c_d * w_hp[1]];
            euler_rates(phi, theta, [p[0], p[1], yaw - yaw_drive])
        } else {
            let mut e = euler_rates(phi, theta, [w_hp[0], w_hp[1], yaw]);
            e[2] -= yaw_drive;
            e
        };
        // Plus the tilt rates (Euler rates of the platform frame's roll and pitch).
        euler[0] += tilt_rate[0];
        euler[1] += tilt_rate[1];
        // The body rates this commands (what the lever arm sees).
        let omega = body_rates(
            phi,
            theta,
            euler,
            psi_d,
            yaw_drive,
            lay.yaw_drive_above_hexapod,
        );
        let omega_dot: [f64; 3] = std::array::from_fn(|c| (omega[c] - f.omega[c]) / dt);
        f.omega = omega;
        // 3. Lever arm of the cabin's rotation at the head.
        let wxr = cross(&omega, &self.r);
        let lever: [f64; 3] =
            std::array::from_fn(|c| cross(&omega_dot, &self.r)[c] + cross(&omega, &wxr)[c]);
        // 4. Translational channel, inertial frame.
        let k = s.translational_gain;
        let f_in = [
            k[0] * r[0] - lever[0],
            k[1] * r[1] - lever[1],
            g + k[2] * (r[2] - g) - lever[2],
        ];
        let r_ib = attitude(psi_d, phi, theta, psi, lay);
        let turn = |v: [f64; 3]| -> [f64; 3] { (r_ib * Vector3::from(v)).into() };
        let mut demand = turn(f_in);
        demand[2] -= g;
        let a_hp: [f64; 3] = std::array::from_fn(|i| f.hp1[i].apply(f.hp2[i].apply(demand[i])));
        let (rail, hex_xy) = match lay.rails {
            Some(_) => {
                // The rails' own channel: the demand with the rails' gain
                // and without the tilt's share of gravity (which their
                // slower high-pass would pass, cancelling the tilt's cue),
                // through the rails' high-pass.
                let kr = s.rail_gain;
                let rail_demand = turn([
                    kr[0] * r[0] - lever[0],
                    kr[1] * r[1] - lever[1],
                    f_in[2] - g,
                ]);
                let a_rail =
                    [0, 1].map(|c| f.rail_hp1[c].apply(f.rail_hp2[c].apply(rail_demand[c])));
                if hex.is_some() {
                    // The rails below the crossover, the hexapod its own
                    // channel above it.
                    let low = [0, 1].map(|c| f.rail_split[c].apply(a_rail[c]));
                    let hex_low = [0, 1].map(|c| f.hex_split[c].apply(a_hp[c]));
                    (low, [a_hp[0] - hex_low[0], a_hp[1] - hex_low[1]])
                } else {
                    (a_rail, [0.0; 2])
                }
            }
            None => ([0.0; 2], [a_hp[0], a_hp[1]]),
        };
        // 5. Desired accelerations per DoF.
        let rate_to_accel =
            |i: usize, rate: f64, desired: &[(f64, f64)]| (rate - desired[i].1) / dt;
        let yaw_accel = lay
            .yaw_drive
            .map_or(0.0, |i| rate_to_accel(i, yaw_drive, &self.desired));
        let (yaw_rate, yaw_on_base) = match lay.yaw_drive {
            Some(i) if !lay.yaw_drive_above_hexapod => (state.qd()[i], true),
            _ => (0.0, false),
        };
        for (i, role) in self.roles.iter().enumerate() {
            a[i] = match *role {
                Role::Rail(c) => {
                    let v = if lay.rails_on_yaw_drive {
                        [
                            c_d * rail[0] + s_d * rail[1],
                            -s_d * rail[0] + c_d * rail[1],
                        ]
                    } else {
                        rail
                    };
                    v[c]
                }
                Role::YawDrive => yaw_accel,
                Role::Translation(2) => a_hp[2],
                Role::Translation(c) => {
                    if yaw_on_base {
                        let h = hex.expect("a hexapod translation has a hexapod");
                        let (p, v) = ([q[h[0]], q[h[1]]], [state.qd()[h[0]], state.qd()[h[1]]]);
                        let turned = [
                            c_d * hex_xy[0] + s_d * hex_xy[1],
                            -s_d * hex_xy[0] + c_d * hex_xy[1],
                        ];
                        // Tangential, Coriolis and centripetal terms of the
                        // turning base: ψ̈ e_z × p + 2ψ̇ e_z × v + ψ̇² e_z × (e_z × p).
                        let ez_p = [-p[1], p[0]];
                        let ez_v = [-v[1], v[0]];
                        turned[c] - yaw_accel * ez_p[c] - 2.0 * yaw_rate * ez_v[c]
                            + yaw_rate * yaw_rate * p[c]
                    } else {
                        hex_xy[c]
                    }
                }
                Role::Rotation(c) => rate_to_accel(i, euler[c], &self.desired),
                Role::Neutral => 0.0,
            };
        }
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
            self.fallbacks += 1;
            return Command::wrong_dof(n, state.dof());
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
            self.fallbacks += 1;
            return Command::new(&u[..n], fallback(reason, FallbackAction::Brake), 0, 0);
        }
        let mut a = [0.0; MAX_DOF];
        self.desired_accelerations(state, &reference[0], &mut a[..n]);
        let (dt, w) = (self.settings.dt, self.settings.tracking_frequency);
        for (i, desired) in self.desired.iter_mut().enumerate() {
            let (q_des, v_des) = *desired;
            u[i] = a[i] + 2.0 * w * (v_des - state.qd()[i]) + w * w * (q_des - state.q()[i]);
            *desired = if self.roles[i] == Role::Neutral {
                (0.0, 0.0)
            } else {
                integrate(q_des, v_des, a[i], dt)
            };
        }
        self.envelope.clamp(&mut u[..n]);
        let legs = self.legs.as_ref().map(|l| l as &dyn Legs);
        if self.envelope.is_safe(legs, state, &u[..n]) {
            Command::new(&u[..n], Status::Solved, 0, 0)
        } else {
            self.envelope.brake(state, &mut u[..n]);
            self.fallbacks += 1;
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
    use kinematics_gen::{ChainDef, RuntimeChain, Variant};
    use std::path::Path;

    /// The washout of chain definition `def` on its tape chain.
    fn washout_of(def: &ChainDef, settings: WashoutSettings) -> Washout {
        let chain = RuntimeChain::new(def, Variant::Exact).unwrap();
        Washout::new(&chain, &def.layout().unwrap(), settings).unwrap()
    }

    /// The Sapphire Space without its xy-drive: the same chain with the
    /// hexapod's translations only.
    fn sapphire_without_rails() -> (ChainDef, ChainDef) {
        let text = include_str!("../../kinematics-gen/configs/sapphire-space.toml");
        let file = Path::new("sapphire-space.toml");
        let with = kinematics_gen::parse_config(text, file).unwrap();
        let without: String = text
            .replace("[[stages]]\nkind = \"xy-drive\"\n\n", "")
            .replace("\"x_d\", \"y_d\", ", "")
            .lines()
            .filter(|l| !l.starts_with("x_d =") && !l.starts_with("y_d ="))
            .map(|l| format!("{l}\n"))
            .collect();
        (with, kinematics_gen::parse_config(&without, file).unwrap())
    }

    /// A lateral and longitudinal step at neutral: with the rails' channel
    /// equal to the hexapod's, rails plus hexapod are the hexapod's channel
    /// of the chain without rails at every sample (and every other DoF is
    /// the same); with the slower default rails' channel the rails carry
    /// the displacement and the hexapod only the onset.
    #[test]
    fn rails_split_the_translational_channel_by_frequency() {
        let (with, without) = sapphire_without_rails();
        let dt = 0.05;
        let matched = WashoutSettings::builder()
            .dt(dt)
            .rail_gain([0.6, 0.6])
            .rail_frequency([2.5, 2.5])
            .rail_break(0.5)
            .build()
            .unwrap();
        let (s9, s7) = (State::neutral(9).unwrap(), State::neutral(7).unwrap());
        let step = |k: usize| {
            let on = if k >= 10 { 1.0 } else { 0.0 };
            [-1.5 * on, 2.0 * on, 9.81, 0.0, 0.0, 0.0]
        };
        let mut split = washout_of(&with, matched.clone());
        let mut alone = washout_of(&without, matched);
        let (mut a9, mut a7) = ([0.0; 9], [0.0; 7]);
        for k in 0..400 {
            split.desired_accelerations(&s9, &step(k), &mut a9);
            alone.desired_accelerations(&s7, &step(k), &mut a7);
            // x_d, y_d, psi_d, x_h, y_h, … against psi_d, x_h, y_h, ….
            for c in 0..2 {
                let sum = a9[c] + a9[3 + c];
                assert!(
                    (sum - a7[1 + c]).abs() < 1e-12,
                    "{k} {c}: {sum} {}",
                    a7[1 + c]
                );
            }
            for j in [0, 3, 4, 5, 6] {
                assert_eq!(a9[2 + j], a7[j], "{k} {j}");
            }
        }
        // The defaults: rails at 1 rad/s and 0.2 rad/s, the hexapod at 2.5
        // and 0.5, crossover 1 rad/s. Displacements by double integration.
        let mut w = washout_of(&with, WashoutSettings::builder().dt(dt).build().unwrap());
        let (mut p, mut v) = ([0.0; 9], [0.0; 9]);
        let (mut peak, mut late) = ([0.0f64; 9], [0.0f64; 9]);
        for k in 0..600 {
            w.desired_accelerations(&s9, &step(k), &mut a9);
            for i in 0..9 {
                (p[i], v[i]) = integrate(p[i], v[i], a9[i], dt);
                peak[i] = peak[i].max(p[i].abs());
                if k >= 10 + 60 {
                    // 3 s after the step.
                    late[i] = late[i].max(p[i].abs());
                }
            }
        }
        for c in 0..2 {
            let (rail, hexapod) = (peak[c], peak[3 + c]);
            assert!(
                rail > 5.0 * hexapod,
                "{c}: rails {rail} m, hexapod {hexapod} m"
            );
            assert!(late[3 + c] < 0.05 * rail, "{c}: {late:?}");
            // Both washed out: back near neutral after 30 s.
            assert!(
                p[c].abs() < 0.05 * rail && p[3 + c].abs() < 0.05 * rail,
                "{p:?}"
            );
        }
    }
}
