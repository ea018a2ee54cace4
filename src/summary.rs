//! The JSON shapes in which the command line (`--json`) and the Python
//! package report a closed-loop run: one definition for every door.

use std::collections::BTreeMap;
use std::time::Duration;

use crate::cue::RunSettings;
use mpc::{Preview, Settings};
use serde::Serialize;
use studies::{Metrics, Reference, Simulation};

/// Rate axes, in the order of [`Metrics::false_rotation_s`].
pub const RATE_AXES: [&str; 3] = [
    Reference::CHANNELS[3],
    Reference::CHANNELS[4],
    Reference::CHANNELS[5],
];

/// A duration in µs.
pub fn micros(d: Duration) -> f64 {
    d.as_secs_f64() * 1e6
}

/// `"smoothness"`: [`studies::Smoothness`] with the jerk keyed by DoF name
/// (NaN, e.g. at `dt ≥ 1/6 s`, is written as `null`).
#[derive(Clone, Debug, Serialize)]
pub struct SmoothnessJson {
    /// [`studies::Smoothness::f_hf`], m/s².
    pub f_hf: f64,
    /// [`studies::Smoothness::omega_hf`], rad/s.
    pub omega_hf: f64,
    /// [`studies::Smoothness::f_hf_reference`], m/s².
    pub f_hf_reference: f64,
    /// [`studies::Smoothness::omega_hf_reference`], rad/s.
    pub omega_hf_reference: f64,
    /// [`studies::Smoothness::jerk_rms`] by DoF name, m/s³ or rad/s³.
    pub jerk_rms: BTreeMap<String, f64>,
}

/// `"perceived"`: [`studies::Perceived`] keyed by channel (a NaN correlation
/// is written as `null`).
#[derive(Clone, Debug, Serialize)]
pub struct PerceivedJson {
    /// [`studies::Perceived::rmse`].
    pub rmse: BTreeMap<&'static str, f64>,
    /// [`studies::Perceived::correlation`].
    pub correlation: BTreeMap<&'static str, Option<f64>>,
    /// [`studies::Perceived::false_cue_s`], s.
    pub false_cue_s: BTreeMap<&'static str, f64>,
    /// [`studies::Perceived::missing_cue_s`], s.
    pub missing_cue_s: BTreeMap<&'static str, f64>,
    /// [`studies::Perceived::scaled_cue_s`], s.
    pub scaled_cue_s: BTreeMap<&'static str, f64>,
}

impl PerceivedJson {
    fn new(p: &studies::Perceived) -> Self {
        let by = |v: [f64; 6]| Reference::CHANNELS.into_iter().zip(v).collect();
        PerceivedJson {
            rmse: by(p.rmse),
            correlation: Reference::CHANNELS
                .into_iter()
                .zip(p.correlation.map(|c| c.is_finite().then_some(c)))
                .collect(),
            false_cue_s: by(p.false_cue_s),
            missing_cue_s: by(p.missing_cue_s),
            scaled_cue_s: by(p.scaled_cue_s),
        }
    }
}

/// The smoothness, deadline-miss, false-rotation and perceived-motion
/// fields that `cue`, `compare cueing` and `bench` all report, flattened
/// into each JSON object that reports a run.
#[derive(Clone, Debug, Serialize)]
pub struct QualityJson {
    /// Content above 3 Hz and jerk.
    pub smoothness: SmoothnessJson,
    /// [`Metrics::deadline_misses`].
    pub deadline_misses: usize,
    /// [`Metrics::false_rotation_s`] by axis name.
    pub false_rotation_s: BTreeMap<&'static str, f64>,
    /// [`Metrics::perceived`].
    pub perceived: PerceivedJson,
}

impl QualityJson {
    /// The fields of `m`, a run on a chain with DoFs `dof_names`.
    pub fn new<S: AsRef<str>>(m: &Metrics, dof_names: &[S]) -> Self {
        let s = &m.smoothness;
        QualityJson {
            smoothness: SmoothnessJson {
                f_hf: s.f_hf,
                omega_hf: s.omega_hf,
                f_hf_reference: s.f_hf_reference,
                omega_hf_reference: s.omega_hf_reference,
                jerk_rms: dof_names
                    .iter()
                    .map(|n| n.as_ref().to_owned())
                    .zip(s.jerk_rms.iter().copied())
                    .collect(),
            },
            deadline_misses: m.deadline_misses,
            false_rotation_s: RATE_AXES.into_iter().zip(m.false_rotation_s).collect(),
            perceived: PerceivedJson::new(&m.perceived),
        }
    }
}

/// `"solver"` of a run: iterations and step times.
#[derive(Clone, Debug, Serialize)]
pub struct SolverJson {
    /// The QP solver of the settings ([`mpc::Solver`]: `clarabel` or
    /// `riccati`).
    pub name: &'static str,
    /// [`Metrics::solver_iterations_mean`].
    pub iterations_mean: f64,
    /// Median step time, µs.
    pub step_us_p50: f64,
    /// 99th-percentile step time, µs.
    pub step_us_p99: f64,
    /// Longest step, µs.
    pub step_us_max: f64,
    /// [`Metrics::solver_failures`].
    pub failures: usize,
}

