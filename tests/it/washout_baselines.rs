//! The two washout baselines of every comparison, on every preset and
//! built-in scenario: the global tuning each preset's config ships
//! (`washout`) and the committed per-scenario oracle tuning
//! (`washout-oracle`). Both stay inside the workspace by their own
//! filtering (no fallback, no violation, at most 95 % of every range, the
//! tuning's constraint), and on its own scenario the oracle tracks at
//! least as well as the global tuning on the tuning's objective.
use cuegen::chain_source::ResolvedChain;
use cuegen::compare_cueing::{compare_cueing, CueingRun};
use cuegen::controller::CueMode;
use cuegen::cue::{self, RunSettings};
use kinematics_gen::Preset;
use mpc::Settings;
use studies::{tracking_cost, MetricsSettings, Scenario};

fn settings() -> RunSettings {
    RunSettings::new(CueMode::Washout, Settings::default())
}

#[test]
fn global_and_oracle_tunings_stay_inside_the_workspace() {
    let runs = compare_cueing(
        Preset::ALL,
        Scenario::ALL,
        &[CueMode::Washout, CueMode::WashoutOracle],
        &settings(),
        &MetricsSettings::default(),
        || {},
    )
    .expect("runs");
    assert_eq!(runs.len(), Preset::ALL.len() * Scenario::ALL.len() * 2);
    for r in &runs {
        let CueingRun {
            preset,
            scenario,
            mode,
            metrics: m,
            ..
        } = r;
        let peak = m.workspace_use.iter().fold(0.0f64, |a, &b| a.max(b));
        println!("{preset} {scenario} {mode}: peak position use {peak:.3}");
        assert_eq!(m.fallbacks, 0, "{preset} {scenario} {mode}");
        assert_eq!(m.limit_violations, 0, "{preset} {scenario} {mode}");
        assert!(peak <= 0.95 + 1e-9, "{preset} {scenario} {mode}: {peak}");
    }
}

/// The oracle is tuned on its scenario starting from the global tuning,
/// and the search keeps its start unless it finds better: so on its
/// scenario its objective is never above the global tuning's (up to the
/// tables' rounding to 12 decimals, hence the relative 1e-9).
#[test]
fn the_oracle_is_at_least_as_good_as_the_global_tuning_on_its_scenario() {
    let objective = Settings::default();
    for &preset in Preset::ALL {
        for &scenario in Scenario::ALL {
            let chain = ResolvedChain::preset(preset).with_oracle(scenario);
            let reference = scenario.reference(objective.dt()).unwrap();
            let cost = |mode| {
                let run = RunSettings::new(mode, Settings::default());
                let sim = cue::run(&chain, &reference, &run, &mut || {}).unwrap();
                tracking_cost(&sim, &objective)
            };
            let (global, oracle) = (cost(CueMode::Washout), cost(CueMode::WashoutOracle));
            println!("{preset} {scenario}: J global {global:.3}, oracle {oracle:.3}");
            assert!(
                oracle <= global * (1.0 + 1e-9),
                "{preset} {scenario}: {oracle} > {global}"
            );
        }
    }
}
