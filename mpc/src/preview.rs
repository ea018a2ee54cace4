//! Predicting the reference ahead of the present when the future vehicle
//! motion is not known (live cueing), and the same predictors offline so a
//! live run can be reproduced.

use std::fmt;
use std::str::FromStr;

use crate::command::Command;
use crate::cueing::MotionCueing;
use crate::error::Error;
use crate::state::State;

/// How the reference window ahead of the present sample is obtained.
///
/// ```
/// use mpc::Preview;
/// assert_eq!("hold".parse::<Preview>().unwrap(), Preview::Hold);
/// assert_eq!("decay:2".parse::<Preview>().unwrap(), Preview::Decay { time_constant: 2.0 });
/// assert_eq!(Preview::Decay { time_constant: 1.5 }.to_string(), "decay:1.5");
/// assert!("decay:-1".parse::<Preview>().is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum Preview {
    /// The recorded future (a drive known in advance): the window as given.
    Recorded,
    /// The present sample held over the whole horizon, the usual choice
    /// when the future is unknown.
    Hold,
    /// The present sample held and fading to neutral (level, at rest:
    /// `f = [0, 0, g]`, `ω = 0`) as `exp(−t/τ)`.
    Decay {
        /// `τ` in s, `> 0`.
        time_constant: f64,
    },
}

impl Preview {
    /// Time constant of [`Preview::Decay`] when none is given, s.
    pub const DEFAULT_DECAY: f64 = 1.0;

    /// Fills `window` with the prediction from `reference`, whose first row
    /// is the present sample (for [`Preview::Recorded`] the rows after it
    /// are used as they are, the last held); `neutral` is the rest sample
    /// that [`Preview::Decay`] fades to and `dt` the step of the rows.
    /// Allocates nothing. An empty `reference` leaves `window` empty.
    pub fn fill(
        &self,
        reference: &[[f64; 6]],
        neutral: &[f64; 6],
        dt: f64,
        window: &mut [[f64; 6]],
    ) -> usize {
        let Some(present) = reference.first() else {
            return 0;
        };
        for (k, row) in window.iter_mut().enumerate() {
            *row = match *self {
                Preview::Recorded => reference[k.min(reference.len() - 1)],
                Preview::Hold => *present,
                Preview::Decay { time_constant } => {
                    let fade = (-(k as f64) * dt / time_constant).exp();
                    std::array::from_fn(|c| neutral[c] + fade * (present[c] - neutral[c]))
                }
            };
        }
        window.len()
    }

    fn validate(self) -> Result<Self, Error> {
        if let Preview::Decay { time_constant } = self {
            crate::check::check_positive("preview", time_constant)?;
        }
        Ok(self)
    }
}

impl fmt::Display for Preview {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Preview::Recorded => f.write_str("recorded"),
            Preview::Hold => f.write_str("hold"),
            Preview::Decay { time_constant } => write!(f, "decay:{time_constant}"),
        }
    }
}

/// Parses `recorded`, `hold`, `decay` (τ = [`Preview::DEFAULT_DECAY`]) or
/// `decay:TAU` (s).
impl FromStr for Preview {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        let invalid = || {
            format!("invalid preview {s:?}: expected recorded, hold, decay or decay:TAU (s, > 0)")
        };
        let preview = match s {
            "recorded" => Preview::Recorded,
            "hold" => Preview::Hold,
            "decay" => Preview::Decay {
                time_constant: Preview::DEFAULT_DECAY,
            },
            _ => Preview::Decay {
                time_constant: s
                    .strip_prefix("decay:")
                    .and_then(|t| t.parse().ok())
                    .ok_or_else(invalid)?,
            },
        };
        preview.validate().map_err(|_| invalid())
    }
}

