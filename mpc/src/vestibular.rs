//! Vestibular models: what the otoliths and semicircular canals make of a
//! specific force and body rates, per body axis, discretised exactly.
//!
//! - *Otolith* (per axis x, y, z), input the specific force deviation from
//!   rest (m/s²): `K (τ_a s + 1) / ((τ_L s + 1)(τ_S s + 1))`.
//! - *Semicircular canal* (per axis roll, pitch, yaw), input the angular
//!   velocity `ω` (rad/s): `T_L T_A s² / ((T_A s + 1)(T_L s + 1)(T_S s + 1))`.
//!   The `s²` numerator acts on `ω` (the canals sense angular acceleration
//!   `s ω`, the torsion pendulum `T_L s / ((T_L s + 1)(T_S s + 1))` on `ω`
//!   times the adaptation `T_A s / (T_A s + 1)`), so the gain is 1 in the
//!   band between `1/T_L` and `1/T_S` and a constant rate is not sensed.
//!
//! Each transfer function is realised in controllable canonical form and
//! discretised by zero-order hold through the matrix exponential of
//! `[[A, B], [0, 0]] dt` (nalgebra's Padé approximant), so a sampled,
//! piecewise-constant input gives the continuous model's response at the
//! samples, for any `dt`.
//!
//! Parameter sets: [`Vestibular::reid_nahon`] (the default) as given in
//! issue #14 for Reid and Nahon's coordinated washout study (otolith
//! `0.4 (13.2 s + 1) / ((5.33 s + 1)(0.66 s + 1))`; canals `T_L` = 6.1,
//! 5.3, 10.2 s for roll, pitch, yaw, `T_S` = 0.1 s, `T_A` = 30 s). The
//! original report could not be consulted from this workplace, so these
//! values are checked here only for their analytic properties, not against
//! the source. A second named set (Telban and Cardullo 2005) is not
//! provided: no source available here gave its values, and they are not
//! guessed; [`Vestibular::new`] takes any set.

use nalgebra::DMatrix;

use crate::check::check_positive as positive;
use crate::error::Error;

/// Otolith model `gain (tau_a s + 1) / ((tau_l s + 1)(tau_s s + 1))`, input
/// specific force in m/s² (time constants in s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Otolith {
    /// DC gain `K`.
    pub gain: f64,
    /// Lead time constant `τ_a`.
    pub tau_a: f64,
    /// Long time constant `τ_L`.
    pub tau_l: f64,
    /// Short time constant `τ_S`.
    pub tau_s: f64,
}

/// Semicircular-canal model `tau_l tau_a s² / ((tau_a s + 1)(tau_l s + 1)(tau_s s + 1))`,
/// input angular velocity in rad/s (time constants in s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Canal {
    /// Long (cupula) time constant `T_L`.
    pub tau_l: f64,
    /// Short time constant `T_S`.
    pub tau_s: f64,
    /// Adaptation time constant `T_A`.
    pub tau_a: f64,
}

/// Otolith models for the body axes x, y, z and canal models for roll,
/// pitch and yaw.
///
/// # Example
/// ```
/// use mpc::Vestibular;
/// let v = Vestibular::reid_nahon();
/// assert_eq!(v.otolith()[0].gain, 0.4);
/// assert_eq!(v.canal()[2].tau_l, 10.2);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Vestibular {
    otolith: [Otolith; 3],
    canal: [Canal; 3],
}

impl Default for Vestibular {
    fn default() -> Self {
        Vestibular::reid_nahon()
    }
}

impl Vestibular {
    /// The set of Reid and Nahon (see the module docs).
    pub fn reid_nahon() -> Self {
        let otolith = Otolith {
            gain: 0.4,
            tau_a: 13.2,
            tau_l: 5.33,
            tau_s: 0.66,
        };
        let canal = |tau_l| Canal {
            tau_l,
            tau_s: 0.1,
            tau_a: 30.0,
        };
        Vestibular {
            otolith: [otolith; 3],
            canal: [canal(6.1), canal(5.3), canal(10.2)],
        }
    }

    /// A custom set; every gain and time constant must be finite and `> 0`.
    pub fn new(otolith: [Otolith; 3], canal: [Canal; 3]) -> Result<Self, Error> {
        for o in &otolith {
            for (field, v) in [
                ("otolith.gain", o.gain),
                ("otolith.tau_a", o.tau_a),
                ("otolith.tau_l", o.tau_l),
                ("otolith.tau_s", o.tau_s),
            ] {
                positive(field, v)?;
            }
        }
        for c in &canal {
            for (field, v) in [
                ("canal.tau_l", c.tau_l),
                ("canal.tau_s", c.tau_s),
                ("canal.tau_a", c.tau_a),
            ] {
                positive(field, v)?;
            }
        }
        Ok(Vestibular { otolith, canal })
    }

    /// Otolith models per body axis x, y, z.
    pub fn otolith(&self) -> &[Otolith; 3] {
        &self.otolith
    }

    /// Canal models per axis roll, pitch, yaw.
    pub fn canal(&self) -> &[Canal; 3] {
        &self.canal
    }

