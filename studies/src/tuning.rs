//! Tuning the washout as studies do: a derivative-free search of its
//! parameters that minimises the MPC's tracking objective on given drives,
//! subject to staying inside the workspace by its own filtering.
//!
//! *Objective* ([`tracking_cost`]): the tracking terms of the MPC's cost
//! ([`mpc::Weights`], per second) on the closed-loop run, with the errors
//! `e = y − y_ref` at the samples and their rates by first differences,
//!
//! ```text
//! J = 1/T Σ_k dt [ Σ_c w_f,c e_f,c² + Σ_c w_ω,c e_ω,c² + Σ_c w_ḟ,c ė_f,c² + Σ_c w_ω̇,c ė_ω,c²
//!                  + ρ Σ_a max(0, |e_ω,a| − ω_false) ]
//! ```
//!
//! (the DoF terms of the MPC, washout of positions, effort and jerk, are
//! its regularisers, not tracking, and are left out). Over several drives
//! `J` is the time-weighted mean.
//!
//! *Constraints*: no fallback, no limit violation, and on every drive,
//! DoF and quantity (position including between samples, velocity,
//! acceleration) a peak use `|x| / limit` of at most
//! [`TuningSettings::use_limit`] (95 %); with an xy-drive and a
//! [`TuningSettings::rail_use`] above 0, on every drive (or those of
//! [`TuningSettings::rail_use_drives`]) a peak position use of the rails
//! (the larger of their two axes) of at least that (a shortfall counts as
//! an excess); on the drives of [`TuningSettings::max_fx_ratio`], an f_x
//! RMSE of at most the given fraction of the reference's f_x RMS (what
//! sending nothing would give; the sustained cue of a braking, issue 21's
//! target). The *check drives* ([`TuningSettings::checks`], for
//! example a held corner or a long braking) must meet the same
//! constraints (not the rails' use) without entering `J`: a tuning that
//! renders the objective's drives well but runs into an end stop in a
//! sustained manoeuvre is not a washout a study would ship. The search minimises
//! `J + 10⁶ (Σ excess + fallbacks + violations)` and returns the best
//! evaluation that meets the constraints (else the least infeasible one,
//! reported as such).
//!
//! *Search*: Nelder–Mead (argmin) over the gains, break frequencies and
//! crossovers that the chain uses (with a hexapod, its translational gains
//! and high-pass frequencies per axis and the first-order break, the tilt
//! gain, low-pass frequency and acceleration limit and the rate high-pass
//! frequency; with an xy-drive, the rails' gains and high-pass frequencies
//! per axis and their break; the rotational gain and the yaw high-pass
//! frequency; the rails and yaw crossovers where the chain has both stages
//! of a split), each mapped from its range `[lo, hi]` to an unbounded
//! coordinate by `p = lo (hi/lo)^σ(x)` (`σ` logistic): translational,
//! rails' and rotational gains in `[0.01, 1]`, the tilt gain in `[0.5, 1]`,
//! high-pass frequencies in `[0.1, 20]` rad/s (the rails' in `[0.05, 20]`:
//! their stroke admits slower washouts), the tilt low-pass in
//! `[0.5, 20]` rad/s, breaks in `[0.005, 10]` rad/s, crossovers
//! in `[0.05, 20]` rad/s, the tilt-acceleration limit in `[1, 100]` °/s².
//! The tilt-rate limit stays at its value (the perception threshold, as in
//! studies), as do the damping and the tracking bandwidth. The first
//! simplex spans one unit of `x` around the start; when it converges
//! before the budget, it restarts with a 0.3-unit simplex around the best
//! point.
//!
//! Tilt coordination is part of the classical structure, so its range
//! keeps it on. Left free (gain from 0.01, low-pass from 0.1 rad/s), the
//! search switches it off: the objective prices the false cues of a tilt
//! that lags a lane change or a slalom above the sustained cue it gives in
//! braking (hexapod, global tuning: J 1231 with the tilt gain at 0.01
//! against 1244 with it in `[0.5, 1]`, where braking's f_x RMSE is 0.89 of
//! doing nothing instead of 0.98; docs/RESULTS.md).

