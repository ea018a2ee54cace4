//! Closed-loop runs of every cueing mode on every scenario, with the
//! metrics that compare them.

use kinematics_gen::{Preset, Variant};
use mpc::Chain;
use rayon::prelude::*;
use studies::{Metrics, MetricsSettings, Scenario};

use crate::chain_source::ResolvedChain;
use crate::controller::CueMode;
use crate::cue::{self, RunSettings};
use crate::error::Error;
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
    /// Achieved outputs per step.
    pub y: Vec<[f64; 6]>,
    /// Reference per step.
    pub y_ref: Vec<[f64; 6]>,
    /// DoF names.
    pub dof_names: Vec<String>,
}

/// Runs every combination of `presets`, `scenarios` and `modes` with
/// `settings` (their mode replaced by each of `modes`), measured with
/// `measure`, in parallel: step times, and so deadline misses, then
/// include the contention of two runs per core pair. `progress` is called
/// after each run.
pub fn compare_cueing(
    presets: &[Preset],
    scenarios: &[Scenario],
    modes: &[CueMode],
    settings: &RunSettings,
    measure: &MetricsSettings,
    progress: impl Fn() + Sync,
) -> Result<Vec<CueingRun>, Error> {
    let dt = settings.settings.dt();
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
            let chain = ResolvedChain::preset(preset).with_oracle(scenario);
            let plant = chain.chain(Variant::Exact)?;
            let reference = scenario.reference(dt)?;
            let one = RunSettings {
                mode,
                ..settings.clone()
            };
            let sim = cue::run(&chain, &reference, &one, &mut || {})?;
            let y: Vec<[f64; 6]> = sim.records().iter().map(|r| r.y).collect();
            let y_ref: Vec<[f64; 6]> = sim.records().iter().map(|r| r.y_ref).collect();
            let pairs = y.iter().copied().zip(y_ref.iter().copied());
            let run = CueingRun {
                preset,
                scenario,
                mode,
                dt,
                metrics: sim.metrics_with(measure),
                false_cues: false_cues(pairs, dt, plant.rest()),
                dof_names: plant.dof_names().iter().map(|s| (*s).to_owned()).collect(),
                y,
                y_ref,
            };
            progress();
            Ok(run)
        })
        .collect()
}
