//! Smoothness of a closed-loop run: the vibration a driver feels (content
//! above 3 Hz) and how abruptly the commands change (jerk).

use crate::highpass::highpass;
use crate::simulate::Record;

/// Lower edge of the band counted as vibration, Hz.
const CUTOFF_HZ: f64 = 3.0;

/// Smoothness of a run (part of [`crate::Metrics`]).
///
/// The `*_hf` values are the content above 3 Hz of a three-axis signal:
/// each axis zero-phase high-pass filtered (4th-order Butterworth at 3 Hz,
/// forward and backward, so an 8th-order magnitude `|H(f)|²`; scipy's
/// `butter(4, 3, 'highpass')` with `sosfiltfilt`, odd extension of 15
/// samples at each end), the RMS of each filtered axis over the whole run,
/// and the Euclidean norm of the three RMS values,
/// `sqrt(rms_x² + rms_y² + rms_z²)`. They are NaN when 3 Hz is not below
/// Nyquist (`dt ≥ 1/6 s`: nothing above 3 Hz is sampled) or the run has at
/// most 15 steps.
#[derive(Clone, Debug, PartialEq)]
pub struct Smoothness {
    /// Content above 3 Hz of the specific force at the CRP the simulator
    /// achieved (`y[0..3]`), m/s².
    pub f_hf: f64,
    /// Content above 3 Hz of the simulator's body rates (`y[3..6]`), rad/s.
    pub omega_hf: f64,
    /// [`Smoothness::f_hf`] of the vehicle reference (`y_ref[0..3]`), m/s².
    pub f_hf_reference: f64,
    /// [`Smoothness::omega_hf`] of the vehicle reference (`y_ref[3..6]`),
    /// rad/s.
    pub omega_hf_reference: f64,
    /// Per DoF (the chain's order), the RMS of the commanded jerk, the first
    /// difference `(qdd_k − qdd_{k−1}) / dt` over `k = 1..n` (the `n − 1`
    /// differences within the run, none before its first step), m/s³ or
    /// rad/s³; NaN for a run of fewer than 2 steps.
    pub jerk_rms: Vec<f64>,
}

impl Smoothness {
    /// Smoothness of `records` sampled every `dt` s on a chain of `dof` DoF.
    pub(crate) fn new(records: &[Record], dt: f64, dof: usize) -> Self {
        let hf = |signal: fn(&Record) -> &[f64; 6], axes: std::ops::Range<usize>| {
            axes.map(|c| {
                let x: Vec<f64> = records.iter().map(|r| signal(r)[c]).collect();
                highpass(&x, dt, CUTOFF_HZ).map_or(f64::NAN, |y| mean_square(&y))
            })
            .sum::<f64>()
            .sqrt()
        };
        let jerk_rms = (0..dof)
            .map(|i| {
                let jerk: Vec<f64> = records
                    .windows(2)
                    .map(|w| (w[1].qdd[i] - w[0].qdd[i]) / dt)
                    .collect();
                mean_square(&jerk).sqrt()
            })
            .collect();
        Smoothness {
            f_hf: hf(|r| &r.y, 0..3),
            omega_hf: hf(|r| &r.y, 3..6),
            f_hf_reference: hf(|r| &r.y_ref, 0..3),
            omega_hf_reference: hf(|r| &r.y_ref, 3..6),
            jerk_rms,
        }
    }
}

/// Mean of the squares; NaN for no samples.
fn mean_square(x: &[f64]) -> f64 {
    x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64
}

#[cfg(test)]
mod tests {
    use super::*;
    use mpc::Status;
    use std::f64::consts::PI;
    use std::time::Duration;

    fn record(qdd: Vec<f64>, y: [f64; 6], y_ref: [f64; 6]) -> Record {
        Record {
            q: vec![0.0; qdd.len()],
            qd: vec![0.0; qdd.len()],
            qdd,
            y,
            y_ref,
            step_time: Duration::ZERO,
            status: Status::Solved,
            solver_iterations: 0,
        }
    }

    /// Commanded accelerations that ramp at 2 m/s³ and then hold: the jerk
    /// is 2 for 10 of the 20 differences and 0 after, RMS `sqrt(2)`; a DoF
    /// that alternates ±1 rad/s² every 0.1 s has jerk ±20, RMS 20.
    #[test]
    fn jerk_of_a_hand_made_ramp() {
        let dt = 0.1;
        let records: Vec<Record> = (0..21)
            .map(|k| {
                let ramp = 0.2 * f64::from(k.min(10));
                let flip = if k % 2 == 0 { 1.0 } else { -1.0 };
                record(vec![ramp, flip], [0.0; 6], [0.0; 6])
            })
            .collect();
        let s = Smoothness::new(&records, dt, 2);
        assert!(
            (s.jerk_rms[0] - 2f64.sqrt()).abs() < 1e-12,
            "{}",
            s.jerk_rms[0]
        );
        assert!((s.jerk_rms[1] - 20.0).abs() < 1e-12, "{}", s.jerk_rms[1]);
        assert!(Smoothness::new(&records[..1], dt, 2).jerk_rms[0].is_nan());
    }

    /// A 10 Hz vibration of amplitude 0.1 m/s² on f_x and 0.2 on f_y over a
    /// smooth 4 s turn: `f_hf = sqrt(0.1² + 0.2²) / √2` (the RMS of a
    /// sine), within the filter's 1 % at 10 Hz; the reference without the
    /// vibration has no content above 3 Hz (it is at rest at both ends, so
    /// the edges add no transient); rates likewise.
    #[test]
    fn high_frequency_content_is_the_norm_of_the_axes_rms() {
        let dt = 0.01;
        let records: Vec<Record> = (0..=2000)
            .map(|k| {
                let t = f64::from(k) * dt;
                let slow = (-0.125 * (t - 10.0).powi(2)).exp();
                let fast = (2.0 * PI * 10.0 * t).sin();
                let y_ref = [slow, 0.3 * slow, 9.81, 0.0, 0.0, 0.1 * slow];
                let mut y = y_ref;
                y[0] += 0.1 * fast;
                y[1] += 0.2 * fast;
                y[5] += 0.01 * fast;
                record(vec![0.0], y, y_ref)
            })
            .collect();
        let s = Smoothness::new(&records, dt, 1);
        let want = (0.1f64.powi(2) + 0.2f64.powi(2)).sqrt() / 2f64.sqrt();
        assert!((s.f_hf / want - 1.0).abs() < 0.01, "{} vs {want}", s.f_hf);
        assert!((s.omega_hf / (0.01 / 2f64.sqrt()) - 1.0).abs() < 0.01);
        assert!(s.f_hf_reference < 1e-5 * want, "{}", s.f_hf_reference);
        assert!(s.omega_hf_reference < 1e-8, "{}", s.omega_hf_reference);
        // At 5 Hz sampling nothing above 3 Hz is sampled.
        assert!(Smoothness::new(&records, 0.2, 1).f_hf.is_nan());
    }
}