use std::cell::RefCell;

use argmin::core::{CostFunction, Error as ArgminError, Executor};
use argmin::solver::neldermead::NelderMead;

use crate::integrator;
use crate::simulate::{simulate, Simulation};
use mpc::{Chain, Error, Settings, State};
use washout::{Layout, Washout, WashoutSettings, WashoutSettingsBuilder};

/// Weight of a constraint excess in the penalised objective (an excess of
/// 0.1 % of a range costs more than the objective of any run here).
const PENALTY: f64 = 1e6;

/// Parameters of [`tune_washout`]; build them with [`TuningSettings::builder`].
///
/// # Example
/// ```
/// use studies::TuningSettings;
/// let t = TuningSettings::builder().evaluations(200).build().unwrap();
/// assert_eq!((t.evaluations(), t.use_limit()), (200, 0.95));
/// assert!(TuningSettings::builder().use_limit(1.5).build().is_err());
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct TuningSettings {
    evaluations: usize,
    use_limit: f64,
    rail_use: f64,
    rail_use_drives: Option<Vec<usize>>,
    max_fx_ratio: Vec<(usize, f64)>,
    checks: Vec<Vec<[f64; 6]>>,
    objective: Settings,
}

impl Default for TuningSettings {
    fn default() -> Self {
        TuningSettingsBuilder::default()
            .build()
            .expect("the default tuning settings are valid")
    }
}

impl TuningSettings {
    /// A builder holding the defaults.
    pub fn builder() -> TuningSettingsBuilder {
        TuningSettingsBuilder::default()
    }
    /// Budget of objective evaluations (closed-loop runs over all drives).
    pub fn evaluations(&self) -> usize {
        self.evaluations
    }
    /// Largest allowed peak use of every range.
    pub fn use_limit(&self) -> f64 {
        self.use_limit
    }
    /// Smallest required peak position use of the rails on every drive
    /// (0: none), or on those of [`TuningSettings::rail_use_drives`].
    pub fn rail_use(&self) -> f64 {
        self.rail_use
    }
    /// The drives (indices into the objective's references) on which
    /// [`TuningSettings::rail_use`] is required; `None`: every drive.
    pub fn rail_use_drives(&self) -> Option<&[usize]> {
        self.rail_use_drives.as_deref()
    }
    /// Per drive (an index into the objective's references, then the
    /// check drives), the largest allowed f_x RMSE as a fraction of the
    /// RMS of the reference's f_x.
    pub fn max_fx_ratio(&self) -> &[(usize, f64)] {
        &self.max_fx_ratio
    }
    /// Drives that must meet the constraints but do not enter the
    /// objective (each run from the neutral state, at the start's step).
    pub fn checks(&self) -> &[Vec<[f64; 6]>] {
        &self.checks
    }
    /// The MPC settings whose weights and false-rotation penalty define the
    /// objective.
    pub fn objective(&self) -> &Settings {
        &self.objective
    }
}

/// Builder of [`TuningSettings`].
#[derive(Clone, Debug)]
pub struct TuningSettingsBuilder {
    inner: TuningSettings,
}

impl Default for TuningSettingsBuilder {
    fn default() -> Self {
        TuningSettingsBuilder {
            inner: TuningSettings {
                evaluations: 3000,
                use_limit: 0.95,
                rail_use: 0.0,
                rail_use_drives: None,
                max_fx_ratio: Vec::new(),
                checks: Vec::new(),
                objective: Settings::default(),
            },
        }
    }
}

