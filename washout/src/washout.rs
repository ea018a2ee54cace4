//! Classical washout filter with tilt coordination (the structure of Reid
//! and Nahon): the baseline that motion-cueing studies compare against,
//! for any chain built from an xy-drive, a yaw-drive and a hexapod.
//!
//! # DoF roles
//!
//! Roles come from the chain's [`Layout`], not from DoF names: the rails
//! of an xy-drive, a yaw-drive, the hexapod's translations, roll, pitch
//! and yaw (`kinematics_gen::Chain::layout` reads them from a definition's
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

use std::path::Path;

use cuegen_runtime::{Layout, Legs};
use kinematics_gen::ConfigError;
use serde::Deserialize;
use toml::Spanned;

use mpc::{
    check_positive, integrate, Chain, Command, Envelope, Error, FallbackAction, FallbackReason,
    MotionCueing, State, Status, MAX_DOF,
};

use crate::legs::HexapodLegs;

/// Fraction of a tilt DoF's range that tilt coordination may use.
const TILT_RANGE: f64 = 0.9;

/// Validated parameters of [`Washout`]; build them with
/// [`WashoutSettings::builder`] (frequencies in rad/s, angles in rad).
///
/// # Example
///
/// ```
/// use washout::WashoutSettings;
/// let s = WashoutSettings::builder().dt(0.01).tilt_gain(0.8).build().unwrap();
/// assert_eq!(s.dt(), 0.01);
/// assert!(WashoutSettings::builder().hp_break(-1.0).build().is_err());
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct WashoutSettings {
    dt: f64,
    translational_gain: [f64; 3],
    hp_frequency: [f64; 3],
    hp_damping: f64,
    hp_break: f64,
    rail_gain: [f64; 2],
    rail_frequency: [f64; 2],
    rail_break: f64,
    rail_crossover: f64,
    tilt_gain: f64,
    tilt_frequency: f64,
    tilt_rate_limit: f64,
    tilt_acceleration_limit: f64,
    rotation_gain: f64,
    rate_frequency: f64,
    yaw_frequency: f64,
    yaw_crossover: f64,
    tracking_frequency: f64,
}

impl Default for WashoutSettings {
    fn default() -> Self {
        WashoutSettingsBuilder::default()
            .build()
            .expect("the default washout settings are valid")
    }
}

impl WashoutSettings {
    /// A builder holding the defaults.
    pub fn builder() -> WashoutSettingsBuilder {
        WashoutSettingsBuilder::default()
    }
    /// A builder holding these settings.
    pub fn to_builder(&self) -> WashoutSettingsBuilder {
        WashoutSettingsBuilder {
            inner: self.clone(),
        }
    }
    /// Step in s.
    pub fn dt(&self) -> f64 {
        self.dt
    }
    /// Gain `k` on the specific force (minus gravity on z) of the
    /// translational channel, per body axis.
    pub fn translational_gain(&self) -> [f64; 3] {
        self.translational_gain
    }
    /// Natural frequency of the second-order translational high-pass per
    /// inertial axis.
    pub fn hp_frequency(&self) -> [f64; 3] {
        self.hp_frequency
    }
    /// Damping of the second-order translational high-pass.
    pub fn hp_damping(&self) -> f64 {
        self.hp_damping
    }
    /// Break frequency of the first-order translational high-pass.
    pub fn hp_break(&self) -> f64 {
        self.hp_break
    }
    /// Gain on the specific force of the rails' translational channel,
    /// per body axis (x, y).
    pub fn rail_gain(&self) -> [f64; 2] {
        self.rail_gain
    }
    /// Natural frequency of the rails' second-order high-pass per inertial
    /// axis (x, y).
    pub fn rail_frequency(&self) -> [f64; 2] {
        self.rail_frequency
    }
    /// Break frequency of the rails' first-order high-pass.
    pub fn rail_break(&self) -> f64 {
        self.rail_break
    }
    /// Crossover of the rails / hexapod split.
    pub fn rail_crossover(&self) -> f64 {
        self.rail_crossover
    }
    /// Gain on the specific force that tilt coordination renders.
    pub fn tilt_gain(&self) -> f64 {
        self.tilt_gain
    }
    /// Natural frequency of the tilt low-pass.
    pub fn tilt_frequency(&self) -> f64 {
        self.tilt_frequency
    }
    /// Tilt-rate limit, rad/s.
    pub fn tilt_rate_limit(&self) -> f64 {
        self.tilt_rate_limit
    }
    /// Limit of the change of the tilt rate, rad/s².
    pub fn tilt_acceleration_limit(&self) -> f64 {
        self.tilt_acceleration_limit
    }
    /// Gain on the body rates.
    pub fn rotation_gain(&self) -> f64 {
        self.rotation_gain
    }
    /// Natural frequency of the roll and pitch rate high-pass.
    pub fn rate_frequency(&self) -> f64 {
        self.rate_frequency
    }
    /// Natural frequency of the yaw-rate high-pass.
    pub fn yaw_frequency(&self) -> f64 {
        self.yaw_frequency
    }
    /// Crossover of the yaw-drive / hexapod yaw split.
    pub fn yaw_crossover(&self) -> f64 {
        self.yaw_crossover
    }
    /// Bandwidth of the tracking PD.
    pub fn tracking_frequency(&self) -> f64 {
        self.tracking_frequency
    }

