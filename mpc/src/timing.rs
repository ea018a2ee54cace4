//! The rules of a control loop's timing that every part shares: the range
//! of a step `dt` (the MPC's settings, the washout's, parking and a
//! reference's samples all accept the same), the deadline a step is
//! measured against, and which output rates fall on the ticks.

use std::ops::RangeInclusive;
use std::time::Duration;

use crate::error::Error;

/// The steps `dt` accepted everywhere, s: from `1e-4` (10 kHz) to `1` (1 Hz).
///
/// # Example
///
/// ```
/// assert!(mpc::DT_RANGE.contains(&0.01));
/// assert!(!mpc::DT_RANGE.contains(&5e-5));
/// assert!(mpc::check_dt(f64::NAN).is_err());
/// ```
pub const DT_RANGE: RangeInclusive<f64> = 1e-4..=1.0;

/// `dt` if it is in [`DT_RANGE`], else [`Error::InvalidSetting`] for the
/// field `dt`.
pub fn check_dt(dt: f64) -> Result<f64, Error> {
    if DT_RANGE.contains(&dt) {
        Ok(dt)
    } else {
        Err(Error::InvalidSetting {
            field: "dt",
            value: dt,
            reason: "must be in [1e-4, 1] s",
        })
    }
}

/// The deadline a step's wall time is measured against: the settings'
/// `deadline`, else the whole tick `dt` (a step longer than its tick
/// delays the next one).
///
/// # Example
///
/// ```
/// use std::time::Duration;
/// assert_eq!(mpc::step_deadline(None, 0.01), Duration::from_millis(10));
/// let given = Some(Duration::from_millis(3));
/// assert_eq!(mpc::step_deadline(given, 0.01), Duration::from_millis(3));
/// ```
pub fn step_deadline(deadline: Option<Duration>, dt: f64) -> Duration {
    deadline.unwrap_or_else(|| Duration::from_secs_f64(dt))
}

/// The fraction of the tick a real-time loop gives one step when the
/// settings give no deadline ([`realtime_deadline`]).
pub const REALTIME_DEADLINE_FRACTION: f64 = 0.8;

/// The step deadline of a loop that must keep time (live serving, a
/// soak): the settings' `deadline`, else 80 % of the tick `dt`
/// ([`REALTIME_DEADLINE_FRACTION`]), so that a step that would overrun
/// falls back to a safe command instead of delaying every later tick
/// (docs/RESULTS.md, "Ten minutes on loopback").
///
/// # Example
///
/// ```
/// use std::time::Duration;
/// assert_eq!(mpc::realtime_deadline(None, 0.01), Duration::from_millis(8));
/// let given = Some(Duration::from_millis(3));
/// assert_eq!(mpc::realtime_deadline(given, 0.01), Duration::from_millis(3));
/// ```
pub fn realtime_deadline(deadline: Option<Duration>, dt: f64) -> Duration {
    deadline.unwrap_or_else(|| Duration::from_secs_f64(REALTIME_DEADLINE_FRACTION * dt))
}

/// Samples per tick at `rate` Hz for a step of `dt` s when the rate is a
/// whole multiple (`≥ 1`) of the controller's `1/dt`, to a relative 1e-6
/// (rounding of the rate as written, not a fraction of a sample); `None`
/// for any other rate. The live loop sends only such rates; `cue`'s
/// servo-rate samples fall on the ticks exactly at them.
///
/// # Example
///
/// ```
/// assert_eq!(mpc::samples_per_tick(1000.0, 0.01), Some(10));
/// assert_eq!(mpc::samples_per_tick(100.0, 0.01), Some(1));
/// assert_eq!(mpc::samples_per_tick(150.0, 0.01), None);
/// assert_eq!(mpc::samples_per_tick(50.0, 0.01), None);
/// ```
pub fn samples_per_tick(rate: f64, dt: f64) -> Option<u32> {
    let per_tick = rate * dt;
    let whole = per_tick.round();
    let ok = rate.is_finite()
        && whole >= 1.0
        && whole <= f64::from(u32::MAX)
        && (per_tick - whole).abs() <= 1e-6 * whole;
    ok.then_some(whole as u32)
}
