//! Perceived-motion metrics: the vehicle's and the simulator's cues as the
//! vestibular models perceive them, compared against perception thresholds.
//!
//! Both signals go through the same [`mpc::Vestibular`] models from
//! rest ([`mpc::Vestibular::perceive`]). Per channel `c` of
//! `[f_x, f_y, f_z, ω_x, ω_y, ω_z]`, with perceived vehicle cue `v`,
//! perceived simulator cue `s` and threshold `T_c`, a sample is
//!
//! - *false* if `|s| > T_c` and (`|v| ≤ T_c` or `sign s ≠ sign v`): the
//!   driver feels a cue the vehicle does not have, or the wrong way;
//! - *missing* if `|v| > T_c` and `|s| ≤ T_c`: the vehicle's cue is not felt;
//! - *scaled* if `|s| > T_c`, `|v| > T_c`, the signs agree and
//!   `max(|s|/|v|, |v|/|s|) > F` ([`mpc::Perception::scale_factor`], default 2):
//!   felt the right way but at less than half or more than twice the
//!   vehicle's strength.
//!
//! The three are exclusive; each metric is the number of such samples
//! times `dt`. The RMSE and Pearson correlation are those of `s − v` and of
//! `(s, v)` over the run.

use mpc::Perception;

use crate::stats::pearson;

/// Perceived-motion metrics of a run per channel
/// `[f_x, f_y, f_z, ω_x, ω_y, ω_z]` (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct Perceived {
    /// RMSE of perceived simulator minus perceived vehicle cue.
    pub rmse: [f64; 6],
    /// Pearson correlation of the two (NaN when either is constant).
    pub correlation: [f64; 6],
    /// Seconds of false cues.
    pub false_cue_s: [f64; 6],
    /// Seconds of missing cues.
    pub missing_cue_s: [f64; 6],
    /// Seconds of scaled cues.
    pub scaled_cue_s: [f64; 6],
}

impl Perceived {
    /// The perceived metrics of simulator outputs `y` against vehicle
    /// reference `y_ref` (same length), sampled every `dt` s.
    ///
    /// # Example
    /// ```
    /// use mpc::Perception;
    /// use studies::Perceived;
    /// let rest = [0.0, 0.0, 9.81, 0.0, 0.0, 0.0];
    /// let mut car = vec![rest; 400];
    /// for s in &mut car[40..] { s[0] = 2.0; } // the car accelerates
    /// let sim = vec![rest; 400]; // the simulator does not move
    /// let p = Perceived::new(&Perception::default(), &sim, &car, 0.05);
    /// assert!(p.missing_cue_s[0] > 15.0 && p.false_cue_s[0] == 0.0);
    /// ```
    pub fn new(perception: &Perception, y: &[[f64; 6]], y_ref: &[[f64; 6]], dt: f64) -> Self {
        let s = perception.perceive(y, dt);
        let v = perception.perceive(y_ref, dt);
        let th = perception.thresholds().channels();
        let n = s.len().max(1) as f64;
        let mut out = Perceived {
            rmse: [0.0; 6],
            correlation: [0.0; 6],
            false_cue_s: [0.0; 6],
            missing_cue_s: [0.0; 6],
            scaled_cue_s: [0.0; 6],
        };
        for c in 0..6 {
            let (a, b): (Vec<f64>, Vec<f64>) = s.iter().zip(&v).map(|(s, v)| (s[c], v[c])).unzip();
            out.rmse[c] = (a.iter().zip(&b).map(|(x, y)| (x - y).powi(2)).sum::<f64>() / n).sqrt();
            out.correlation[c] = pearson(&a, &b);
            for (&s, &v) in a.iter().zip(&b) {
                match classify(s, v, th[c], perception.scale_factor()) {
                    Some(Cue::False) => out.false_cue_s[c] += dt,
                    Some(Cue::Missing) => out.missing_cue_s[c] += dt,
                    Some(Cue::Scaled) => out.scaled_cue_s[c] += dt,
                    None => {}
                }
            }
        }
        out
    }
}

/// A wrong perceived cue (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Cue {
    False,
    Missing,
    Scaled,
}