    /// The settings as a `[washout]` TOML table (without `dt`, which is
    /// the controller's), in the units of [`WashoutSettingsBuilder::from_config`];
    /// reading it back gives the same settings up to rounding of the
    /// degree conversions.
    ///
    /// # Example
    /// ```
    /// use std::path::Path;
    /// use washout::{WashoutSettings, WashoutSettingsBuilder};
    /// let s = WashoutSettings::builder().hp_break(0.3).build().unwrap();
    /// let text = s.to_toml();
    /// assert!(text.starts_with("[washout]\n"));
    /// let back = WashoutSettingsBuilder::from_config(&text, Path::new("t.toml")).unwrap();
    /// assert_eq!(back.build().unwrap().hp_break(), 0.3);
    /// ```
    pub fn to_toml(&self) -> String {
        // Twelve decimals: exact enough to reproduce a run, short enough to
        // read (and `3` °/s stays 3 after the degree conversion).
        let r = |x: f64| format!("{:.12}", x).parse::<f64>().unwrap_or(x);
        let v3 = |v: [f64; 3]| format!("[{}, {}, {}]", r(v[0]), r(v[1]), r(v[2]));
        let v2 = |v: [f64; 2]| format!("[{}, {}]", r(v[0]), r(v[1]));
        format!(
            "[washout]\n\
             translational_gain = {}\n\
             hp_frequency = {}          # rad/s\n\
             hp_damping = {}\n\
             hp_break = {}              # rad/s\n\
             rail_gain = {}\n\
             rail_frequency = {}        # rad/s\n\
             rail_break = {}            # rad/s\n\
             rail_crossover = {}        # rad/s\n\
             tilt_gain = {}\n\
             tilt_frequency = {}        # rad/s\n\
             tilt_rate_limit = {}       # deg/s\n\
             tilt_acceleration_limit = {} # deg/s²\n\
             rotation_gain = {}\n\
             rate_frequency = {}        # rad/s\n\
             yaw_frequency = {}         # rad/s\n\
             yaw_crossover = {}         # rad/s\n\
             tracking_frequency = {}    # rad/s\n",
            v3(self.translational_gain),
            v3(self.hp_frequency),
            r(self.hp_damping),
            r(self.hp_break),
            v2(self.rail_gain),
            v2(self.rail_frequency),
            r(self.rail_break),
            r(self.rail_crossover),
            r(self.tilt_gain),
            r(self.tilt_frequency),
            r(self.tilt_rate_limit.to_degrees()),
            r(self.tilt_acceleration_limit.to_degrees()),
            r(self.rotation_gain),
            r(self.rate_frequency),
            r(self.yaw_frequency),
            r(self.yaw_crossover),
            r(self.tracking_frequency),
        )
    }
}

/// Builder of [`WashoutSettings`]; every field has a documented default and
/// [`WashoutSettingsBuilder::build`] validates them (all finite and `> 0`).
#[derive(Clone, Debug, PartialEq)]
pub struct WashoutSettingsBuilder {
    inner: WashoutSettings,
}

impl Default for WashoutSettingsBuilder {
    fn default() -> Self {
        WashoutSettingsBuilder {
            inner: WashoutSettings {
                dt: 0.05,
                translational_gain: [0.6; 3],
                hp_frequency: [2.5, 2.5, 4.0],
                hp_damping: 1.0,
                hp_break: 0.5,
                rail_gain: [0.6; 2],
                rail_frequency: [1.0; 2],
                rail_break: 0.2,
                rail_crossover: 1.0,
                tilt_gain: 0.6,
                tilt_frequency: 2.0,
                tilt_rate_limit: mpc::perception::ROTATION_RATE,
                tilt_acceleration_limit: 10f64.to_radians(),
                rotation_gain: 1.0,
                rate_frequency: 1.0,
                yaw_frequency: 0.5,
                yaw_crossover: 1.0,
                tracking_frequency: 5.0,
            },
        }
    }
}