    /// The perceived signals of `signal` sampled every `dt` s, from rest:
    /// channels `[f_x, f_y, f_z, ω_x, ω_y, ω_z]`, where the otoliths see the
    /// specific force minus `[0, 0, gravity]` and the canals the rates.
    /// The input is held over each sample (zero-order hold); sample `k` of
    /// the output is the model's state at `k·dt` (it reacts from sample 1).
    ///
    /// # Example
    /// ```
    /// use mpc::Vestibular;
    /// // 500 s: the slowest pole, the canals' adaptation (T_A = 30 s), has
    /// // decayed to e^(-500/30) ≈ 6e-8 of its residue (≈ 0.1 of the rate).
    /// let steps = vec![[1.0, 0.0, 9.81, 0.0, 0.0, 0.2]; 10_000];
    /// let p = Vestibular::reid_nahon().perceive(&steps, 0.05, 9.81);
    /// assert!((p[9999][0] - 0.4).abs() < 1e-6); // otolith DC gain
    /// assert!(p[9999][5].abs() < 1e-6); // a constant rate fades
    /// ```
    pub fn perceive(&self, signal: &[[f64; 6]], dt: f64, gravity: f64) -> Vec<[f64; 6]> {
        let models = self.discretise(dt);
        let mut states = [[0.0; MAX_ORDER]; 6];
        signal
            .iter()
            .map(|x| {
                std::array::from_fn(|c| {
                    let (d, state) = (&models[c], &mut states[c][..models[c].n]);
                    let y = d.output(state);
                    d.propagate(state, x[c] - input_offset(c, gravity));
                    y
                })
            })
            .collect()
    }

    /// The models of channels `[f_x, f_y, f_z, ω_x, ω_y, ω_z]`, each held
    /// input over `dt` s, from rest.
    pub(crate) fn discretise(&self, dt: f64) -> [Discrete; 6] {
        std::array::from_fn(|c| {
            if c < 3 {
                let o = &self.otolith[c];
                let num = [o.gain, o.gain * o.tau_a];
                let den = poly_mul(&[1.0, o.tau_l], &[1.0, o.tau_s]);
                Discrete::new(&num, &den, dt)
            } else {
                let k = &self.canal[c - 3];
                let num = [0.0, 0.0, k.tau_l * k.tau_a];
                let den = poly_mul(&poly_mul(&[1.0, k.tau_a], &[1.0, k.tau_l]), &[1.0, k.tau_s]);
                Discrete::new(&num, &den, dt)
            }
        })
    }
}

/// Product of polynomials with coefficients in ascending powers.
fn poly_mul(a: &[f64], b: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; a.len() + b.len() - 1];
    for (i, x) in a.iter().enumerate() {
        for (j, y) in b.iter().enumerate() {
            out[i + j] += x * y;
        }
    }
    out
}

/// What the model of channel `c` (of `[f_x, f_y, f_z, ω_x, ω_y, ω_z]`)
/// subtracts from its input: gravity on the z otolith, else nothing.
pub(crate) fn input_offset(c: usize, gravity: f64) -> f64 {
    if c == 2 {
        gravity
    } else {
        0.0
    }
}

/// Highest order of the models (the canals').
const MAX_ORDER: usize = 3;

/// A strictly proper SISO transfer function, zero-order-hold discretised:
/// `x_{k+1} = Ad x_k + Bd u_k`, `y_k = C x_k`; the state is the caller's.
#[derive(Clone, Debug)]
pub(crate) struct Discrete {
    /// States, at most [`MAX_ORDER`].
    pub n: usize,
    /// `Ad`, row-major `n × n`.
    pub ad: Vec<f64>,
    /// `Bd`.
    pub bd: Vec<f64>,
    /// `C`.
    pub c: Vec<f64>,
}

impl Discrete {
    /// `num(s) / den(s)` (ascending powers, `deg num < deg den`).
    fn new(num: &[f64], den: &[f64], dt: f64) -> Self {
        let n = den.len() - 1;
        debug_assert!(num.len() <= n, "strictly proper");
        assert!(n <= MAX_ORDER, "order {n} above {MAX_ORDER}");
        let lead = den[n];
        // Controllable canonical form of the monic denominator.
        let mut m = DMatrix::<f64>::zeros(n + 1, n + 1);
        for i in 0..n - 1 {
            m[(i, i + 1)] = dt;
        }
        for j in 0..n {
            m[(n - 1, j)] = -den[j] / lead * dt;
        }
        m[(n - 1, n)] = dt;
        let e = m.exp();
        let mut c = vec![0.0; n];
        for (j, b) in num.iter().enumerate() {
            c[j] = b / lead;
        }
        Discrete {
            n,
            ad: (0..n * n).map(|k| e[(k / n, k % n)]).collect(),
            bd: (0..n).map(|i| e[(i, n)]).collect(),
            c,
        }
    }

    /// The output `C x` of the state `x`.
    pub fn output(&self, x: &[f64]) -> f64 {
        self.c.iter().zip(x).map(|(c, x)| c * x).sum()
    }