/// The class of perceived simulator cue `s` against vehicle cue `v`.
fn classify(s: f64, v: f64, threshold: f64, factor: f64) -> Option<Cue> {
    let (felt, real) = (s.abs() > threshold, v.abs() > threshold);
    match (felt, real) {
        (true, false) => Some(Cue::False),
        (true, true) if s.signum() != v.signum() => Some(Cue::False),
        (false, true) => Some(Cue::Missing),
        (true, true) if (s / v).abs() > factor || (v / s).abs() > factor => Some(Cue::Scaled),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every class on hand-made perceived values, at threshold 0.2 and
    /// factor 2; the boundaries (`|x| = T`, ratio exactly 2) are not wrong.
    #[test]
    fn classifies_hand_made_cues() {
        let c = |s, v| classify(s, v, 0.2, 2.0);
        assert_eq!(c(0.5, 0.0), Some(Cue::False)); // spurious
        assert_eq!(c(0.5, 0.1), Some(Cue::False));
        assert_eq!(c(0.5, -0.5), Some(Cue::False)); // reversed
        assert_eq!(c(-0.3, 0.3), Some(Cue::False));
        assert_eq!(c(0.1, 0.5), Some(Cue::Missing));
        assert_eq!(c(0.0, -0.3), Some(Cue::Missing));
        assert_eq!(c(0.3, 1.0), Some(Cue::Scaled)); // a third
        assert_eq!(c(-1.0, -0.4), Some(Cue::Scaled)); // 2.5 times
        assert_eq!(c(0.5, 1.0), None); // exactly half
        assert_eq!(c(0.4, 0.5), None);
        assert_eq!(c(0.2, 0.0), None); // at the threshold: not felt
        assert_eq!(c(0.1, -0.15), None); // neither felt
    }

    /// Known answers on signals built so that the perceived values are
    /// known: a simulator that is the vehicle has zero RMSE, correlation 1
    /// and no wrong cue; one that is the vehicle reversed has the vehicle's
    /// supra-threshold time as false cues; one at a quarter of the vehicle
    /// (a linear model: a quarter of its perceived cue) has scaled or
    /// missing cues wherever the vehicle's is felt.
    #[test]
    fn known_answers_on_hand_made_signals() {
        let dt = 0.01;
        let rest = [0.0, 0.0, 9.81, 0.0, 0.0, 0.0];
        let car: Vec<[f64; 6]> = (0..3000)
            .map(|k| {
                let t = k as f64 * dt;
                let mut x = rest;
                x[1] = 2.0 * (0.8 * t).sin();
                x[5] = 0.3 * (0.8 * t).sin();
                x
            })
            .collect();
        let p = Perception::default();
        let same = Perceived::new(&p, &car, &car, dt);
        assert!(same.rmse.iter().all(|&e| e == 0.0));
        assert!((same.correlation[1] - 1.0).abs() < 1e-12);
        assert!(same
            .false_cue_s
            .iter()
            .chain(&same.missing_cue_s)
            .all(|&s| s == 0.0));
        let felt: Vec<f64> = (0..6)
            .map(|c| {
                let th = p.thresholds().channels()[c];
                p.perceive(&car, dt)
                    .iter()
                    .filter(|v| v[c].abs() > th)
                    .count() as f64
                    * dt
            })
            .collect();
        assert!(felt[1] > 10.0 && felt[5] > 10.0, "{felt:?}");
        let reversed: Vec<[f64; 6]> = car
            .iter()
            .map(|x| [x[0], -x[1], x[2], x[3], x[4], -x[5]])
            .collect();
        let r = Perceived::new(&p, &reversed, &car, dt);
        for c in [1, 5] {
            assert!((r.false_cue_s[c] - felt[c]).abs() < 1e-9, "{c}: {r:?}");
            assert!((r.correlation[c] + 1.0).abs() < 1e-12);
        }
        let quarter: Vec<[f64; 6]> = car
            .iter()
            .map(|x| [x[0], 0.25 * x[1], x[2], x[3], x[4], 0.25 * x[5]])
            .collect();
        let q = Perceived::new(&p, &quarter, &car, dt);
        for c in [1, 5] {
            assert_eq!(q.false_cue_s[c], 0.0);
            assert!((q.scaled_cue_s[c] + q.missing_cue_s[c] - felt[c]).abs() < 1e-9);
            assert!(q.scaled_cue_s[c] > 0.0 && q.missing_cue_s[c] > 0.0);
        }
        assert_eq!(
            q.false_cue_s[0] + q.missing_cue_s[0] + q.scaled_cue_s[0],
            0.0
        );
    }
}