impl TuningSettingsBuilder {
    /// Objective evaluations, `≥ 1`. Default `3000`.
    pub fn evaluations(mut self, n: usize) -> Self {
        self.inner.evaluations = n;
        self
    }
    /// Peak use of every range, `(0, 1]`. Default `0.95`.
    pub fn use_limit(mut self, fraction: f64) -> Self {
        self.inner.use_limit = fraction;
        self
    }
    /// Smallest peak position use of the rails on every drive, `[0, 1)`
    /// (used only with an xy-drive). Default `0`.
    pub fn rail_use(mut self, fraction: f64) -> Self {
        self.inner.rail_use = fraction;
        self
    }
    /// Require [`TuningSettingsBuilder::rail_use`] only on these drives
    /// (indices into the objective's references; an index past them is
    /// an error of [`tune_washout`]). Default: every drive.
    pub fn rail_use_drives(mut self, drives: Vec<usize>) -> Self {
        self.inner.rail_use_drives = Some(drives);
        self
    }
    /// Requires on drive `drive` (an index into the objective's
    /// references, then the check drives in the order added; past them an
    /// error of [`tune_washout`]) an f_x RMSE of at most `ratio` times the
    /// RMS of the reference's f_x, `ratio > 0` (a drive without f_x has
    /// nothing to meet). Default: none.
    pub fn max_fx_ratio(mut self, drive: usize, ratio: f64) -> Self {
        self.inner.max_fx_ratio.push((drive, ratio));
        self
    }
    /// Adds a check drive: the constraints must hold on it, `J` does not
    /// see it. Default: none.
    pub fn check(mut self, reference: Vec<[f64; 6]>) -> Self {
        self.inner.checks.push(reference);
        self
    }
    /// The MPC settings of the objective. Default [`Settings::default`].
    pub fn objective(mut self, settings: Settings) -> Self {
        self.inner.objective = settings;
        self
    }
    /// Validates and returns the settings.
    pub fn build(self) -> Result<TuningSettings, Error> {
        let s = self.inner;
        if s.evaluations == 0 {
            return Err(Error::InvalidSetting {
                field: "evaluations",
                value: 0.0,
                reason: "must be at least 1",
            });
        }
        if !(s.use_limit > 0.0 && s.use_limit <= 1.0) {
            return Err(Error::InvalidSetting {
                field: "use_limit",
                value: s.use_limit,
                reason: "must be in (0, 1]",
            });
        }
        if let Some(&(_, ratio)) = s.max_fx_ratio.iter().find(|(_, r)| r.is_nan() || *r <= 0.0) {
            return Err(Error::InvalidSetting {
                field: "max_fx_ratio",
                value: ratio,
                reason: "must be > 0",
            });
        }
        if !(s.rail_use >= 0.0 && s.rail_use < s.use_limit) {
            return Err(Error::InvalidSetting {
                field: "rail_use",
                value: s.rail_use,
                reason: "must be in [0, use_limit)",
            });
        }
        Ok(s)
    }
}

/// The outcome of [`tune_washout`].
#[derive(Clone, Debug, PartialEq)]
pub struct Tuning {
    /// The best parameters found (with the start's `dt`).
    pub settings: WashoutSettings,
    /// Their objective `J`.
    pub cost: f64,
    /// `J` of the start.
    pub initial_cost: f64,
    /// Peak use of the result over drives (check drives included), DoFs
    /// and quantities.
    pub peak_use: f64,
    /// With an xy-drive, the smallest of the rails' peak position use
    /// over the objective's drives (those of
    /// [`TuningSettings::rail_use_drives`] where given).
    pub rail_use: Option<f64>,
    /// Fallbacks of the result over all drives (check drives included).
    pub fallbacks: usize,
    /// Limit violations of the result over all drives (check drives
    /// included).
    pub limit_violations: usize,
    /// Whether the result satisfies every constraint.
    pub feasible: bool,
    /// Objective evaluations made.
    pub evaluations: usize,
}

