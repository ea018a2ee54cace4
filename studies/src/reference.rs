//! The vehicle-motion reference that the cueing controller tracks.

use thiserror::Error;

/// Vehicle motion at the driver's head, sampled at a fixed step.
///
/// Every row is `[f_x, f_y, f_z, omega_x, omega_y, omega_z]`: specific force
/// in m/s² (gravity included, so a car at rest gives `[0, 0, +9.81]`) and
/// rotational rates in rad/s, both in the vehicle body frame (x forward,
/// y left, z up, counter-clockwise positive). Row `k` is the motion at time
/// `t0() + k · dt()`.
///
/// A reference always holds at least one sample. Windows that reach past the
/// last sample are padded with copies of it: [`Reference::with_horizon`]
/// stores `horizon - 1` such copies once, at set-up, so that
/// [`Reference::window`] is a plain slice and never allocates.
///
/// # Example
///
/// ```
/// use studies::Reference;
///
/// let rest = [0.0, 0.0, 9.81, 0.0, 0.0, 0.0];
/// let brake = [-2.0, 0.0, 9.81, 0.0, 0.0, 0.0];
/// let reference = Reference::new(0.01, 0.0, vec![rest, brake])?.with_horizon(4);
/// assert_eq!(reference.len(), 2);
/// assert_eq!(reference.duration(), 0.01);
/// assert_eq!(reference.window(1, 4), &[brake; 4]);
/// # Ok::<(), studies::ReferenceError>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Reference {
    dt: f64,
    t0: f64,
    /// Number of real samples (at least one).
    len: usize,
    /// The `len` samples followed by `horizon - 1` copies of the last one.
    rows: Vec<[f64; 6]>,
}

/// Why a [`Reference`] could not be built.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum ReferenceError {
    /// The sample step is outside `[Reference::MIN_DT, Reference::MAX_DT]`.
    #[error(
        "sample step dt = {dt} s is outside [{}, {}] s",
        Reference::MIN_DT,
        Reference::MAX_DT
    )]
    InvalidDt {
        /// The rejected step, s.
        dt: f64,
    },
    /// The start time is NaN or infinite.
    #[error("start time t0 = {t0} s is not finite")]
    InvalidStartTime {
        /// The rejected start time, s.
        t0: f64,
    },
    /// No samples were given.
    #[error("a reference needs at least one sample")]
    Empty,
    /// The reference is sampled at another step than the controller's.
    #[error("the reference is sampled at dt = {reference} s but the controller steps at dt = {controller} s: load it at the controller's step")]
    StepMismatch {
        /// The reference's sample step, s.
        reference: f64,
        /// The controller's step, s.
        controller: f64,
    },
    /// A sample holds NaN or an infinity.
    #[error("sample {row}, channel `{channel}`: value {value} is not finite")]
    NonFinite {
        /// Index of the offending row (0-based).
        row: usize,
        /// Name of the offending channel, one of [`Reference::CHANNELS`].
        channel: &'static str,
        /// The offending value.
        value: f64,
    },
}

