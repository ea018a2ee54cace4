//! Cueing, smoothness and timing metrics of a closed-loop run.

use std::time::Duration;

use crate::integrator;
use crate::observer::LegStep;
use crate::perceived::Perceived;
use crate::simulate::Simulation;
use crate::smoothness::Smoothness;
use crate::stats::{pearson, percentile};
use mpc::{Error, FallbackReason, LegLimits, Limits, Perception, Status};

/// Parameters of the [`Metrics`] computation; build them with
/// [`MetricsSettings::builder`].
///
/// # Example
///
/// ```
/// use studies::MetricsSettings;
/// let m = MetricsSettings::builder().false_rotation_threshold(2f64.to_radians()).build().unwrap();
/// assert_eq!(m.deadline(), None);
/// assert!(MetricsSettings::builder().false_rotation_threshold(-1.0).build().is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MetricsSettings {
    false_rotation_threshold: f64,
    deadline: Option<Duration>,
    perception: Perception,
}

impl Default for MetricsSettings {
    fn default() -> Self {
        MetricsSettingsBuilder::default()
            .build()
            .expect("the default metrics settings are valid")
    }
}

impl MetricsSettings {
    /// A builder holding the defaults.
    pub fn builder() -> MetricsSettingsBuilder {
        MetricsSettingsBuilder::default()
    }
    /// Rate error `|ω − ω_ref|` above which a sample counts as false
    /// rotation, rad/s.
    pub fn false_rotation_threshold(&self) -> f64 {
        self.false_rotation_threshold
    }
    /// Step deadline, or `None` for the run's step `dt`.
    pub fn deadline(&self) -> Option<Duration> {
        self.deadline
    }
    /// Vestibular models and thresholds of [`Metrics::perceived`].
    pub fn perception(&self) -> &Perception {
        &self.perception
    }
}

/// Builder of [`MetricsSettings`]; [`MetricsSettingsBuilder::build`]
/// validates.
#[derive(Clone, Debug)]
pub struct MetricsSettingsBuilder {
    inner: MetricsSettings,
}

impl Default for MetricsSettingsBuilder {
    fn default() -> Self {
        MetricsSettingsBuilder {
            inner: MetricsSettings {
                false_rotation_threshold: mpc::perception::ROTATION_RATE,
                deadline: None,
                perception: Perception::default(),
            },
        }
    }
}

impl MetricsSettingsBuilder {
    /// False-rotation threshold in rad/s, finite and `≥ 0`. Default 3 °/s,
    /// the tilt-rate perception threshold (Groen and Bles 2004).
    pub fn false_rotation_threshold(mut self, rad_per_s: f64) -> Self {
        self.inner.false_rotation_threshold = rad_per_s;
        self
    }
    /// Step deadline (`> 0`), or `None` for the step `dt`: pass the MPC's
    /// [`mpc::Settings::deadline`]. Default `None`.
    pub fn deadline(mut self, deadline: Option<Duration>) -> Self {
        self.inner.deadline = deadline;
        self
    }
    /// Vestibular models, thresholds and scale factor of the perceived
    /// metrics. Default [`Perception::default`] (Reid and Nahon's models
    /// and thresholds, factor 2).
    pub fn perception(mut self, perception: Perception) -> Self {
        self.inner.perception = perception;
        self
    }
    /// The validated settings.
    pub fn build(self) -> Result<MetricsSettings, Error> {
        let s = self.inner;
        if !(s.false_rotation_threshold.is_finite() && s.false_rotation_threshold >= 0.0) {
            return Err(Error::InvalidSetting {
                field: "false_rotation_threshold",
                value: s.false_rotation_threshold,
                reason: "must be finite and >= 0",
            });
        }
        if s.deadline == Some(Duration::ZERO) {
            return Err(Error::InvalidSetting {
                field: "deadline",
                value: 0.0,
                reason: "must be > 0 (or None for the step dt)",
            });
        }
        Ok(s)
    }
}

/// Names of the six legs in the order of [`Metrics::max_leg_use`] and
/// [`crate::LegStep`] (leg `i` joins base joint `i` to platform joint `i`).
///
/// # Example
/// ```
/// assert_eq!(studies::LEG_NAMES[0], "leg_1");
/// ```
pub const LEG_NAMES: [&str; 6] = ["leg_1", "leg_2", "leg_3", "leg_4", "leg_5", "leg_6"];