/// A [`MotionCueing`] algorithm that sees the reference through a
/// [`Preview`]: each step it gets the window the predictor makes from the
/// present sample (the first row of what it is given), so a run on a
/// recorded drive with [`Preview::Hold`] is the run a live vehicle feed of
/// the same samples gives.
///
/// ```
/// # use mpc::{Chain, Limits};
/// # struct Point(Limits);
/// # impl Chain for Point {
/// #     fn dof(&self) -> usize { 1 }
/// #     fn dof_names(&self) -> &[&str] { &["x"] }
/// #     fn limits(&self) -> &Limits { &self.0 }
/// #     fn jacobian_rows(&self) -> &[usize] { &[0] }
/// #     fn jacobian_cols(&self) -> &[usize] { &[2] }
/// #     fn eval(&self, _: &[f64], _: &[f64], a: &[f64], y: &mut [f64; 6]) { *y = [a[0], 0.0, 9.81, 0.0, 0.0, 0.0]; }
/// #     fn eval_with_jacobian(&self, q: &[f64], v: &[f64], a: &[f64], y: &mut [f64; 6], j: &mut [f64]) { self.eval(q, v, a, y); j[0] = 1.0; }
/// # }
/// # let limits = Limits { q_min: vec![-0.5], q_max: vec![0.5], qd_min: vec![-1.0], qd_max: vec![1.0], qdd_min: vec![-5.0], qdd_max: vec![5.0] };
/// use mpc::{Mpc, MotionCueing, Preview, Previewed, Settings, State};
/// let mpc = Mpc::new(Point(limits), Settings::builder().horizon(20).build().unwrap()).unwrap();
/// let mut live = Previewed::new(mpc, Preview::Hold, [0.0, 0.0, 9.81, 0.0, 0.0, 0.0], 20).unwrap();
/// let cmd = live.step(&State::neutral(1).unwrap(), &[[1.0, 0.0, 9.81, 0.0, 0.0, 0.0]]);
/// assert!(cmd.qdd()[0] > 0.0);
/// ```
pub struct Previewed<M> {
    inner: M,
    preview: Preview,
    neutral: [f64; 6],
    window: Vec<[f64; 6]>,
}

impl<M: MotionCueing> Previewed<M> {
    /// `inner` fed windows of `rows` rows (its horizon) by `preview`, with
    /// `neutral` the rest sample (`[0, 0, g, 0, 0, 0]` with the chain's g).
    pub fn new(inner: M, preview: Preview, neutral: [f64; 6], rows: usize) -> Result<Self, Error> {
        Ok(Previewed {
            inner,
            preview: preview.validate()?,
            neutral,
            window: vec![[0.0; 6]; rows.max(1)],
        })
    }

    /// The wrapped algorithm.
    pub fn inner(&self) -> &M {
        &self.inner
    }
}

impl<M: MotionCueing> MotionCueing for Previewed<M> {
    fn dt(&self) -> f64 {
        self.inner.dt()
    }

    fn step(&mut self, state: &State, reference: &[[f64; 6]]) -> Command {
        if self.preview == Preview::Recorded {
            // The drive's future as given, every row of it (a pipelined
            // MPC reads one row beyond its horizon).
            return self.inner.step(state, reference);
        }
        let dt = self.inner.dt();
        let rows = self
            .preview
            .fill(reference, &self.neutral, dt, &mut self.window);
        self.inner.step(state, &self.window[..rows])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const REST: [f64; 6] = [0.0, 0.0, 9.81, 0.0, 0.0, 0.0];

    /// Hold repeats the present; decay fades it to rest as exp(−t/τ)
    /// (checked at t = τ: e⁻¹ of the way left); recorded is the window as
    /// given with its last row held.
    #[test]
    fn predictors_fill_the_window() {
        let reference = [
            [2.0, -1.0, 10.81, 0.1, 0.0, 0.3],
            [5.0, 5.0, 5.0, 5.0, 5.0, 5.0],
        ];
        let mut w = [[0.0; 6]; 11];
        assert_eq!(Preview::Hold.fill(&reference, &REST, 0.1, &mut w), 11);
        assert!(w.iter().all(|r| *r == reference[0]));
        Preview::Decay { time_constant: 1.0 }.fill(&reference, &REST, 0.1, &mut w);
        assert_eq!(w[0], reference[0]);
        for c in 0..6 {
            let expected = REST[c] + (reference[0][c] - REST[c]) * (-1.0f64).exp();
            assert!((w[10][c] - expected).abs() < 1e-15);
        }
        Preview::Recorded.fill(&reference, &REST, 0.1, &mut w);
        assert_eq!(w[0], reference[0]);
        assert!(w[1..].iter().all(|r| *r == reference[1]));
        assert_eq!(Preview::Hold.fill(&[], &REST, 0.1, &mut w), 0);
    }

    #[test]
    fn parse_and_print() {
        for p in [
            Preview::Recorded,
            Preview::Hold,
            Preview::Decay { time_constant: 0.5 },
        ] {
            assert_eq!(p.to_string().parse::<Preview>(), Ok(p));
        }
        assert!("decay:0".parse::<Preview>().is_err());
        assert!("decay:x".parse::<Preview>().is_err());
        assert!("hold:1".parse::<Preview>().is_err());
    }
}