impl Reference {
    /// Names of the six channels of a row, in row order.
    pub const CHANNELS: [&'static str; 6] = ["f_x", "f_y", "f_z", "omega_x", "omega_y", "omega_z"];
    /// Smallest accepted sample step, s (10 kHz): the controller's
    /// ([`mpc::DT_RANGE`]).
    pub const MIN_DT: f64 = *mpc::DT_RANGE.start();
    /// Largest accepted sample step, s (1 Hz): the controller's.
    pub const MAX_DT: f64 = *mpc::DT_RANGE.end();

    /// Builds a reference from its samples, with horizon 1 (no padding).
    ///
    /// Fails if `dt` is outside `[MIN_DT, MAX_DT]`, `t0` is not finite,
    /// `samples` is empty or holds a non-finite value.
    pub fn new(dt: f64, t0: f64, samples: Vec<[f64; 6]>) -> Result<Self, ReferenceError> {
        check_dt(dt)?;
        if !t0.is_finite() {
            return Err(ReferenceError::InvalidStartTime { t0 });
        }
        if samples.is_empty() {
            return Err(ReferenceError::Empty);
        }
        for (row, sample) in samples.iter().enumerate() {
            if let Some(i) = sample.iter().position(|v| !v.is_finite()) {
                return Err(ReferenceError::NonFinite {
                    row,
                    channel: Self::CHANNELS[i],
                    value: sample[i],
                });
            }
        }
        Ok(Self {
            dt,
            t0,
            len: samples.len(),
            rows: samples,
        })
    }

    /// Stores padding so that [`Reference::window`] accepts any `n ≤ horizon`
    /// (a `horizon` of 0 is taken as 1). Call it once at set-up, with the
    /// longest window the controller will ask for.
    pub fn with_horizon(mut self, horizon: usize) -> Self {
        let last = self.rows[self.len - 1];
        self.rows.resize(self.len + horizon.max(1) - 1, last);
        self
    }

    /// The longest window [`Reference::window`] can return for every `k`.
    pub fn horizon(&self) -> usize {
        self.rows.len() - self.len + 1
    }

    /// Sample step, s.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Whether a controller stepping at `dt` can be fed this reference,
    /// one sample per step: [`ReferenceError::StepMismatch`] unless the
    /// steps agree (to a relative 1e-9, rounding only).
    ///
    /// # Example
    ///
    /// ```
    /// let r = studies::Reference::new(0.01, 0.0, vec![[0.0, 0.0, 9.81, 0.0, 0.0, 0.0]])?;
    /// assert!(r.check_step(0.01).is_ok());
    /// assert!(r.check_step(0.05).is_err());
    /// # Ok::<(), studies::ReferenceError>(())
    /// ```
    pub fn check_step(&self, dt: f64) -> Result<(), ReferenceError> {
        if (self.dt - dt).abs() <= 1e-9 * dt.abs() {
            Ok(())
        } else {
            Err(ReferenceError::StepMismatch {
                reference: self.dt,
                controller: dt,
            })
        }
    }

    /// Time of the first sample, s.
    pub fn t0(&self) -> f64 {
        self.t0
    }

    /// Number of samples (at least one; padding not counted).
    pub fn len(&self) -> usize {
        self.len
    }

    /// Always `false`: a reference holds at least one sample.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Time from the first to the last sample, `(len() - 1) · dt()`, s.
    pub fn duration(&self) -> f64 {
        (self.len - 1) as f64 * self.dt
    }

    /// Time of sample `k`, `t0() + k · dt()`, s.
    pub fn time(&self, k: usize) -> f64 {
        self.t0 + k as f64 * self.dt
    }

    /// The samples, without padding.
    pub fn samples(&self) -> &[[f64; 6]] {
        &self.rows[..self.len]
    }

    /// Sample `k`, or the last sample if `k ≥ len()`.
    pub fn sample(&self, k: usize) -> &[f64; 6] {
        &self.rows[k.min(self.len - 1)]
    }

    /// The `n` rows for steps `k, k+1, …, k+n-1`; steps past the end repeat
    /// the last sample. Does not allocate.
    ///
    /// # Panics
    ///
    /// If the window reaches past the end and `n > horizon()`; set the
    /// horizon with [`Reference::with_horizon`] first.
    pub fn window(&self, k: usize, n: usize) -> &[[f64; 6]] {
        let start = k.min(self.len - 1);
        assert!(
            start + n <= self.rows.len(),
            "window of {n} rows from step {k} needs horizon ≥ {n}, have {}",
            self.horizon()
        );
        &self.rows[start..start + n]
    }
}

/// Checks a sample step against the controller's range, [`mpc::DT_RANGE`].
pub(crate) fn check_dt(dt: f64) -> Result<(), ReferenceError> {
    if mpc::DT_RANGE.contains(&dt) {
        Ok(())
    } else {
        Err(ReferenceError::InvalidDt { dt })
    }
}

/// Number of samples `t0, t0 + dt, …` that fit in `[t0, t0 + span]`,
/// counting a last sample that misses the end by rounding only (1e-9 · dt).
pub(crate) fn sample_count(span: f64, dt: f64) -> usize {
    (span / dt + 1e-9).floor() as usize + 1
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ramp(n: usize) -> Vec<[f64; 6]> {
        (0..n)
            .map(|i| [i as f64, 0.0, mpc::GRAVITY, 0.0, 0.0, 0.0])
            .collect()
    }

    #[test]
    fn window_pads_with_last_sample() {
        let r = Reference::new(0.1, 2.0, ramp(3)).unwrap().with_horizon(5);
        assert_eq!(r.horizon(), 5);
        assert_eq!(r.len(), 3);
        assert_eq!(r.samples().len(), 3);
        let w: Vec<f64> = r.window(1, 5).iter().map(|s| s[0]).collect();
        assert_eq!(w, [1.0, 2.0, 2.0, 2.0, 2.0]);
        let far: Vec<f64> = r.window(100, 5).iter().map(|s| s[0]).collect();
        assert_eq!(far, [2.0; 5]);
        assert_eq!(r.sample(7)[0], 2.0);
        assert_eq!(r.time(2), 2.2);
    }

    #[test]
    fn windows_inside_need_no_padding() {
        let r = Reference::new(0.1, 0.0, ramp(10)).unwrap();
        assert_eq!(r.horizon(), 1);
        assert_eq!(r.window(2, 8).len(), 8);
    }

    #[test]
    #[should_panic(expected = "needs horizon")]
    fn window_past_the_end_without_horizon_panics() {
        Reference::new(0.1, 0.0, ramp(3)).unwrap().window(2, 2);
    }

    #[test]
    fn horizon_can_shrink() {
        let r = Reference::new(0.1, 0.0, ramp(3)).unwrap().with_horizon(9);
        assert_eq!(r.with_horizon(0).horizon(), 1);
    }

    #[test]
    fn rejects_bad_construction() {
        assert_eq!(
            Reference::new(0.0, 0.0, ramp(2)),
            Err(ReferenceError::InvalidDt { dt: 0.0 })
        );
        assert!(matches!(
            Reference::new(f64::NAN, 0.0, ramp(2)),
            Err(ReferenceError::InvalidDt { .. })
        ));
        assert!(matches!(
            Reference::new(0.01, f64::INFINITY, ramp(2)),
            Err(ReferenceError::InvalidStartTime { .. })
        ));
        assert_eq!(
            Reference::new(0.01, 0.0, Vec::new()),
            Err(ReferenceError::Empty)
        );
        let mut bad = ramp(3);
        bad[2][4] = f64::NEG_INFINITY;
        let err = Reference::new(0.01, 0.0, bad).unwrap_err();
        assert_eq!(
            err.to_string(),
            "sample 2, channel `omega_y`: value -inf is not finite"
        );
    }

    #[test]
    fn sample_count_tolerates_rounding() {
        // 0.3 / 0.1 = 2.9999999999999996 in floating point.
        assert_eq!(sample_count(0.3, 0.1), 4);
        assert_eq!(sample_count(0.35, 0.1), 4);
        assert_eq!(sample_count(0.0, 0.1), 1);
    }
}