/// The MPC's tracking objective `J` of a run, per second (see the module
/// docs), with the weights and false-rotation limit of `settings`.
///
/// # Example
/// ```
/// # use mpc::{Chain, Limits};
/// # struct Still(Limits);
/// # impl Chain for Still {
/// #     fn dof(&self) -> usize { 1 }
/// #     fn dof_names(&self) -> &[&str] { &["x"] }
/// #     fn limits(&self) -> &Limits { &self.0 }
/// #     fn jacobian_rows(&self) -> &[usize] { &[] }
/// #     fn jacobian_cols(&self) -> &[usize] { &[] }
/// #     fn eval(&self, _: &[f64], _: &[f64], _: &[f64], y: &mut [f64; 6]) { *y = [0.0, 0.0, 9.81, 0.0, 0.0, 0.0]; }
/// #     fn eval_with_jacobian(&self, q: &[f64], v: &[f64], a: &[f64], y: &mut [f64; 6], _: &mut [f64]) { self.eval(q, v, a, y); }
/// # }
/// # let limits = Limits { q_min: vec![-1.0], q_max: vec![1.0], qd_min: vec![-1.0], qd_max: vec![1.0], qdd_min: vec![-1.0], qdd_max: vec![1.0] };
/// use mpc::{Mpc, Settings, State};
/// use studies::{simulate, tracking_cost};
/// let chain = Still(limits);
/// let mut mpc = Mpc::new(&chain, Settings::default()).unwrap();
/// // A constant 1 m/s² that the still chain misses: w_f,x · 1² = 20 per second.
/// let reference = vec![[1.0, 0.0, 9.81, 0.0, 0.0, 0.0]; 50];
/// let run = simulate(&chain, &mut mpc, &reference, &State::neutral(1).unwrap());
/// assert!((tracking_cost(&run, &Settings::default()) - 20.0).abs() < 1e-9);
/// ```
pub fn tracking_cost(sim: &Simulation, settings: &Settings) -> f64 {
    let w = settings.weights();
    let out = w.tracking();
    let rate = w.error_rate();
    let dt = sim.dt();
    let mut total = 0.0;
    let mut previous: Option<[f64; 6]> = None;
    for r in sim.records() {
        let e: [f64; 6] = std::array::from_fn(|c| r.y[c] - r.y_ref[c]);
        let mut c = (0..6).map(|c| out[c] * e[c] * e[c]).sum::<f64>();
        if let Some(p) = previous {
            c += (0..6)
                .map(|c| rate[c] * ((e[c] - p[c]) / dt).powi(2))
                .sum::<f64>();
        }
        if let Some(limit) = settings.false_rotation_limit() {
            let excess: f64 = (3..6).map(|a| (e[a].abs() - limit).max(0.0)).sum();
            c += settings.false_rotation_penalty() * excess;
        }
        total += c;
        previous = Some(e);
    }
    total / sim.records().len().max(1) as f64
}

/// A tuned parameter.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Param {
    TranslationalGain(usize),
    HpFrequency(usize),
    HpBreak,
    RailGain(usize),
    RailFrequency(usize),
    RailBreak,
    RailCrossover,
    TiltGain,
    TiltFrequency,
    TiltAccelerationLimit,
    RotationGain,
    RateFrequency,
    YawFrequency,
    YawCrossover,
}

impl Param {
    fn get(self, s: &WashoutSettings) -> f64 {
        match self {
            Param::TranslationalGain(i) => s.translational_gain()[i],
            Param::HpFrequency(i) => s.hp_frequency()[i],
            Param::HpBreak => s.hp_break(),
            Param::RailGain(i) => s.rail_gain()[i],
            Param::RailFrequency(i) => s.rail_frequency()[i],
            Param::RailBreak => s.rail_break(),
            Param::RailCrossover => s.rail_crossover(),
            Param::TiltGain => s.tilt_gain(),
            Param::TiltFrequency => s.tilt_frequency(),
            Param::TiltAccelerationLimit => s.tilt_acceleration_limit(),
            Param::RotationGain => s.rotation_gain(),
            Param::RateFrequency => s.rate_frequency(),
            Param::YawFrequency => s.yaw_frequency(),
            Param::YawCrossover => s.yaw_crossover(),
        }
    }