/// Metrics of a [`Simulation`]. Channels are `[f_x, f_y, f_z, ω_x, ω_y, ω_z]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Metrics {
    /// Root-mean-square error of achieved minus reference outputs.
    pub rmse: [f64; 6],
    /// Pearson correlation of achieved and reference outputs (NaN when
    /// either is constant).
    pub correlation: [f64; 6],
    /// Per DoF, the largest `|q| / limit` over the run, including the
    /// extremes between samples (`limit` = `q_max` for `q ≥ 0`, else
    /// `−q_min`); `≤ 1` means inside the workspace.
    pub workspace_use: Vec<f64>,
    /// Per leg `leg_1 … leg_6` ([`LEG_NAMES`]), with a hexapod geometry:
    /// the largest `|l − l_mid| / s` over the run, including between
    /// samples (16 points per step), with `l_mid` the middle and `s` the
    /// half of the stroke; `≤ 1` means inside the stroke.
    pub max_leg_use: Option<[f64; 6]>,
    /// Number of (step, DoF or leg, quantity) triples outside a limit:
    /// position on the continuous step trajectory (not for a DoF whose box
    /// is no limit, [`mpc::HexapodLimits::Legs`]), velocity at the step's
    /// end, commanded acceleration; with a hexapod geometry, leg length and
    /// leg speed over the step (16 points). Leg accelerations are soft
    /// limits of the QP, not counted.
    pub limit_violations: usize,
    /// Steps whose status is a fallback.
    pub fallbacks: usize,
    /// Steps that fell back because Clarabel did not solve the QP
    /// ([`FallbackReason::SolverFailed`]).
    pub solver_failures: usize,
    /// Content above 3 Hz and jerk.
    pub smoothness: Smoothness,
    /// Steps that missed their deadline, each counted once: the
    /// controller's wall time exceeded the deadline
    /// ([`MetricsSettings::deadline`], by default the step `dt`), or the
    /// step fell back with [`FallbackReason::DeadlineMiss`].
    pub deadline_misses: usize,
    /// Per axis x, y, z, seconds of false rotation: the number of steps with
    /// `|ω − ω_ref|` above [`MetricsSettings::false_rotation_threshold`],
    /// times `dt`.
    pub false_rotation_s: [f64; 3],
    /// The cues as the driver perceives them, vehicle against simulator
    /// ([`MetricsSettings::perception`]).
    pub perceived: Perceived,
    /// Mean solver iterations per step (interior-point or ADMM).
    pub solver_iterations_mean: f64,
    /// Median solver iterations per step (nearest rank).
    pub solver_iterations_p50: u32,
    /// 99th-percentile solver iterations per step (nearest rank).
    pub solver_iterations_p99: u32,
    /// Median step time (nearest rank, [`crate::percentile`]).
    pub step_time_p50: Duration,
    /// 99th-percentile step time (nearest rank).
    pub step_time_p99: Duration,
    /// Longest step time.
    pub step_time_max: Duration,
}

