//! The perceived-motion objective: on its own metric (the RMSE of the
//! perceived signals, Reid and Nahon's models) it cues better than the
//! physical objective, and it stays as safe.

use crate::common;

use kinematics_gen::Preset;
use mpc::{CueObjective, Mode, Settings};
use studies::{Metrics, Scenario};

/// RMS over channels `range` of the perceived RMSE.
fn perceived_rmse(m: &Metrics, range: std::ops::Range<usize>) -> f64 {
    let n = range.len() as f64;
    (m.perceived.rmse[range].iter().map(|e| e * e).sum::<f64>() / n).sqrt()
}

fn run(preset: Preset, scenario: Scenario, objective: CueObjective) -> Metrics {
    let settings = Settings::builder().objective(objective).build().unwrap();
    common::run_scenario(preset, scenario, settings)
}

/// Perceived specific-force and rate RMSE lower with the perceived
/// objective than with the physical one, no violation, no fallback.
#[test]
fn perceived_objective_tracks_the_perceived_reference_better() {
    for (preset, scenario) in [
        (Preset::Hexapod, Scenario::Corner),
        (Preset::Hexapod, Scenario::Braking),
        (Preset::SapphireSpace, Scenario::Braking),
    ] {
        let physical = run(preset, scenario, CueObjective::Physical);
        let perceived = run(preset, scenario, CueObjective::Perceived);
        let (fp, fq) = (
            perceived_rmse(&physical, 0..3),
            perceived_rmse(&perceived, 0..3),
        );
        let (wp, wq) = (
            perceived_rmse(&physical, 3..6),
            perceived_rmse(&perceived, 3..6),
        );
        println!(
            "{preset} {scenario}: perceived f RMSE {fp:.4} -> {fq:.4}, perceived ω RMSE {wp:.5} -> {wq:.5}; \
             false f cues {:?} -> {:?} s",
            &physical.perceived.false_cue_s[..3],
            &perceived.perceived.false_cue_s[..3],
        );
        assert_eq!(perceived.limit_violations, 0, "{preset} {scenario}");
        assert_eq!(perceived.fallbacks, 0, "{preset} {scenario}");
        assert!(
            fq < fp,
            "{preset} {scenario}: perceived f RMSE {fq} vs {fp}"
        );
        assert!(fq + wq < fp + wp, "{preset} {scenario}");
    }
}

/// The SQP line search charges the physical cost: the perceived objective
/// is refused there, with the field named.
#[test]
fn perceived_objective_needs_a_single_qp_mode() {
    let err = Settings::builder()
        .objective(CueObjective::Perceived)
        .mode(Mode::Sqp)
        .build()
        .unwrap_err();
    assert!(err.to_string().contains("objective"), "{err}");
    for mode in [Mode::Rti, Mode::Lti, Mode::Mrp] {
        assert!(Settings::builder()
            .objective(CueObjective::Perceived)
            .mode(mode)
            .build()
            .is_ok());
    }
}