    fn set(self, b: WashoutSettingsBuilder, s: &WashoutSettings, v: f64) -> WashoutSettingsBuilder {
        let with = |mut a: [f64; 3], i: usize| {
            a[i] = v;
            a
        };
        let with2 = |mut a: [f64; 2], i: usize| {
            a[i] = v;
            a
        };
        match self {
            Param::TranslationalGain(i) => b.translational_gain(with(s.translational_gain(), i)),
            Param::HpFrequency(i) => b.hp_frequency(with(s.hp_frequency(), i)),
            Param::HpBreak => b.hp_break(v),
            Param::RailGain(i) => b.rail_gain(with2(s.rail_gain(), i)),
            Param::RailFrequency(i) => b.rail_frequency(with2(s.rail_frequency(), i)),
            Param::RailBreak => b.rail_break(v),
            Param::RailCrossover => b.rail_crossover(v),
            Param::TiltGain => b.tilt_gain(v),
            Param::TiltFrequency => b.tilt_frequency(v),
            Param::TiltAccelerationLimit => b.tilt_acceleration_limit(v),
            Param::RotationGain => b.rotation_gain(v),
            Param::RateFrequency => b.rate_frequency(v),
            Param::YawFrequency => b.yaw_frequency(v),
            Param::YawCrossover => b.yaw_crossover(v),
        }
    }

    /// The search range `(lo, hi)`: gains up to 1 (no cue larger than the
    /// vehicle's), frequencies over the decades where washout filters
    /// live, the tilt-acceleration limit from 1 to 100 °/s²; tilt
    /// coordination kept on (gain from 0.5, low-pass from 0.5 rad/s, see
    /// the module docs).
    fn bounds(self) -> (f64, f64) {
        match self {
            Param::TranslationalGain(_) | Param::RailGain(_) | Param::RotationGain => (0.01, 1.0),
            Param::TiltGain => (0.5, 1.0),
            Param::HpFrequency(_) => (0.1, 20.0),
            Param::RailFrequency(_) => (0.05, 20.0),
            Param::TiltFrequency => (0.5, 20.0),
            Param::HpBreak | Param::RailBreak | Param::RateFrequency | Param::YawFrequency => {
                (0.005, 10.0)
            }
            Param::RailCrossover | Param::YawCrossover => (0.05, 20.0),
            Param::TiltAccelerationLimit => (1f64.to_radians(), 100f64.to_radians()),
        }
    }

    /// The parameter at search coordinate `x`: `lo (hi/lo)^σ(x)` with the
    /// logistic `σ`, so every `x` is inside the range.
    fn value(self, x: f64) -> f64 {
        let (lo, hi) = self.bounds();
        (lo.ln() + (hi / lo).ln() / (1.0 + (-x).exp())).exp()
    }

    /// The search coordinate of `value`, clamped to 5–95 % of the range
    /// (in `ln p`): at the logistic's tails a unit step of `x` barely moves
    /// `p` (from 0.1 % of the range, one unit reaches 0.3 %), so a start at
    /// a bound would keep the whole first simplex there. The start itself
    /// is evaluated as it is ([`tune_washout`] returns it unless the search
    /// finds better).
    fn coordinate(self, value: f64) -> f64 {
        let (lo, hi) = self.bounds();
        let u = ((value.ln() - lo.ln()) / (hi / lo).ln()).clamp(0.05, 0.95);
        (u / (1.0 - u)).ln()
    }

    /// The parameters a chain of `layout` uses.
    fn used_by(layout: &Layout) -> Vec<Param> {
        let (rails, yaw, hex) = (
            layout.rails.is_some(),
            layout.yaw_drive.is_some(),
            layout.hexapod.is_some(),
        );
        let mut p: Vec<Param> = Vec::new();
        if hex {
            p.extend((0..3).flat_map(|i| [Param::TranslationalGain(i), Param::HpFrequency(i)]));
            p.push(Param::HpBreak);
        }
        if rails {
            p.extend([
                Param::RailGain(0),
                Param::RailGain(1),
                Param::RailFrequency(0),
                Param::RailFrequency(1),
                Param::RailBreak,
            ]);
        }
        if rails && hex {
            p.push(Param::RailCrossover);
        }
        if hex {
            p.extend([
                Param::TiltGain,
                Param::TiltFrequency,
                Param::TiltAccelerationLimit,
                Param::RateFrequency,
            ]);
        }
        if hex || yaw {
            p.extend([Param::RotationGain, Param::YawFrequency]);
        }
        if hex && yaw {
            p.push(Param::YawCrossover);
        }
        p
    }
}