impl Metrics {
    pub(crate) fn new(sim: &Simulation, settings: &MetricsSettings) -> Self {
        let records = sim.records();
        let limits = sim.limits();
        let dt = sim.dt();
        let steps = records.len().max(1) as f64;
        let mut rmse = [0.0; 6];
        let mut correlation = [0.0; 6];
        for c in 0..6 {
            let (a, r): (Vec<f64>, Vec<f64>) = records.iter().map(|s| (s.y[c], s.y_ref[c])).unzip();
            rmse[c] = (a.iter().zip(&r).map(|(x, y)| (x - y).powi(2)).sum::<f64>() / steps).sqrt();
            correlation[c] = pearson(&a, &r);
        }
        let mut workspace_use = vec![0.0f64; limits.q_max.len()];
        let mut limit_violations = 0;
        for s in records {
            for (i, used) in workspace_use.iter_mut().enumerate() {
                let (lo, hi) = integrator::position_range(s.q[i], s.qd[i], s.qdd[i], dt);
                *used = used.max(hi / limits.q_max[i]).max(lo / limits.q_min[i]);
            }
            limit_violations += violations(limits, sim.boxed(), &s.q, &s.qd, &s.qdd, dt);
        }
        let max_leg_use = sim.leg_limits().zip(sim.legs()).map(|(l, steps)| {
            let mut used = [0.0f64; 6];
            for step in steps {
                limit_violations += leg_violations(l, step);
                for (u, s) in used.iter_mut().zip(step.stroke_use(l)) {
                    *u = u.max(s);
                }
            }
            used
        });
        let mut times: Vec<Duration> = records.iter().map(|s| s.step_time).collect();
        times.sort_unstable();
        let rank = |p: f64| percentile(&times, p).unwrap_or_default();
        let mut iterations: Vec<u32> = records.iter().map(|s| s.solver_iterations).collect();
        iterations.sort_unstable();
        let iterations_rank = |p: f64| percentile(&iterations, p).unwrap_or_default();
        let deadline = mpc::step_deadline(settings.deadline, dt);
        Metrics {
            rmse,
            correlation,
            workspace_use,
            max_leg_use,
            limit_violations,
            fallbacks: records.iter().filter(|s| s.status.is_fallback()).count(),
            solver_failures: records.iter().filter(|s| solver_failed(s.status)).count(),
            smoothness: Smoothness::new(records, dt, limits.q_max.len()),
            deadline_misses: records
                .iter()
                .filter(|r| missed(r.step_time, r.status, deadline))
                .count(),
            false_rotation_s: std::array::from_fn(|axis| {
                let above = records
                    .iter()
                    .filter(|r| {
                        (r.y[3 + axis] - r.y_ref[3 + axis]).abs()
                            > settings.false_rotation_threshold
                    })
                    .count();
                above as f64 * dt
            }),
            perceived: {
                let y: Vec<[f64; 6]> = records.iter().map(|r| r.y).collect();
                let y_ref: Vec<[f64; 6]> = records.iter().map(|r| r.y_ref).collect();
                Perceived::new(&settings.perception, &y, &y_ref, dt)
            },
            solver_iterations_mean: records
                .iter()
                .map(|s| f64::from(s.solver_iterations))
                .sum::<f64>()
                / steps,
            solver_iterations_p50: iterations_rank(0.5),
            solver_iterations_p99: iterations_rank(0.99),
            step_time_p50: rank(0.5),
            step_time_p99: rank(0.99),
            step_time_max: times.last().copied().unwrap_or_default(),
        }
    }
}

/// Whether a step of `step_time` with `status` missed `deadline` (by wall
/// time or by its fallback).
pub(crate) fn missed(step_time: Duration, status: Status, deadline: Duration) -> bool {
    step_time > deadline
        || matches!(
            status,
            Status::Fallback {
                reason: FallbackReason::DeadlineMiss,
                ..
            }
        )
}

/// Whether a step fell back because Clarabel did not solve its QP.
pub(crate) fn solver_failed(status: Status) -> bool {
    matches!(
        status,
        Status::Fallback {
            reason: FallbackReason::SolverFailed(_),
            ..
        }
    )
}

/// Leg violations of one step: per leg, its length outside the stroke or
/// its speed above the limit somewhere on the step.
pub(crate) fn leg_violations(limits: &LegLimits, step: &LegStep) -> usize {
    (0..6)
        .map(|leg| {
            usize::from(
                !(step.shortest[leg] >= limits.length_min
                    && step.longest[leg] <= limits.length_max),
            ) + usize::from(step.fastest[leg].is_nan() || step.fastest[leg] > limits.velocity_max)
        })
        .sum()
}

/// Limit violations of one step from `(q, qd)` under `qdd` held for `dt`:
/// per DoF, the position on the continuous trajectory (where `boxed`),
/// the velocity at the step's end and the acceleration, each outside its
/// limit.
pub(crate) fn violations(
    limits: &Limits,
    boxed: &[bool],
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    dt: f64,
) -> usize {
    (0..q.len())
        .map(|i| {
            let (lo, hi) = integrator::position_range(q[i], qd[i], qdd[i], dt);
            let (_, qd1) = integrator::step(q[i], qd[i], qdd[i], dt);
            usize::from(boxed[i] && (lo < limits.q_min[i] || hi > limits.q_max[i]))
                + usize::from(qd1 < limits.qd_min[i] || qd1 > limits.qd_max[i])
                + usize::from(!(qdd[i] >= limits.qdd_min[i] && qdd[i] <= limits.qdd_max[i]))
        })
        .sum()
}