    /// `x ← Ad x + Bd u`.
    pub fn propagate(&self, x: &mut [f64], u: f64) {
        let n = self.n;
        let mut next = [0.0; MAX_ORDER];
        for (i, v) in next.iter_mut().enumerate().take(n) {
            *v = (0..n).map(|j| self.ad[i * n + j] * x[j]).sum::<f64>() + self.bd[i] * u;
        }
        x.copy_from_slice(&next[..n]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn response(
        v: &Vestibular,
        channel: usize,
        input: impl Fn(f64) -> f64,
        dt: f64,
        n: usize,
    ) -> Vec<f64> {
        let signal: Vec<[f64; 6]> = (0..n)
            .map(|k| {
                let mut x = [0.0, 0.0, 9.81, 0.0, 0.0, 0.0];
                x[channel] += input(k as f64 * dt);
                x
            })
            .collect();
        v.perceive(&signal, dt, 9.81)
            .iter()
            .map(|p| p[channel])
            .collect()
    }

    /// Unit step response of `(a s + 1) / ((t1 s + 1)(t2 s + 1))`.
    fn lead_lag_step(a: f64, t1: f64, t2: f64, t: f64) -> f64 {
        1.0 - (t1 - a) / (t1 - t2) * (-t / t1).exp() - (t2 - a) / (t2 - t1) * (-t / t2).exp()
    }

    /// Unit step response of `K s² / ((t1 s + 1)(t2 s + 1)(t3 s + 1))`: the
    /// inverse transform of `K s / Π(t_i s + 1)`, by residues at the poles
    /// `p_i = −1/t_i`.
    fn canal_step(k: f64, t: [f64; 3], time: f64) -> f64 {
        let p = t.map(|ti| -1.0 / ti);
        let scale = k / (t[0] * t[1] * t[2]);
        (0..3)
            .map(|i| {
                let others: f64 = (0..3).filter(|&j| j != i).map(|j| p[i] - p[j]).product();
                scale * p[i] * (p[i] * time).exp() / others
            })
            .sum()
    }

    /// Otolith step responses on every axis equal the closed form at every
    /// sample, at 100, 20 and 4 Hz (exact discretisation): DC gain 0.4.
    #[test]
    fn otolith_step_matches_the_closed_form() {
        let v = Vestibular::reid_nahon();
        for dt in [0.01, 0.05, 0.25] {
            let n = (120.0 / dt) as usize;
            for axis in 0..3 {
                let y = response(&v, axis, |_| 1.0, dt, n);
                assert_eq!(y[0], 0.0);
                for (k, got) in y.iter().enumerate() {
                    let want = 0.4 * lead_lag_step(13.2, 5.33, 0.66, k as f64 * dt);
                    assert!(
                        (got - want).abs() < 1e-11,
                        "dt {dt} axis {axis} k {k}: {got} vs {want}"
                    );
                }
                assert!((y[n - 1] - 0.4).abs() < 1e-8);
            }
        }
    }

    /// Canal responses to a rate step equal the closed form; they decay to
    /// zero for a constant rate; in the band `1/T_L ≪ ω ≪ 1/T_S` the gain
    /// is 1 (a 1 rad/s sine: 0.96–0.99 in amplitude by the exact `|H|`).
    #[test]
    fn canal_step_constant_rate_and_band_gain() {
        let v = Vestibular::reid_nahon();
        for (axis, tau_l) in [(3, 6.1), (4, 5.3), (5, 10.2)] {
            for dt in [0.01, 0.05, 0.25] {
                let n = (400.0 / dt) as usize;
                let y = response(&v, axis, |_| 1.0, dt, n);
                for (k, got) in y.iter().enumerate() {
                    let want = canal_step(tau_l * 30.0, [30.0, tau_l, 0.1], k as f64 * dt);
                    assert!(
                        (got - want).abs() < 1e-11,
                        "axis {axis} dt {dt} k {k}: {got} vs {want}"
                    );
                }
                assert!(y[n - 1].abs() < 1e-5, "{}", y[n - 1]);
            }
            let dt = 0.01;
            let y = response(&v, axis, |t| t.sin(), dt, 20000);
            let amp = y[15000..].iter().fold(0.0f64, |m, x| m.max(x.abs()));
            let h = |w: f64| {
                let mag = |t: f64| (1.0 + (t * w).powi(2)).sqrt();
                tau_l * 30.0 * w * w / (mag(30.0) * mag(tau_l) * mag(0.1))
            };
            assert!(
                (amp - h(1.0)).abs() < 2e-3,
                "axis {axis}: {amp} vs {}",
                h(1.0)
            );
        }
    }

    #[test]
    fn rejects_invalid_parameters() {
        let v = Vestibular::reid_nahon();
        let mut o = *v.otolith();
        o[1].tau_s = 0.0;
        assert!(Vestibular::new(o, *v.canal()).is_err());
        let mut c = *v.canal();
        c[0].tau_a = f64::NAN;
        assert!(Vestibular::new(*v.otolith(), c).is_err());
        assert_eq!(Vestibular::new(*v.otolith(), *v.canal()), Ok(v));
    }
}
