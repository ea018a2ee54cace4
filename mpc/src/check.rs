//! The value rules every setting shares: finite and positive, finite and
//! not negative. One definition each, so every part words and applies
//! them the same.

use crate::error::Error;

/// `Ok` if `value` is finite and `> 0`, else [`Error::InvalidSetting`]
/// naming `field` ("must be finite and > 0").
///
/// # Example
///
/// ```
/// assert!(mpc::check_positive("tau", 0.5).is_ok());
/// for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
///     assert!(mpc::check_positive("tau", bad).is_err());
/// }
/// ```
pub fn check_positive(field: &'static str, value: f64) -> Result<(), Error> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(Error::InvalidSetting {
            field,
            value,
            reason: "must be finite and > 0",
        })
    }
}

/// `Ok` if `value` is finite and `≥ 0`, else [`Error::InvalidSetting`]
/// naming `field` ("must be finite and >= 0").
pub(crate) fn check_non_negative(field: &'static str, value: f64) -> Result<(), Error> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(Error::InvalidSetting {
            field,
            value,
            reason: "must be finite and >= 0",
        })
    }
}
