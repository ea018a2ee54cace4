//! The rules of a control loop's timing that every part shares: the range
//! of a step `dt` (the MPC's settings, the washout's, parking and a
//! reference's samples all accept the same).

use std::ops::RangeInclusive;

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