/// The part of a configuration file that [`WashoutSettingsBuilder::from_config`]
/// reads; every other key is the chain's (checked by kinematics-gen).
#[derive(Deserialize)]
struct RawFile {
    washout: Option<Spanned<RawWashout>>,
}

/// `[washout]`, in the units of a config (tilt limits in deg/s, deg/s²).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawWashout {
    translational_gain: Option<Spanned<[f64; 3]>>,
    hp_frequency: Option<Spanned<[f64; 3]>>,
    hp_damping: Option<Spanned<f64>>,
    hp_break: Option<Spanned<f64>>,
    rail_gain: Option<Spanned<[f64; 2]>>,
    rail_frequency: Option<Spanned<[f64; 2]>>,
    rail_break: Option<Spanned<f64>>,
    rail_crossover: Option<Spanned<f64>>,
    tilt_gain: Option<Spanned<f64>>,
    tilt_frequency: Option<Spanned<f64>>,
    tilt_rate_limit: Option<Spanned<f64>>,
    tilt_acceleration_limit: Option<Spanned<f64>>,
    rotation_gain: Option<Spanned<f64>>,
    rate_frequency: Option<Spanned<f64>>,
    yaw_frequency: Option<Spanned<f64>>,
    yaw_crossover: Option<Spanned<f64>>,
    tracking_frequency: Option<Spanned<f64>>,
}

impl WashoutSettingsBuilder {
    /// Step in s, in [`mpc::DT_RANGE`]. Default `0.05`.
    pub fn dt(mut self, dt: f64) -> Self {
        self.inner.dt = dt;
        self
    }
    /// Translational gain per body axis. Default `[0.6, 0.6, 0.6]`.
    pub fn translational_gain(mut self, k: [f64; 3]) -> Self {
        self.inner.translational_gain = k;
        self
    }
    /// Second-order translational high-pass frequency per inertial axis,
    /// rad/s. Default `[2.5, 2.5, 4.0]`.
    pub fn hp_frequency(mut self, w: [f64; 3]) -> Self {
        self.inner.hp_frequency = w;
        self
    }
    /// Damping of the translational high-pass. Default `1`.
    pub fn hp_damping(mut self, zeta: f64) -> Self {
        self.inner.hp_damping = zeta;
        self
    }
    /// First-order translational high-pass break, rad/s. Default `0.5`.
    pub fn hp_break(mut self, w: f64) -> Self {
        self.inner.hp_break = w;
        self
    }
    /// Gain of the rails' channel per body axis (x, y), used only with an
    /// xy-drive. Default `[0.6, 0.6]`.
    pub fn rail_gain(mut self, k: [f64; 2]) -> Self {
        self.inner.rail_gain = k;
        self
    }
    /// Second-order high-pass frequency of the rails' channel per inertial
    /// axis (x, y), rad/s. Default `[1, 1]`.
    pub fn rail_frequency(mut self, w: [f64; 2]) -> Self {
        self.inner.rail_frequency = w;
        self
    }
    /// First-order high-pass break of the rails' channel, rad/s. Default
    /// `0.2`.
    pub fn rail_break(mut self, w: f64) -> Self {
        self.inner.rail_break = w;
        self
    }
    /// Rails / hexapod crossover, rad/s (used only with an xy-drive and a
    /// hexapod). Default `1`.
    pub fn rail_crossover(mut self, w: f64) -> Self {
        self.inner.rail_crossover = w;
        self
    }
    /// Tilt-coordination gain. Default `0.6`.
    pub fn tilt_gain(mut self, k: f64) -> Self {
        self.inner.tilt_gain = k;
        self
    }
    /// Tilt low-pass frequency, rad/s. Default `2`.
    pub fn tilt_frequency(mut self, w: f64) -> Self {
        self.inner.tilt_frequency = w;
        self
    }
    /// Tilt-rate limit, rad/s. Default 3 °/s, the tilt-rate perception
    /// threshold (Groen and Bles 2004).
    pub fn tilt_rate_limit(mut self, rad_per_s: f64) -> Self {
        self.inner.tilt_rate_limit = rad_per_s;
        self
    }
    /// Tilt-acceleration limit, rad/s². Default 10 °/s².
    pub fn tilt_acceleration_limit(mut self, rad_per_s2: f64) -> Self {
        self.inner.tilt_acceleration_limit = rad_per_s2;
        self
    }
    /// Rotational gain. Default `1`.
    pub fn rotation_gain(mut self, k: f64) -> Self {
        self.inner.rotation_gain = k;
        self
    }
    /// Roll and pitch rate high-pass frequency, rad/s. Default `1`.
    pub fn rate_frequency(mut self, w: f64) -> Self {
        self.inner.rate_frequency = w;
        self
    }
    /// Yaw-rate high-pass frequency, rad/s. Default `0.5`.
    pub fn yaw_frequency(mut self, w: f64) -> Self {
        self.inner.yaw_frequency = w;
        self
    }
    /// Yaw-drive / hexapod yaw crossover, rad/s (used only with both).
    /// Default `1`.
    pub fn yaw_crossover(mut self, w: f64) -> Self {
        self.inner.yaw_crossover = w;
        self
    }
    /// Tracking PD bandwidth, rad/s. Default `5`.
    pub fn tracking_frequency(mut self, w: f64) -> Self {
        self.inner.tracking_frequency = w;
        self
    }