/// One evaluation of a parameter set on every drive.
#[derive(Clone, Copy, Debug)]
struct Evaluation {
    cost: f64,
    peak_use: f64,
    rail_use: Option<f64>,
    excess: f64,
    fallbacks: usize,
    violations: usize,
}

impl Evaluation {
    fn penalised(&self) -> f64 {
        self.cost + PENALTY * (self.excess + (self.fallbacks + self.violations) as f64)
    }
    fn feasible(&self) -> bool {
        self.excess == 0.0 && self.fallbacks == 0 && self.violations == 0
    }
}

/// The search's record.
#[derive(Clone, Debug)]
struct Best {
    evaluations: usize,
    /// Lowest penalised objective and its coordinates.
    value: f64,
    x: Vec<f64>,
    /// Coordinates and evaluation of the best point that meets the
    /// constraints.
    feasible: Option<(Vec<f64>, Evaluation)>,
}

/// What the search needs: the chain, the drives and the constraints.
struct Problem<'a> {
    plant: &'a dyn Chain,
    layout: &'a Layout,
    references: &'a [&'a [[f64; 6]]],
    start: WashoutSettings,
    params: Vec<Param>,
    /// The rails' DoF indices.
    rails: Vec<usize>,
    tuning: &'a TuningSettings,
    /// Evaluations made, the best penalised value and its point, and the
    /// best feasible point with its evaluation.
    best: RefCell<Best>,
    progress: RefCell<&'a mut dyn FnMut(usize, f64)>,
}

