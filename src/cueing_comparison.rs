//! Closed-loop runs of every cueing mode on every scenario, with the
//! metrics that compare them.

use kinematics_gen::Preset;
use mpc::{Metrics, Scenario, SettingsBuilder};
use rayon::prelude::*;

use crate::cue::{self, CueMode, ReferenceSource};
use crate::false_cues::{false_cues, FalseCues};

/// One closed-loop run.
#[derive(Clone, Debug)]
pub struct CueingRun {
    /// The chain.
    pub preset: Preset,
    /// The scenario.
    pub scenario: Scenario,
    /// The mode.
    pub mode: CueMode,
    /// Controller step, s.
    pub dt: f64,
    /// Cueing and timing metrics.
    pub metrics: Metrics,
    /// False cues per channel.
    pub false_cues: [FalseCues; 6],
    /// Steps whose QP Clarabel did not solve.
    pub solver_failures: usize,
    /// Achieved outputs per step.
    pub y: Vec<[f64; 6]>,
    /// Reference per step.
    pub y_ref: Vec<[f64; 6]>,
    /// DoF names.
    pub dof_names: Vec<String>,
}

/// Runs every combination (in parallel; step times then include the
/// contention of two runs per core pair); `progress` is called after each.
pub fn compare_cueing(
    presets: &[Preset],
    scenarios: &[Scenario],
    modes: &[CueMode],
    settings: &SettingsBuilder,
    progress: impl Fn() + Sync,
) -> Result<Vec<CueingRun>, String> {
    let dt = settings.clone().build().map_err(|e| e.to_string())?.dt();
    let jobs: Vec<(Preset, Scenario, CueMode)> = presets
        .iter()
        .flat_map(|&p| {
            scenarios
                .iter()
                .flat_map(move |&s| modes.iter().map(move |&m| (p, s, m)))
        })
        .collect();
    jobs.par_iter()
        .map(|&(preset, scenario, mode)| {
            let chain = cue::load_chain(Some(preset), None)?;
            let reference = ReferenceSource::Scenario(scenario).load(dt)?;
            let sim = cue::run(chain.as_ref(), &reference, mode, settings, &mut |_| {})
                .map_err(|e| e.to_string())?;
            let y: Vec<[f64; 6]> = sim.records().iter().map(|r| r.y).collect();
            let y_ref: Vec<[f64; 6]> = sim.records().iter().map(|r| r.y_ref).collect();
            let run = CueingRun {
                preset,
                scenario,
                mode,
                dt,
                metrics: sim.metrics(),
                false_cues: false_cues(y.iter().copied().zip(y_ref.iter().copied()), dt),
                solver_failures: crate::cue::solver_failures(&sim),
                dof_names: chain.dof_names().iter().map(|s| (*s).to_owned()).collect(),
                y,
                y_ref,
            };
            progress();
            Ok(run)
        })
        .collect()
}
