//! Closed-loop cueing on the built-in corner scenario, every preset: the
//! modes reach the RMSE they are asserted to (measured values plus about
//! 12 %), never leave the workspace, and the MPC beats the washout
//! baseline; on the large-yaw system ignoring the CRP offset (`mrp`) and
//! linearising once (`lti`) cost accuracy.
use cuegen::cue::CueMode;
use cuegen::cueing_comparison::{compare_cueing, CueingRun};
use kinematics_gen::Preset;
use mpc::{Scenario, Settings};

/// RMS of the three specific-force RMSEs, m/s².
fn f_rmse(r: &CueingRun) -> f64 {
    let m = &r.metrics.rmse;
    ((m[0] * m[0] + m[1] * m[1] + m[2] * m[2]) / 3.0).sqrt()
}

#[test]
fn corner_on_every_preset() {
    let modes = [CueMode::Rti, CueMode::Lti, CueMode::Mrp, CueMode::Washout];
    let runs = compare_cueing(
        &Preset::ALL,
        &[Scenario::Corner],
        &modes,
        &Settings::builder(),
        || {},
    )
    .expect("runs");
    let get = |p: Preset, m: CueMode| {
        runs.iter()
            .find(|r| r.preset == p && r.mode == m)
            .map(f_rmse)
            .expect("run present")
    };
    for r in &runs {
        assert_eq!(r.metrics.limit_violations, 0, "{} {}", r.preset, r.mode);
        assert_eq!(r.solver_failures, 0, "{} {}", r.preset, r.mode);
        assert!(
            r.metrics.workspace_use.iter().all(|&u| u <= 1.0),
            "{} {}",
            r.preset,
            r.mode
        );
    }
    // Measured (release, this machine, default growing grid): rti 0.899 /
    // 0.640 / 0.138, washout 1.722 / 1.722 / 1.641 m/s².
    for (p, rti_bound) in [
        (Preset::Hexapod, 1.0),
        (Preset::RubySpace, 0.72),
        (Preset::SapphireSpace, 0.155),
    ] {
        let (rti, washout) = (get(p, CueMode::Rti), get(p, CueMode::Washout));
        assert!(rti < rti_bound, "{p}: rti f rmse {rti}");
        assert!(washout < 1.93, "{p}: washout f rmse {washout}");
        assert!(rti < washout, "{p}: rti {rti} must beat washout {washout}");
    }
    // The headline on the ±180° yaw-drive system: ignoring the CRP offset
    // costs (measured 0.216 vs 0.138), and a chain linearised once about
    // neutral costs much more (1.16).
    let s = Preset::SapphireSpace;
    assert!(get(s, CueMode::Mrp) > 1.2 * get(s, CueMode::Rti));
    assert!(get(s, CueMode::Lti) > 3.0 * get(s, CueMode::Rti));
}