impl Simulation {
    /// Cueing, smoothness and timing metrics of the run, with the default
    /// [`MetricsSettings`] (false rotation above 3 °/s, deadline `dt`).
    pub fn metrics(&self) -> Metrics {
        self.metrics_with(&MetricsSettings::default())
    }
    /// [`Simulation::metrics`] with the given parameters.
    pub fn metrics_with(&self, settings: &MetricsSettings) -> Metrics {
        Metrics::new(self, settings)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::simulate::Record;
    use mpc::{FallbackAction, State};

    /// A one-DoF run at `dt` of `(step time in µs, status, ω error)` rows.
    fn run(dt: f64, rows: &[(u64, Status, [f64; 3])]) -> Simulation {
        let one = |v: f64| vec![v];
        Simulation::from_parts(
            dt,
            Limits {
                q_min: one(-1.0),
                q_max: one(1.0),
                qd_min: one(-1.0),
                qd_max: one(1.0),
                qdd_min: one(-1.0),
                qdd_max: one(1.0),
            },
            rows.iter()
                .map(|&(us, status, err)| {
                    let y_ref = [0.0, 0.0, 9.81, 0.1, -0.2, 0.3];
                    let mut y = y_ref;
                    for a in 0..3 {
                        y[3 + a] += err[a];
                    }
                    Record {
                        q: one(0.0),
                        qd: one(0.0),
                        qdd: one(0.0),
                        y,
                        y_ref,
                        step_time: Duration::from_micros(us),
                        status,
                        solver_iterations: 1,
                    }
                })
                .collect(),
            State::neutral(1).unwrap(),
        )
    }

    const MISS: Status = Status::Fallback {
        reason: FallbackReason::DeadlineMiss,
        action: FallbackAction::PreviousPlan,
    };
    const UNSAFE: Status = Status::Fallback {
        reason: FallbackReason::UnsafeCommand,
        action: FallbackAction::Brake,
    };

    /// Over-time steps and deadline fallbacks are counted, a step that is
    /// both only once; the deadline is `dt` unless one is given.
    #[test]
    fn deadline_misses_on_hand_made_records() {
        let ok = Status::Solved;
        let sim = run(
            0.01,
            &[
                (9_000, ok, [0.0; 3]),
                (10_000, ok, [0.0; 3]),     // exactly on time
                (10_001, ok, [0.0; 3]),     // late
                (2_000, MISS, [0.0; 3]),    // fell back for the deadline
                (15_000, MISS, [0.0; 3]),   // both: once
                (30_000, UNSAFE, [0.0; 3]), // late, other fallback
            ],
        );
        assert_eq!(sim.metrics().deadline_misses, 4);
        let tight = MetricsSettings::builder()
            .deadline(Some(Duration::from_micros(5_000)))
            .build()
            .unwrap();
        assert_eq!(sim.metrics_with(&tight).deadline_misses, 6);
        let loose = MetricsSettings::builder()
            .deadline(Some(Duration::from_micros(20_000)))
            .build()
            .unwrap();
        assert_eq!(sim.metrics_with(&loose).deadline_misses, 3);
    }

    /// Seconds above the threshold per axis, by `|ω − ω_ref|` (either sign,
    /// strictly above), at the default 3 °/s and at a given threshold.
    #[test]
    fn false_rotation_seconds_on_a_hand_made_signal() {
        let th = 3f64.to_radians();
        let ok = Status::Solved;
        let sim = run(
            0.05,
            &[
                (0, ok, [0.0, 0.0, 0.0]),
                (0, ok, [1.5 * th, -1.5 * th, 0.5 * th]),
                (0, ok, [1.5 * th, 0.0, -0.9 * th]),
                (0, ok, [-1.5 * th, 0.0, 0.0]),
                (0, ok, [0.0, 2.0 * th, 0.0]),
            ],
        );
        let s = sim.metrics().false_rotation_s;
        for (got, want) in s.iter().zip([0.15, 0.1, 0.0]) {
            assert!((got - want).abs() < 1e-12, "{s:?}");
        }
        let low = MetricsSettings::builder()
            .false_rotation_threshold(0.4 * th)
            .build()
            .unwrap();
        let s = sim.metrics_with(&low).false_rotation_s;
        for (got, want) in s.iter().zip([0.15, 0.1, 0.1]) {
            assert!((got - want).abs() < 1e-12, "{s:?}");
        }
    }

    #[test]
    fn invalid_metrics_settings() {
        for bad in [f64::NAN, -0.1, f64::INFINITY] {
            assert!(MetricsSettings::builder()
                .false_rotation_threshold(bad)
                .build()
                .is_err());
        }
        assert!(MetricsSettings::builder()
            .deadline(Some(Duration::ZERO))
            .build()
            .is_err());
    }
}
