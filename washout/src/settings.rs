//! The washout's parameters: [`WashoutSettings`], their builder with a
//! documented default per field and validation, and the `[washout]` table
//! of a configuration.

use std::path::Path;

use cuegen_runtime::ConfigError;
use mpc::{check_positive, Error};
use serde::{Deserialize, Serialize};
use toml::Spanned;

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
    pub(crate) dt: f64,
    pub(crate) translational_gain: [f64; 3],
    pub(crate) hp_frequency: [f64; 3],
    pub(crate) hp_damping: f64,
    pub(crate) hp_break: f64,
    pub(crate) rail_gain: [f64; 2],
    pub(crate) rail_frequency: [f64; 2],
    pub(crate) rail_break: f64,
    pub(crate) rail_crossover: f64,
    pub(crate) tilt_gain: f64,
    pub(crate) tilt_frequency: f64,
    pub(crate) tilt_rate_limit: f64,
    pub(crate) tilt_acceleration_limit: f64,
    pub(crate) rotation_gain: f64,
    pub(crate) rate_frequency: f64,
    pub(crate) yaw_frequency: f64,
    pub(crate) yaw_crossover: f64,
    pub(crate) tracking_frequency: f64,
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
    /// assert!(text.starts_with("# Units:") && text.contains("\n[washout]\n"));
    /// let back = WashoutSettingsBuilder::from_config(&text, Path::new("t.toml")).unwrap();
    /// assert_eq!(back.build().unwrap().hp_break(), 0.3);
    /// ```
    pub fn to_toml(&self) -> String {
        let mut table = Table::default();
        macro_rules! put {
            ($key:ident, $into_settings:expr, $into_table:expr) => {
                table.$key = Some(Spanned::new(0..0, $into_table(self.$key).rounded()));
            };
        }
        each_key!(put);
        let file = File {
            washout: Some(Spanned::new(0..0, table)),
        };
        let body = toml::to_string(&file).expect("a table of numbers is TOML");
        format!("{UNITS}{body}")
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

/// The header of [`WashoutSettings::to_toml`]: the units of the table.
const UNITS: &str =
    "# Units: frequencies, breaks and crossovers in rad/s; tilt_rate_limit in deg/s,
# tilt_acceleration_limit in deg/s²; gains and damping have none.
";

/// The part of a configuration file that [`WashoutSettingsBuilder::from_config`]
/// reads and [`WashoutSettings::to_toml`] writes; every other key is the
/// chain's (checked by kinematics-gen).
#[derive(Deserialize, Serialize)]
struct File {
    washout: Option<Spanned<Table>>,
}

/// `[washout]`, in the units of a config (tilt limits in deg/s, deg/s²),
/// each key with its place in the file.
#[derive(Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct Table {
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

/// Every key of [`Table`] with its conversions from the table's units to
/// the settings' and back: `$apply!(key, into_settings, into_table)`.
macro_rules! each_key {
    ($apply:ident) => {
        $apply!(translational_gain, same, same);
        $apply!(hp_frequency, same, same);
        $apply!(hp_damping, same, same);
        $apply!(hp_break, same, same);
        $apply!(rail_gain, same, same);
        $apply!(rail_frequency, same, same);
        $apply!(rail_break, same, same);
        $apply!(rail_crossover, same, same);
        $apply!(tilt_gain, same, same);
        $apply!(tilt_frequency, same, same);
        $apply!(tilt_rate_limit, f64::to_radians, f64::to_degrees);
        $apply!(tilt_acceleration_limit, f64::to_radians, f64::to_degrees);
        $apply!(rotation_gain, same, same);
        $apply!(rate_frequency, same, same);
        $apply!(yaw_frequency, same, same);
        $apply!(yaw_crossover, same, same);
        $apply!(tracking_frequency, same, same);
    };
}
use each_key;

/// A value in the same units.
fn same<T>(value: T) -> T {
    value
}

/// Values as [`WashoutSettings::to_toml`] writes them: twelve decimals,
/// exact enough to reproduce a run, short enough to read (and `3` °/s
/// stays 3 after the degree conversion).
trait Rounded {
    fn rounded(self) -> Self;
}

impl Rounded for f64 {
    fn rounded(self) -> Self {
        format!("{self:.12}").parse().unwrap_or(self)
    }
}

impl<const N: usize> Rounded for [f64; N] {
    fn rounded(self) -> Self {
        self.map(f64::rounded)
    }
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
        let raw: File = toml::from_str(text).map_err(|e| ConfigError::from_toml(file, text, &e))?;
        let Some(table) = raw.washout else {
            return Ok(Self::default());
        };
        let w = table.get_ref();
        let mut b = Self::default();
        let mut spans: Vec<(&'static str, std::ops::Range<usize>)> = Vec::new();
        macro_rules! take {
            ($key:ident, $into_settings:expr, $into_table:expr) => {
                if let Some(v) = &w.$key {
                    b.inner.$key = $into_settings(*v.get_ref());
                    spans.push((stringify!($key), v.span()));
                }
            };
        }
        each_key!(take);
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
