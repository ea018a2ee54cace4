//! Classical washout filter with tilt coordination (the structure of Reid
//! and Nahon): the baseline that motion-cueing studies compare against,
//! for any chain whose [`Layout`] has an xy-drive, a yaw-drive or a
//! hexapod. [`Washout`] implements [`mpc::MotionCueing`], a peer of the
//! MPC; its parameters are [`WashoutSettings`] (and a configuration's
//! `[washout]` table); its tuner is the studies' (`studies::tune_washout`).
//!
//! Modules, one job each: `settings` (parameters, builder, `[washout]`
//! table), `filters` (second-order sections), `tilt` (the tilt's limited
//! low-pass), `roles` (each DoF's role from the layout), `rotation`
//! (attitude, body and Euler rates), `legs` (the hexapod's legs in closed
//! form for the safety check), `washout` (the algorithm below).
//!
//! # DoF roles
//!
//! Roles come from the chain's [`Layout`], not from DoF names: the rails
//! of an xy-drive, a yaw-drive, the hexapod's translations, roll, pitch
//! and yaw (`kinematics_gen::ChainDef::layout` reads them from a definition's
//! stages; a chain built in code states them). Every other DoF is held at
//! neutral (a chain with none of those roles is rejected). An xy-drive
//! sits below the hexapod. The yaw-drive may sit below the hexapod (Ruby
//! Space: the hexapod translates in the turning frame) or above it
//! (Sapphire Space: the cabin turns on the platform).
//!
//! # Each step
//!
//! The reference is `[f, ω]` at the driver's head (CRP), body frame.
//!
//! 1. *Tilt coordination* (hexapod roll and pitch). The horizontal
//!    specific force times `tilt_gain`, turned into the platform frame
//!    (by the yaw-drive's angle when it sits above the hexapod), gives the
//!    target `φ = asin(f_y/g)`, `θ = −asin(f_x/g)`, capped at 90 % of the
//!    range. The tilt is that target through a second-order low-pass
//!    (`tilt_frequency`, damping 1) whose two states *are* the tilt angle
//!    and its rate, limited inside the filter: a rate of at most
//!    `tilt_rate_limit` (the perception threshold), a rate change of at
//!    most `tilt_acceleration_limit` (so the tilt never jerks the head: a
//!    rate step would put `ω̇ × r` spikes into the specific force there),
//!    and toward the target no faster than it can stop there within that
//!    change. Because the limits act on the filter's own states, nothing
//!    runs ahead of the tilt: when the vehicle stops, the tilt turns back
//!    at once (within the rate-change limit) and returns at or below the
//!    rate limit. A low-pass in front of a separate rate limiter (the
//!    textbook drawing, and this module before) winds up: its output runs
//!    far beyond what the limited tilt can follow during a hard braking,
//!    and the tilt keeps rising at the rate limit for seconds after the
//!    stop, while the vehicle is at rest (Ruby Space braking: 9.7° to
//!    15.2° from 5 to 7 s, f_x −2.7 m/s² at rest).
//! 2. *Rotational channel.* The body rates times `rotation_gain`, high-passed
//!    (second order, damping 1): roll and pitch at `rate_frequency`, yaw at
//!    `yaw_frequency`. With a yaw-drive and a hexapod, the yaw is split
//!    complementarily: the yaw-drive takes the part below `yaw_crossover`
//!    (second-order low-pass, damping 1), the hexapod's yaw the rest. The
//!    hexapod's Euler rates are `W(φ, θ)⁻¹` of its platform rates (the
//!    body rates less the yaw-drive's share, in the platform frame), plus
//!    the tilt rates of step 1: the tilt is the sustained part of the
//!    hexapod's roll and pitch.
//! 3. *CRP offset.* The head sits at `r` from the MRP, so the cabin's own
//!    rotation adds `Δ = ω̇ × r + ω × (ω × r)` to the specific force there
//!    (eq. 16). The washout computes `Δ` from the body rates it commands
//!    in this step, those of the hexapod's Euler rates (tilt included) and
//!    the yaw-drive's rate through the chain's rotation (`ω̇` by their
//!    difference over the step), and subtracts it
//!    from the translational demand, so the translations cancel the lever
//!    arm's specific force above the washout frequencies (its low-frequency
//!    part is washed out with the rest; positions stay bounded). Rotations
//!    are taken about the MRP, exact for the hexapod and a yaw-drive above
//!    it; for a yaw-drive below, its axis is off the MRP by the hexapod's
//!    horizontal displacement (at most 0.28 m on the Ruby Space), which
//!    `Δ` ignores.
//! 4. *Translational channel.* `f_in = g e_z + k ⊙ (f − g e_z) − Δ`
//!    (`k` = `translational_gain`) is turned into the inertial frame with
//!    the simulator's current attitude, gravity removed,
//!    `a = R_IB f_in − g e_z`, and high-passed per inertial axis: second
//!    order (`hp_frequency`, `hp_damping`) and first order (`hp_break`),
//!    third-order washout, so a sustained acceleration returns every
//!    position to neutral. Heave is the hexapod's. An xy-drive has a
//!    channel of the same form for its axes, the rails' washout,
//!    `R_IB (f_in − g e_z)` with `rail_gain` on `f_x, f_y` (the commanded
//!    acceleration without the tilt's share of gravity: the rails' slower
//!    high-pass would pass that share and cancel the tilt's cue),
//!    high-passed by `rail_frequency` (damping `hp_damping`) and
//!    `rail_break`, slower than the hexapod's where the rails' stroke is
//!    longer. With an xy-drive and a hexapod the horizontal axes are
//!    split by frequency at `rail_crossover` (complementary second-order
//!    pair, damping 1): the rails take their channel below it, the
//!    hexapod its own channel above it. With the rails' parameters equal
//!    to the hexapod's the two sum to the hexapod's channel exactly at a
//!    level attitude; with a slower rails' channel the rails carry the low
//!    and mid frequencies that the hexapod's stroke cannot, the tilt the
//!    sustained part. Each part is mapped to its stage's axes
//!    (turned by the yaw-drive's angle when the stage rides on it; for the
//!    hexapod on a turning yaw-drive, minus the rotating frame's
//!    tangential, Coriolis and centripetal terms).
//! 5. Every DoF integrates its desired acceleration (exactly) into a desired
//!    position and velocity and tracks them with feed-forward plus a
//!    critically damped PD (`tracking_frequency`), which only acts after a
//!    clamp; a DoF without a role is held at neutral. The command is
//!    clamped to the acceleration limits and must pass the MPC's exact
//!    safety check (boxes and, with a hexapod geometry, the legs along the
//!    whole braking path; [`mpc::Mpc`]'s rule, with the leg lengths,
//!    rates and accelerations in closed form, equal to the chain's to
//!    round-off), else the braking command
//!    is applied instead, reported as a fallback and counted
//!    ([`Washout::fallbacks`]). So no command of any tuning leaves the
//!    workspace; a tuned parameter set stays inside it by its filtering
//!    alone (`studies::tune_washout`: no fallback).
//!
//! Filters are discretised with the bilinear transform; the step allocates
//! nothing.
#![warn(missing_docs)]

mod filters;
mod legs;
mod roles;
mod rotation;
mod settings;
mod tilt;
mod washout;

pub use cuegen_runtime::{HexapodJoints, Layout};
pub use settings::{WashoutSettings, WashoutSettingsBuilder};
pub use washout::Washout;