    /// Validates and returns the settings.
    pub fn build(self) -> Result<WashoutSettings, Error> {
        let s = self.inner;
        mpc::check_dt(s.dt)?;
        for (field, value) in s.named() {
            check_positive(field, value)?;
        }
        Ok(s)
    }

    /// The defaults with the `[washout]` table of the configuration `text`
    /// (read from `file`) applied, validated; the defaults if the file has
    /// no such table. Every key is optional; tilt limits are in °/s and
    /// °/s² as in a config, frequencies in rad/s. An unknown key, a value
    /// of the wrong type or one that [`WashoutSettingsBuilder::build`]
    /// rejects is an error at its file, line, column and field.
    ///
    /// # Example
    /// ```
    /// use std::path::Path;
    /// use washout::WashoutSettingsBuilder;
    /// let text = "name = \"x\"\n[washout]\nhp_break = 0.3\ntilt_rate_limit = 2.0\n";
    /// let s = WashoutSettingsBuilder::from_config(text, Path::new("x.toml")).unwrap();
    /// assert!((s.build().unwrap().tilt_rate_limit() - 2f64.to_radians()).abs() < 1e-15);
    /// let err = WashoutSettingsBuilder::from_config("[washout]\n\nhp_break = -1\n", Path::new("x.toml"))
    ///     .unwrap_err();
    /// assert_eq!((err.line, err.field.as_str()), (3, "washout.hp_break"));
    /// ```
    pub fn from_config(text: &str, file: &Path) -> Result<Self, ConfigError> {
        let raw: RawFile =
            toml::from_str(text).map_err(|e| ConfigError::from_toml(file, text, &e))?;
        let Some(table) = raw.washout else {
            return Ok(Self::default());
        };
        let w = table.get_ref();
        let mut b = Self::default();
        let mut spans: Vec<(&'static str, std::ops::Range<usize>)> = Vec::new();
        macro_rules! take {
            ($key:ident, $convert:expr) => {
                if let Some(v) = &w.$key {
                    b.inner.$key = $convert(*v.get_ref());
                    spans.push((stringify!($key), v.span()));
                }
            };
        }
        let same = |v| v;
        let same3 = |v: [f64; 3]| v;
        let same2 = |v: [f64; 2]| v;
        take!(translational_gain, same3);
        take!(hp_frequency, same3);
        take!(hp_damping, same);
        take!(hp_break, same);
        take!(rail_gain, same2);
        take!(rail_frequency, same2);
        take!(rail_break, same);
        take!(rail_crossover, same);
        take!(tilt_gain, same);
        take!(tilt_frequency, same);
        take!(tilt_rate_limit, f64::to_radians);
        take!(tilt_acceleration_limit, f64::to_radians);
        take!(rotation_gain, same);
        take!(rate_frequency, same);
        take!(yaw_frequency, same);
        take!(yaw_crossover, same);
        take!(tracking_frequency, same);
        if let Err(Error::InvalidSetting { field, reason, .. }) = b.clone().build() {
            // `translational_gain[1]` is at the key `translational_gain`.
            let key = field.split('[').next().unwrap_or(field);
            let span = spans
                .iter()
                .find(|(k, _)| *k == key)
                .map_or_else(|| table.span(), |(_, s)| s.clone());
            return Err(ConfigError::at(
                file,
                text,
                span.start,
                &format!("washout.{key}"),
                reason,
            ));
        }
        Ok(b)
    }
}

impl WashoutSettings {
    /// Every parameter but `dt`, by name (vectors by component).
    fn named(&self) -> [(&'static str, f64); 23] {
        let [k0, k1, k2] = self.translational_gain;
        let [w0, w1, w2] = self.hp_frequency;
        let ([r0, r1], [v0, v1]) = (self.rail_gain, self.rail_frequency);
        [
            ("translational_gain[0]", k0),
            ("translational_gain[1]", k1),
            ("translational_gain[2]", k2),
            ("hp_frequency[0]", w0),
            ("hp_frequency[1]", w1),
            ("hp_frequency[2]", w2),
            ("hp_damping", self.hp_damping),
            ("hp_break", self.hp_break),
            ("rail_gain[0]", r0),
            ("rail_gain[1]", r1),
            ("rail_frequency[0]", v0),
            ("rail_frequency[1]", v1),
            ("rail_break", self.rail_break),
            ("rail_crossover", self.rail_crossover),
            ("tilt_gain", self.tilt_gain),
            ("tilt_frequency", self.tilt_frequency),
            ("tilt_rate_limit", self.tilt_rate_limit),
            ("tilt_acceleration_limit", self.tilt_acceleration_limit),
            ("rotation_gain", self.rotation_gain),
            ("rate_frequency", self.rate_frequency),
            ("yaw_frequency", self.yaw_frequency),
            ("yaw_crossover", self.yaw_crossover),
            ("tracking_frequency", self.tracking_frequency),
        ]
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
    /// `s² / (s² + 2ζw s + w²)`.
    fn high_pass2(w: f64, zeta: f64, dt: f64) -> Self {
        Biquad::analog([1.0, 0.0, 0.0], [1.0, 2.0 * zeta * w, w * w], dt)
    }
    /// `s / (s + w)`.
    fn high_pass1(w: f64, dt: f64) -> Self {
        Biquad::analog([0.0, 1.0, 0.0], [0.0, 1.0, w], dt)
    }
    /// `w² / (s² + 2w s + w²)` (the tilt's low-pass is [`Tilt`]'s own).
    #[cfg(test)]
    fn low_pass2(w: f64, dt: f64) -> Self {
        Biquad::analog([0.0, 0.0, w * w], [1.0, 2.0 * w, w * w], dt)
    }
    /// `(2w s + w²) / (s² + 2w s + w²)`: `1 −` the high-pass of the same
    /// `w`, the low side of a complementary split.
    fn complementary_low_pass(w: f64, dt: f64) -> Self {
        Biquad::analog([0.0, 2.0 * w, w * w], [1.0, 2.0 * w, w * w], dt)
    }
    fn apply(&mut self, x: f64) -> f64 {
        let y = self.b[0] * x + self.z[0];
        self.z[0] = self.b[1] * x - self.a[0] * y + self.z[1];
        self.z[1] = self.b[2] * x - self.a[1] * y;
        y
    }
}

/// The role of a DoF in the washout.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Role {
    /// Rails along the xy-drive's axis 0 (x) or 1 (y).
    Rail(usize),
    /// The yaw-drive.
    YawDrive,
    /// Hexapod translation along its base axis 0, 1, 2.
    Translation(usize),
    /// Hexapod roll (0), pitch (1) or yaw (2).
    Rotation(usize),
    /// Held at neutral.
    Neutral,
}

/// The role of every one of `dof` DoFs in `layout`; an error if the
/// layout gives none or names a DoF the chain does not have, or one twice.
fn roles(layout: &Layout, dof: usize) -> Result<Vec<Role>, Error> {
    let unsupported = |reason: &'static str| Error::UnsupportedChain { reason };
    if (layout.rails, layout.yaw_drive, layout.hexapod) == (None, None, None) {
        return Err(unsupported(
            "it drives an xy-drive, a yaw-drive or a hexapod, and the chain has none",
        ));
    }
    let mut roles = vec![Role::Neutral; dof];
    let rails = layout
        .rails
        .into_iter()
        .flatten()
        .zip([0, 1].map(Role::Rail));
    let yaw = layout.yaw_drive.into_iter().map(|i| (i, Role::YawDrive));
    let hexapod = layout.hexapod.into_iter().flatten().zip([
        Role::Translation(0),
        Role::Translation(1),
        Role::Translation(2),
        Role::Rotation(0),
        Role::Rotation(1),
        Role::Rotation(2),
    ]);
    for (i, role) in rails.chain(yaw).chain(hexapod) {
        match roles.get_mut(i) {
            Some(r) if *r == Role::Neutral => *r = role,
            _ => {
                return Err(unsupported(
                    "its layout names a DoF the chain does not have, or one DoF twice",
                ))
            }
        }
    }
    Ok(roles)
}

/// Tilt coordination of one axis: a critically damped second-order
/// low-pass of the target angle whose states are the tilt angle and rate
/// themselves, with the rate and rate-change limits applied to those
/// states (so the filter cannot wind up beyond the limited tilt; see the
/// module docs).
#[derive(Clone, Copy, Debug, Default)]
struct Tilt {
    angle: f64,
    rate: f64,
}

impl Tilt {
    /// Moves toward `target` through the low-pass of natural frequency `w`
    /// (rad/s); returns the tilt rate for this step (the angle advances by
    /// it times `dt`).
    fn step(&mut self, target: f64, w: f64, rate_limit: f64, accel_limit: f64, dt: f64) -> f64 {
        let error = target - self.angle;
        // The low-pass's own rate at the end of the step: backward Euler of
        // θ̈ = w² (target − θ) − 2w θ̇ with θ⁺ = θ + dt θ̇⁺, stable and
        // without overshoot at every `w dt` (double real pole 1/(1 + w dt)).
        let free = (self.rate + dt * w * w * error) / (1.0 + w * dt) / (1.0 + w * dt);
        // Toward the target no faster than a pull of gain `accel / rate`
        // (at most 1/dt): along `θ̇ = gain · error` the tilt slows down
        // within the rate-change limit, so it stops at the target instead
        // of overshooting it.
        let pull = (accel_limit / rate_limit).min(1.0 / dt) * error.abs();
        let toward = if free * error > 0.0 {
            free.clamp(-pull, pull)
        } else {
            free
        };
        let wanted = toward.clamp(-rate_limit, rate_limit);
        self.rate += (wanted - self.rate).clamp(-accel_limit * dt, accel_limit * dt);
        self.angle += self.rate * dt;
        self.rate
    }
}

/// The filter states (all per axis, see the module docs).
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

/// Classical washout with tilt coordination (see the module docs) for the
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
    /// the module docs).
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
    /// from `state` (see the module docs).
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
        let turn = |v: [f64; 3]| -> [f64; 3] {
            std::array::from_fn(|i| (0..3).map(|j| r_ib[i][j] * v[j]).sum::<f64>())
        };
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

/// `R_IB` of the rails, yaw-drive and hexapod (a held DoF is at neutral).
fn attitude(psi_d: f64, phi: f64, theta: f64, psi: f64, lay: Layout) -> [[f64; 3]; 3] {
    let rz = |a: f64| {
        let (s, c) = a.sin_cos();
        [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]
    };
    let (sf, cf) = phi.sin_cos();
    let (st, ct) = theta.sin_cos();
    let ry = [[ct, 0.0, st], [0.0, 1.0, 0.0], [-st, 0.0, ct]];
    let rx = [[1.0, 0.0, 0.0], [0.0, cf, -sf], [0.0, sf, cf]];
    let hexapod = mul(&mul(&rz(psi), &ry), &rx);
    if lay.yaw_drive_above_hexapod {
        mul(&hexapod, &rz(psi_d))
    } else {
        mul(&rz(psi_d), &hexapod)
    }
}

fn mul(a: &[[f64; 3]; 3], b: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    std::array::from_fn(|i| std::array::from_fn(|j| (0..3).map(|k| a[i][k] * b[k][j]).sum()))
}

fn cross(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Body rates of the cabin for the hexapod's Euler rates `euler` at roll
/// `phi`, pitch `theta` and the yaw-drive's angle `psi_d` and rate
/// `yaw_drive`, from `S(ω) = R_IBᵀ Ṙ_IB` of the two layouts: below the
/// hexapod, `ω = W(φ, θ) [φ̇, θ̇, ψ̇ + ψ̇_d]`; above it,
/// `ω = Rz(ψ_d)ᵀ W(φ, θ) [φ̇, θ̇, ψ̇] + ψ̇_d e_z`, with
/// `W(φ, θ) d = [d₀ − sθ d₂, cφ d₁ + sφ cθ d₂, −sφ d₁ + cφ cθ d₂]`.
fn body_rates(
    phi: f64,
    theta: f64,
    euler: [f64; 3],
    psi_d: f64,
    yaw_drive: f64,
    yaw_above: bool,
) -> [f64; 3] {
    let (sf, cf) = phi.sin_cos();
    let (st, ct) = theta.sin_cos();
    let w = |d: [f64; 3]| {
        [
            d[0] - st * d[2],
            cf * d[1] + sf * ct * d[2],
            -sf * d[1] + cf * ct * d[2],
        ]
    };
    if yaw_above {
        let h = w(euler);
        let (s, c) = psi_d.sin_cos();
        [c * h[0] + s * h[1], -s * h[0] + c * h[1], h[2] + yaw_drive]
    } else {
        w([euler[0], euler[1], euler[2] + yaw_drive])
    }
}

/// Euler rates `[φ̇, θ̇, ψ̇]` of the hexapod for platform rates `w`: the
/// inverse of `ω = [φ̇ − sθ ψ̇, cφ θ̇ + sφ cθ ψ̇, −sφ θ̇ + cφ cθ ψ̇]`.
fn euler_rates(phi: f64, theta: f64, w: [f64; 3]) -> [f64; 3] {
    let (sf, cf) = phi.sin_cos();
    let (st, ct) = theta.sin_cos();
    let psi_rate = (sf * w[1] + cf * w[2]) / ct;
    [w[0] + st * psi_rate, cf * w[1] - sf * w[2], psi_rate]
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
    use kinematics_gen::{Chain as ChainDef, Variant};
    use mpc::RuntimeChain;

    /// The bilinear high-pass removes a constant (zero DC gain), the
    /// low-pass passes it (unit DC gain), and the complementary pair sums
    /// to the input at every sample.
    #[test]
    fn filter_dc_gains_and_complementary_split() {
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
        let (mut low, mut high) = (
            Biquad::complementary_low_pass(1.3, dt),
            Biquad::high_pass2(1.3, 1.0, dt),
        );
        for k in 0..400 {
            let x = (0.37 * k as f64).sin() + if k > 100 { 1.0 } else { 0.0 };
            let sum = low.apply(x) + high.apply(x);
            assert!((sum - x).abs() < 1e-12, "{k}: {sum} vs {x}");
        }
    }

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

    /// The tilt reaches a constant target without overshoot, never faster
    /// than the rate limit, with rate changes within the acceleration
    /// limit, for low-passes from slow to faster than the step and
    /// acceleration limits from below to above `rate / dt`.
    #[test]
    fn tilt_respects_its_rate_and_acceleration_limits() {
        let rate = 3f64.to_radians();
        for dt in [0.01, 0.05] {
            for w in [0.5, 2.0, 20.0, 200.0] {
                for accel in [1f64, 2.4, 10.0, 100.0].map(f64::to_radians) {
                    let mut t = Tilt::default();
                    let target = 0.1;
                    let mut last = 0.0;
                    for _ in 0..(60.0 / dt) as usize {
                        let r = t.step(target, w, rate, accel, dt);
                        assert!(r.abs() <= rate + 1e-15, "{dt} {w} {accel}: {r}");
                        assert!((r - last).abs() <= accel * dt + 1e-15, "{dt} {w} {accel}");
                        assert!(t.angle <= target + 1e-12, "{dt} {w} {accel}: {}", t.angle);
                        last = r;
                    }
                    assert!(
                        (t.angle - target).abs() < 1e-9,
                        "{dt} {w} {accel}: {}",
                        t.angle
                    );
                }
            }
        }
    }

    /// No wind-up: while the tilt runs at its rate limit toward a target it
    /// cannot reach (a hard braking), a target that falls back to zero (the
    /// stop) turns it back at once. Its rate falls from the first step on,
    /// so after the stop the tilt grows by at most the distance it needs to
    /// stop: at the acceleration limit, `rate² / (2 accel)`, and by the
    /// low-pass's own coast, `θ(t*) − θ₀` of the free critically damped
    /// response from `(θ₀, θ̇₀)` to zero (`t* = θ̇₀ / (w (θ̇₀ + w θ₀))`),
    /// bounded by their sum plus a step; then it returns to zero no faster
    /// than the rate limit, and settles there. A low-pass in front of a
    /// separate rate limiter keeps rising for seconds instead (with the
    /// Ruby Space tuning's 0.586 rad/s and 2.4 °/s², more than 4° after a
    /// 3.5 s target of 40°).
    #[test]
    fn tilt_turns_back_when_its_target_falls() {
        let (dt, rate) = (0.05, 3f64.to_radians());
        let (held, target) = ((3.5 / dt) as usize, 40f64.to_radians());
        // The windup of the separate pair, for the docs' comparison.
        let lowpass_then_limiter = |w: f64, accel: f64| {
            let mut lp = Biquad::low_pass2(w, dt);
            let (mut angle, mut v) = (0.0f64, 0.0f64);
            let mut at_stop = 0.0;
            let mut peak = 0.0f64;
            for k in 0..(30.0 / dt) as usize {
                let goal = lp.apply(if k < held { target } else { 0.0 });
                let wanted = ((goal - angle) * accel / rate).clamp(-rate, rate);
                v += (wanted - v).clamp(-accel * dt, accel * dt);
                angle += v * dt;
                if k + 1 == held {
                    at_stop = angle;
                }
                peak = peak.max(angle);
            }
            peak - at_stop
        };
        let separate = lowpass_then_limiter(0.586, 2.4f64.to_radians());
        assert!(separate > 4f64.to_radians(), "{}", separate.to_degrees());
        for w in [0.5, 0.586, 2.0, 20.0] {
            for accel in [1f64, 2.4, 17.6, 100.0].map(f64::to_radians) {
                let mut t = Tilt::default();
                for _ in 0..held {
                    t.step(target, w, rate, accel, dt);
                }
                let (at_stop, rate_at_stop) = (t.angle, t.rate);
                assert!(rate_at_stop > 0.0, "{w} {accel}");
                let (mut peak, mut last) = (at_stop, rate_at_stop);
                let mut turned = false;
                for k in 0..(60.0 / dt) as usize {
                    let r = t.step(0.0, w, rate, accel, dt);
                    // Until it has turned, the rate falls at every step, as
                    // fast as the acceleration limit allows (or to the low-pass's own rate).
                    if !turned {
                        assert!(
                            r < last || r <= 0.0,
                            "{w} {accel} step {k}: {r} after {last}"
                        );
                        turned = r <= 0.0;
                    }
                    assert!(r.abs() <= rate + 1e-15, "{w} {accel}: {r}");
                    peak = peak.max(t.angle);
                    last = r;
                }
                let (v0, a0) = (rate_at_stop, at_stop);
                let t_star = v0 / (w * (v0 + w * a0));
                let coast = (-w * t_star).exp() * (a0 + (v0 + w * a0) * t_star) - a0;
                let stopping = v0 * v0 / (2.0 * accel) + coast + v0 * dt;
                assert!(
                    peak - at_stop <= stopping + 1e-12,
                    "{w} {accel}: grew {:.3}° (stopping distance {:.3}°)",
                    (peak - at_stop).to_degrees(),
                    stopping.to_degrees()
                );
                assert!(t.angle.abs() < 1e-6, "{w} {accel}: {}", t.angle);
            }
        }
    }

    /// `body_rates` is `S(ω) = R_IBᵀ Ṙ_IB` of `attitude`, by central
    /// differences of the rotation along the rates (error O(h²) ≈ 1e-10),
    /// with the yaw-drive below and above the hexapod.
    #[test]
    fn body_rates_are_those_of_the_composed_rotation() {
        let (angles, rates) = ([0.2, 0.3, -0.25, 0.4], [0.7, -0.5, 0.3, -0.6]);
        for yaw_above in [false, true] {
            let lay = Layout {
                yaw_drive: Some(0),
                hexapod: Some([1, 2, 3, 4, 5, 6]),
                yaw_drive_above_hexapod: yaw_above,
                ..Layout::default()
            };
            let at = |t: f64| {
                let a: [f64; 4] = std::array::from_fn(|i| angles[i] + rates[i] * t);
                attitude(a[0], a[1], a[2], a[3], lay)
            };
            let h = 1e-5;
            let (r, plus, minus) = (at(0.0), at(h), at(-h));
            // S = Rᵀ Ṙ, Ṙ by central differences.
            let s: [[f64; 3]; 3] = std::array::from_fn(|i| {
                std::array::from_fn(|j| {
                    (0..3)
                        .map(|k| r[k][i] * (plus[k][j] - minus[k][j]) / (2.0 * h))
                        .sum()
                })
            });
            let want = [s[2][1], s[0][2], s[1][0]];
            let [psi_d, phi, theta, _] = angles;
            let euler = [rates[1], rates[2], rates[3]];
            let got = body_rates(phi, theta, euler, psi_d, rates[0], yaw_above);
            for c in 0..3 {
                assert!(
                    (got[c] - want[c]).abs() < 1e-9,
                    "{yaw_above} {c}: {got:?} {want:?}"
                );
            }
        }
    }

    /// `euler_rates` inverts the corrected eq. (4).
    #[test]
    fn euler_rates_invert_the_body_rates() {
        let (phi, theta) = (0.3, -0.2);
        let d = [0.1, -0.4, 0.25];
        let (sf, cf) = f64::sin_cos(phi);
        let (st, ct) = f64::sin_cos(theta);
        let w = [
            d[0] - st * d[2],
            cf * d[1] + sf * ct * d[2],
            -sf * d[1] + cf * ct * d[2],
        ];
        let back = euler_rates(phi, theta, w);
        for c in 0..3 {
            assert!((back[c] - d[c]).abs() < 1e-15);
        }
    }
}