impl Problem<'_> {
    fn settings(&self, x: &[f64]) -> Result<WashoutSettings, Error> {
        let mut b = self.start.to_builder();
        for (p, v) in self.params.iter().zip(x) {
            let current = b.clone().build()?;
            b = p.set(b, &current, p.value(*v));
        }
        b.build()
    }

    fn evaluate(&self, settings: &WashoutSettings) -> Result<Evaluation, Error> {
        let limits = self.plant.limits();
        let (mut integral, mut duration) = (0.0, 0.0);
        let mut e = Evaluation {
            cost: 0.0,
            peak_use: 0.0,
            rail_use: None,
            excess: 0.0,
            fallbacks: 0,
            violations: 0,
        };
        let initial = State::neutral(self.plant.dof())?;
        // The objective's drives, then the check drives.
        let drives = self
            .references
            .iter()
            .map(|r| (*r, true))
            .chain(self.tuning.checks().iter().map(|c| (c.as_slice(), false)));
        for (k, (reference, in_objective)) in drives.enumerate() {
            let mut washout = Washout::new(self.plant, self.layout, settings.clone())?;
            let sim = simulate(self.plant, &mut washout, reference, &initial);
            if in_objective {
                let t = sim.records().len() as f64 * sim.dt();
                integral += tracking_cost(&sim, self.tuning.objective()) * t;
                duration += t;
            }
            let dt = sim.dt();
            let mut peak = vec![[0.0f64; 3]; self.plant.dof()];
            for r in sim.records() {
                e.fallbacks += usize::from(r.status.is_fallback());
                for (i, p) in peak.iter_mut().enumerate() {
                    let use_of = |x: f64, lo: f64, hi: f64| if x >= 0.0 { x / hi } else { x / lo };
                    let (q_lo, q_hi) = integrator::position_range(r.q[i], r.qd[i], r.qdd[i], dt);
                    let (_, qd1) = integrator::step(r.q[i], r.qd[i], r.qdd[i], dt);
                    let uses = [
                        use_of(q_hi, limits.q_min[i], limits.q_max[i]).max(use_of(
                            q_lo,
                            limits.q_min[i],
                            limits.q_max[i],
                        )),
                        use_of(qd1, limits.qd_min[i], limits.qd_max[i]),
                        use_of(r.qdd[i], limits.qdd_min[i], limits.qdd_max[i]),
                    ];
                    for (k, u) in uses.into_iter().enumerate() {
                        p[k] = p[k].max(u);
                        e.violations += usize::from(u > 1.0);
                    }
                }
            }
            // With a hexapod geometry the legs are ranges too: stroke
            // (over each step) and speed.
            if let (Some(l), Some(steps)) = (sim.leg_limits(), sim.legs()) {
                let mut legs = [0.0f64; 3];
                for s in steps {
                    for (stroke, fastest) in s.stroke_use(l).into_iter().zip(s.fastest) {
                        let speed = fastest / l.velocity_max;
                        for u in [stroke, speed] {
                            e.violations += usize::from(u.is_nan() || u > 1.0);
                        }
                        legs[0] = legs[0].max(stroke);
                        legs[1] = legs[1].max(speed);
                    }
                }
                peak.push(legs);
            }
            for &(_, ratio) in self.tuning.max_fx_ratio().iter().filter(|(d, _)| *d == k) {
                let (mut error, mut cue) = (0.0, 0.0);
                for r in sim.records() {
                    error += (r.y[0] - r.y_ref[0]).powi(2);
                    cue += r.y_ref[0] * r.y_ref[0];
                }
                if cue > 0.0 {
                    e.excess += ((error / cue).sqrt() - ratio).max(0.0);
                }
            }
            let rail_use_required = in_objective
                && self
                    .tuning
                    .rail_use_drives()
                    .is_none_or(|drives| drives.contains(&k));
            if !self.rails.is_empty() && rail_use_required {
                let used = self.rails.iter().map(|&i| peak[i][0]).fold(0.0, f64::max);
                e.rail_use = Some(e.rail_use.map_or(used, |u| u.min(used)));
                e.excess += (self.tuning.rail_use() - used).max(0.0);
            }
            for p in &peak {
                for &u in p {
                    e.peak_use = e.peak_use.max(u);
                    e.excess += (u - self.tuning.use_limit()).max(0.0);
                }
            }
        }
        e.cost = integral / duration.max(f64::MIN_POSITIVE);
        Ok(e)
    }
}

impl CostFunction for Problem<'_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, x: &Self::Param) -> Result<f64, ArgminError> {
        let e = self.evaluate(&self.settings(x)?)?;
        let value = e.penalised();
        let mut best = self.best.borrow_mut();
        best.evaluations += 1;
        if value < best.value {
            (best.value, best.x) = (value, x.clone());
        }
        if e.feasible() && best.feasible.as_ref().is_none_or(|(_, f)| e.cost < f.cost) {
            best.feasible = Some((x.clone(), e));
        }
        (self.progress.borrow_mut())(best.evaluations, best.value);
        Ok(value)
    }
}

