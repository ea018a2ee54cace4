//! The driver's perception as the controller and the studies model it:
//! the vestibular models ([`Vestibular`]), the thresholds of the perceived
//! signals ([`Thresholds`]) and of the physical ones, and gravity.
//!
//! The thresholds on *physical* signals (the false-cue counts of the
//! kinematics studies, the MPC's false-rotation band, the washout's
//! tilt-rate limit) are [`SPECIFIC_FORCE`] and [`ROTATION_RATE`], written
//! once here; [`Thresholds`] are those of the *perceived* signals, which
//! the MPC's perceived rows track and the studies' perceived-motion
//! metrics judge (`studies::Perceived`).

use crate::error::Error;
use crate::vestibular::Vestibular;

/// Gravitational acceleration, m/s²: the rest value of `f_z` that the
/// perception subtracts by default, and the at-rest specific force of the
/// studies' scenarios and recorded drives.
pub const GRAVITY: f64 = 9.81;

/// Threshold of a physical specific-force error per axis, m/s²: 0.05
/// (Reymond and Kemeny 2000, the threshold Kolff et al. use).
pub const SPECIFIC_FORCE: f64 = 0.05;

/// Threshold of a physical rotation rate per axis, rad/s: 3 °/s, the
/// tilt-rate threshold commonly used for tilt coordination (Groen and Bles
/// 2004, "How to use body tilt for the simulation of linear self-motion").
pub const ROTATION_RATE: f64 = 3.0 * (std::f64::consts::PI / 180.0);

/// Perception thresholds per channel `[f_x, f_y, f_z]` (m/s²) and
/// `[ω_x, ω_y, ω_z]` (rad/s), compared with the perceived signals.
///
/// # Example
/// ```
/// use mpc::Thresholds;
/// let t = Thresholds::reid_nahon();
/// assert_eq!(t.specific_force(), [0.17, 0.17, 0.28]);
/// assert!((t.rate()[1].to_degrees() - 3.6).abs() < 1e-12);
/// assert!(Thresholds::new([0.1; 3], [-1.0, 0.1, 0.1]).is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Thresholds {
    specific_force: [f64; 3],
    rate: [f64; 3],
}

impl Default for Thresholds {
    fn default() -> Self {
        Thresholds::reid_nahon()
    }
}

impl Thresholds {
    /// Reid and Nahon's set, as given in issue #14 (not checked against the
    /// original report, which no source here holds): 0.17, 0.17, 0.28 m/s²
    /// (surge, sway, heave) and 3.0, 3.6, 2.6 °/s (roll, pitch, yaw).
    pub fn reid_nahon() -> Self {
        Thresholds {
            specific_force: [0.17, 0.17, 0.28],
            rate: [3.0, 3.6, 2.6].map(f64::to_radians),
        }
    }
    /// A custom set, every value finite and `> 0`.
    pub fn new(specific_force: [f64; 3], rate: [f64; 3]) -> Result<Self, Error> {
        for (field, v) in specific_force
            .iter()
            .map(|v| ("thresholds.specific_force", *v))
            .chain(rate.iter().map(|v| ("thresholds.rate", *v)))
        {
            crate::check::check_positive(field, v)?;
        }
        Ok(Thresholds {
            specific_force,
            rate,
        })
    }
    /// Specific-force thresholds, m/s².
    pub fn specific_force(&self) -> [f64; 3] {
        self.specific_force
    }
    /// Rate thresholds, rad/s.
    pub fn rate(&self) -> [f64; 3] {
        self.rate
    }
    /// All six, in channel order.
    pub fn channels(&self) -> [f64; 6] {
        let (f, w) = (self.specific_force, self.rate);
        [f[0], f[1], f[2], w[0], w[1], w[2]]
    }
}

/// How perceived cues are computed and judged: the models, the thresholds,
/// the scale factor of a scaled cue and gravity (the rest value of `f_z`).
///
/// # Example
/// ```
/// use mpc::Perception;
/// let p = Perception::default();
/// assert_eq!(p.scale_factor(), 2.0);
/// assert!(Perception::default().with_scale_factor(1.0).is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Perception {
    vestibular: Vestibular,
    thresholds: Thresholds,
    scale_factor: f64,
    gravity: f64,
}

impl Default for Perception {
    fn default() -> Self {
        Perception {
            vestibular: Vestibular::reid_nahon(),
            thresholds: Thresholds::reid_nahon(),
            scale_factor: 2.0,
            gravity: GRAVITY,
        }
    }
}

impl Perception {
    /// The vestibular models.
    pub fn vestibular(&self) -> &Vestibular {
        &self.vestibular
    }
    /// The thresholds.
    pub fn thresholds(&self) -> &Thresholds {
        &self.thresholds
    }
    /// Ratio above which a felt cue of the right sign counts as scaled.
    pub fn scale_factor(&self) -> f64 {
        self.scale_factor
    }
    /// Gravity subtracted from `f_z` before the otolith, m/s².
    pub fn gravity(&self) -> f64 {
        self.gravity
    }
    /// With other models.
    pub fn with_vestibular(self, vestibular: Vestibular) -> Self {
        Perception { vestibular, ..self }
    }
    /// With other thresholds.
    pub fn with_thresholds(self, thresholds: Thresholds) -> Self {
        Perception { thresholds, ..self }
    }
    /// With another scale factor (finite, `> 1`).
    pub fn with_scale_factor(self, factor: f64) -> Result<Self, Error> {
        if !(factor.is_finite() && factor > 1.0) {
            return Err(Error::InvalidSetting {
                field: "scale_factor",
                value: factor,
                reason: "must be finite and > 1",
            });
        }
        Ok(Perception {
            scale_factor: factor,
            ..self
        })
    }
    /// With another gravity (finite, `≥ 0`).
    pub fn with_gravity(self, gravity: f64) -> Result<Self, Error> {
        crate::check::check_non_negative("gravity", gravity)?;
        Ok(Perception { gravity, ..self })
    }

    /// The perceived signals of `signal`, sampled every `dt` s.
    pub fn perceive(&self, signal: &[[f64; 6]], dt: f64) -> Vec<[f64; 6]> {
        self.vestibular.perceive(signal, dt, self.gravity)
    }
}