/// The summary of one closed-loop run: the object `cuegen cue --json`
/// prints and `cuegen.cue(...)["summary"]` holds (a contract: fields are
/// only ever added).
#[derive(Clone, Debug, Serialize)]
pub struct CueSummary {
    /// The cueing mode (`rti`).
    pub mode: &'static str,
    /// The chain's name.
    pub preset: String,
    /// The scenario or reference file.
    pub scenario: String,
    /// Controller steps.
    pub steps: usize,
    /// Controller step, s.
    pub dt: f64,
    /// MPC horizon, steps.
    pub horizon: usize,
    /// RMSE per output channel.
    pub rmse: BTreeMap<&'static str, f64>,
    /// Correlation per output channel (`null` where undefined).
    pub correlation: BTreeMap<&'static str, Option<f64>>,
    /// Largest `|q| / limit` per DoF.
    pub max_workspace_use: BTreeMap<String, f64>,
    /// Largest `|l − l_mid| / half stroke` per leg (`leg_1` … `leg_6`),
    /// with a hexapod geometry.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_leg_use: Option<BTreeMap<&'static str, f64>>,
    /// [`Metrics::limit_violations`] (leg lengths and speeds included).
    pub limit_violations: usize,
    /// [`Metrics::fallbacks`].
    pub fallbacks: usize,
    /// Iterations and step times.
    pub solver: SolverJson,
    /// Smoothness, deadline misses and false rotation.
    #[serde(flatten)]
    pub quality: QualityJson,
    /// Rows per second of the CSV file.
    pub output_rate_hz: f64,
    /// Whether the MPC ran pipelined.
    pub pipelined: bool,
    /// The reference the controller saw ahead of the present sample
    /// (`recorded`, `hold`, `decay:TAU`).
    pub preview: String,
    /// What the MPC tracked: `physical` or `perceived` (the washout:
    /// `physical`).
    pub objective: &'static str,
}

/// What a [`CueSummary`] is made of besides the metrics.
#[derive(Clone, Copy, Debug)]
pub struct RunInfo<'a> {
    /// The cueing mode's name.
    pub mode: &'static str,
    /// The chain's name.
    pub chain: &'a str,
    /// The scenario or reference file.
    pub scenario: &'a str,
    /// The chain's DoF names.
    pub dof_names: &'a [&'a str],
    /// The controller settings of the run.
    pub settings: &'a Settings,
    /// Rows per second of the CSV file.
    pub output_rate_hz: f64,
    /// Whether the MPC ran pipelined.
    pub pipelined: bool,
    /// The reference the controller saw ahead of the present sample.
    pub preview: Preview,
    /// What the controller tracked ([`crate::controller::CueMode::objective`]).
    pub objective: mpc::CueObjective,
}

impl<'a> RunInfo<'a> {
    /// What `run` was, on the chain named `chain` (with `dof_names`) over
    /// the drive named `scenario`, its CSV rows at `output_rate_hz`: the
    /// one place `cuegen cue --json` and Python's `cue` describe a run.
    pub fn new(
        run: &'a RunSettings,
        chain: &'a str,
        scenario: &'a str,
        dof_names: &'a [&'a str],
        output_rate_hz: f64,
    ) -> Self {
        RunInfo {
            mode: run.mode.name(),
            chain,
            scenario,
            dof_names,
            settings: &run.settings,
            output_rate_hz,
            pipelined: run.pipelined,
            preview: run.preview,
            objective: run.mode.objective(&run.settings),
        }
    }
}

impl CueSummary {
    /// The summary of the run `sim` measured as `m`.
    pub fn new(info: &RunInfo<'_>, sim: &Simulation, m: &Metrics) -> Self {
        let channels = Reference::CHANNELS;
        CueSummary {
            mode: info.mode,
            preset: info.chain.to_owned(),
            scenario: info.scenario.to_owned(),
            steps: sim.records().len(),
            dt: info.settings.dt(),
            horizon: info.settings.horizon(),
            rmse: channels.into_iter().zip(m.rmse).collect(),
            correlation: channels
                .into_iter()
                .zip(m.correlation.map(|c| c.is_finite().then_some(c)))
                .collect(),
            max_workspace_use: info
                .dof_names
                .iter()
                .map(|n| (*n).to_owned())
                .zip(m.workspace_use.iter().copied())
                .collect(),
            max_leg_use: m
                .max_leg_use
                .map(|u| studies::LEG_NAMES.into_iter().zip(u).collect()),
            limit_violations: m.limit_violations,
            fallbacks: m.fallbacks,
            solver: SolverJson {
                name: info.settings.solver().into(),
                iterations_mean: m.solver_iterations_mean,
                step_us_p50: micros(m.step_time_p50),
                step_us_p99: micros(m.step_time_p99),
                step_us_max: micros(m.step_time_max),
                failures: m.solver_failures,
            },
            quality: QualityJson::new(m, info.dof_names),
            output_rate_hz: info.output_rate_hz,
            pipelined: info.pipelined,
            preview: info.preview.to_string(),
            objective: info.objective.into(),
        }
    }
}