/// Tunes the washout of `plant` with the DoF roles of `layout` on the
/// `references` (each run from the neutral state), starting from `start`
/// (each tuned parameter clamped into its search range),
/// within the budget and constraints of `tuning` (see the module docs);
/// `progress(evaluations, best)` is called after every evaluation.
///
/// # Example
/// ```
/// use kinematics_gen::{Preset, Variant};
/// use washout::WashoutSettings;
/// use studies::{tune_washout, Scenario, TuningSettings};
/// let layout = Preset::Hexapod.chain().layout().unwrap();
/// let plant = presets::chain(Preset::Hexapod.name(), Variant::Exact.name()).expect("a generated preset");
/// let corner = Scenario::Corner.reference(0.05).unwrap();
/// let budget = TuningSettings::builder().evaluations(40).build().unwrap();
/// let t = tune_washout(plant, &layout, &[corner.samples()], &WashoutSettings::default(), &budget, &mut |_, _| {})
///     .unwrap();
/// assert!(t.cost <= t.initial_cost);
/// ```
pub fn tune_washout(
    plant: &dyn Chain,
    layout: &Layout,
    references: &[&[[f64; 6]]],
    start: &WashoutSettings,
    tuning: &TuningSettings,
    progress: &mut dyn FnMut(usize, f64),
) -> Result<Tuning, Error> {
    if let Some(&k) = tuning
        .rail_use_drives()
        .and_then(|d| d.iter().find(|&&k| k >= references.len()))
    {
        return Err(Error::InvalidSetting {
            field: "rail_use_drives",
            value: k as f64,
            reason: "must index a drive of the objective",
        });
    }
    let drives = references.len() + tuning.checks().len();
    if let Some(&(k, _)) = tuning.max_fx_ratio().iter().find(|(k, _)| *k >= drives) {
        return Err(Error::InvalidSetting {
            field: "max_fx_ratio",
            value: k as f64,
            reason: "must index a drive (the objective's, then the checks)",
        });
    }
    let params = Param::used_by(layout);
    // A start outside the search ranges (a table tuned with other bounds)
    // is moved to the nearest point inside, so the result is inside them.
    let mut inside = start.to_builder();
    for p in &params {
        let (lo, hi) = p.bounds();
        let current = inside.clone().build()?;
        inside = p.set(inside, &current, p.get(&current).clamp(lo, hi));
    }
    let start = &inside.build()?;
    let x0: Vec<f64> = params.iter().map(|p| p.coordinate(p.get(start))).collect();
    let problem = Problem {
        plant,
        layout,
        references,
        start: start.clone(),
        params,
        rails: layout.rails.map_or_else(Vec::new, Vec::from),
        tuning,
        best: RefCell::new(Best {
            evaluations: 0,
            value: f64::INFINITY,
            x: x0.clone(),
            feasible: None,
        }),
        progress: RefCell::new(progress),
    };
    let initial = problem.evaluate(start)?;
    let n = x0.len();
    let mut spread = 1.0;
    let mut problem = problem;
    loop {
        let (done, centre) = {
            let b = problem.best.borrow();
            let centre = b.feasible.as_ref().map_or(&b.x, |(x, _)| x);
            (b.evaluations, centre.clone())
        };
        let remaining = tuning.evaluations().saturating_sub(done);
        if remaining <= n + 1 {
            break;
        }
        let simplex: Vec<Vec<f64>> = std::iter::once(centre.clone())
            .chain((0..n).map(|i| {
                let mut x = centre.clone();
                x[i] += spread;
                x
            }))
            .collect();
        let solver = NelderMead::new(simplex)
            .with_sd_tolerance(1e-6)
            .map_err(|e| Error::Optimizer(e.to_string()))?;
        // The simplex costs n + 1 evaluations, an iteration one or two
        // (n + 1 when it shrinks): the budget is kept to within one
        // iteration.
        let iterations = ((remaining - n - 1) / 2).max(1) as u64;
        let result = Executor::new(problem, solver)
            .configure(|s| s.max_iters(iterations))
            .run()
            .map_err(|e| Error::Optimizer(e.to_string()))?;
        problem = result
            .problem
            .problem
            .expect("argmin hands the problem back");
        spread = 0.3;
    }
    let best = problem.best.borrow().clone();
    let (settings, e) = match best.feasible {
        Some((x, e)) if !initial.feasible() || e.cost < initial.cost => (problem.settings(&x)?, e),
        Some(_) => (start.clone(), initial),
        None if initial.feasible() => (start.clone(), initial),
        None => (
            problem.settings(&best.x)?,
            problem.evaluate(&problem.settings(&best.x)?)?,
        ),
    };
    let evaluations = best.evaluations;
    Ok(Tuning {
        cost: e.cost,
        initial_cost: initial.cost,
        peak_use: e.peak_use,
        rail_use: e.rail_use,
        fallbacks: e.fallbacks,
        limit_violations: e.violations,
        feasible: e.feasible(),
        evaluations,
        settings,
    })
}
