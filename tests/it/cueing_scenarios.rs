//! Closed-loop cueing on the built-in corner scenario, every preset: the
//! modes reach the RMSE they are asserted to (measured values plus about
//! 10 %), never leave the workspace, and the MPC beats the washout
//! baseline; on the large-yaw system ignoring the CRP offset (`mrp`) costs
//! accuracy and smoothness, and linearising once (`lti`) much accuracy.
use cuegen::compare_cueing::{compare_cueing, CueingRun};
use cuegen::controller::CueMode;
use cuegen::cue::RunSettings;
use kinematics_gen::Preset;
use mpc::Settings;
use studies::{MetricsSettings, Scenario};

/// RMS of the three specific-force RMSEs, m/s².
fn f_rmse(r: &CueingRun) -> f64 {
    let m = &r.metrics.rmse;
    ((m[0] * m[0] + m[1] * m[1] + m[2] * m[2]) / 3.0).sqrt()
}

#[test]
fn corner_on_every_preset() {
    let modes = [CueMode::Rti, CueMode::Lti, CueMode::Mrp, CueMode::Washout];
    let runs = compare_cueing(
        Preset::ALL,
        &[Scenario::Corner],
        &modes,
        &RunSettings::new(CueMode::Rti, Settings::default()),
        &MetricsSettings::default(),
        || {},
    )
    .expect("runs");
    let run = |p: Preset, m: CueMode| {
        runs.iter()
            .find(|r| r.preset == p && r.mode == m)
            .expect("run present")
    };
    let get = |p: Preset, m: CueMode| f_rmse(run(p, m));
    let hf = |p: Preset, m: CueMode| run(p, m).metrics.smoothness.f_hf;
    for r in &runs {
        assert_eq!(r.metrics.limit_violations, 0, "{} {}", r.preset, r.mode);
        assert_eq!(r.metrics.solver_failures, 0, "{} {}", r.preset, r.mode);
        assert!(
            r.metrics.workspace_use.iter().all(|&u| u <= 1.0),
            "{} {}",
            r.preset,
            r.mode
        );
    }
    // Measured (release, this machine, default settings): rti 1.023 /
    // 1.098 / 0.224 (Ruby Space 0.765 before its hexapod had legs: the leg
    // rows keep combined poses inside the stroke), washout with each
    // preset's global tuning 1.438 / 1.559 / 1.108 m/s² (issue 21: the
    // tilt filter without wind-up, re-tuned; 1.482 / 1.573 / 1.205
    // re-tuned with its targets as constraints; 1.482 / 1.619 / 1.152 with
    // the rails' own channel, re-tuned; 1.482 / 1.635 / 1.560 with the
    // tilt reaching the platform and the legs checked, rails off;
    // before it 1.644 / 1.585 / 1.598; the untuned hexapod-only washout before that:
    // 1.722 / 1.722 / 1.641, with 13-65 fallbacks per run). (Before false
    // rotation was held below 3°/s about every axis and the jerk and error
    // rate were charged: 0.899 / 0.640 / 0.138, bought with yaw the driver
    // feels; docs/RESULTS.md.)
    for (p, rti_bound) in [
        (Preset::Hexapod, 1.1),
        (Preset::RubySpace, 1.21),
        (Preset::SapphireSpace, 0.26),
    ] {
        let (rti, washout) = (get(p, CueMode::Rti), get(p, CueMode::Washout));
        assert!(rti < rti_bound, "{p}: rti f rmse {rti}");
        assert!(washout < 1.8, "{p}: washout f rmse {washout}");
        assert!(rti < washout, "{p}: rti {rti} must beat washout {washout}");
    }
    // The headline on the ±180° yaw-drive system: ignoring the CRP offset
    // costs tracking (measured 0.250 vs 0.234) and, above all, smoothness:
    // the lever arm's transients the MRP plan does not see more than
    // double the content above 3 Hz (0.028 vs 0.012 m/s²); a chain
    // linearised once about neutral costs much more (1.92).
    let s = Preset::SapphireSpace;
    assert!(get(s, CueMode::Mrp) > 1.03 * get(s, CueMode::Rti));
    assert!(hf(s, CueMode::Mrp) > 2.0 * hf(s, CueMode::Rti));
    assert!(get(s, CueMode::Lti) > 3.0 * get(s, CueMode::Rti));
}

/// A reference sampled at another step than the controller's is refused
/// with both steps named, rather than run one sample per step at the
/// wrong speed.
#[test]
fn reference_at_another_step_is_refused() {
    use cuegen::chain_source::ResolvedChain;
    let chain = ResolvedChain::preset(Preset::Hexapod);
    let run = RunSettings::new(CueMode::Rti, Settings::default());
    let reference = Scenario::Corner.reference(0.01).expect("a reference");
    let e = cuegen::cue::run(&chain, &reference, &run, &mut || {}).unwrap_err();
    assert!(
        matches!(
            e,
            cuegen::Error::Reference(studies::ReferenceError::StepMismatch {
                reference: 0.01,
                controller: 0.05
            })
        ),
        "{e}"
    );
    assert!(e.to_string().contains("dt = 0.01 s"), "{e}");
}

/// The output-rate rule is one rule (mpc::samples_per_tick): a rate a
/// rounding away from a whole multiple of the tick rate, which the live
/// loop accepts, gives `cue`'s servo samples exactly on the ticks.
#[test]
fn servo_samples_at_a_whole_multiple_fall_on_the_ticks() {
    use cuegen::chain_source::ResolvedChain;
    use kinematics_gen::Variant;
    let chain = ResolvedChain::preset(Preset::Hexapod);
    let settings = Settings::builder().dt(0.01).build().unwrap();
    let run = RunSettings::new(CueMode::Washout, settings);
    let reference = Scenario::Braking.reference(0.01).expect("a reference");
    let sim = cuegen::cue::run(&chain, &reference, &run, &mut || {}).expect("a run");
    let plant = chain.chain(Variant::Exact).unwrap();
    for rate in [1000.0, 1000.0 * (1.0 + 1e-7), 1000.0 * (1.0 - 1e-7)] {
        assert_eq!(mpc::samples_per_tick(rate, 0.01), Some(10), "{rate}");
        let mut n = 0;
        cuegen::cue::servo_samples(&sim, &plant, rate, |s| {
            if n % 10 == 0 {
                let k = n / 10;
                assert_eq!(s.t, k as f64 * 0.01, "sample {n} at {rate} Hz");
                assert_eq!(s.q, sim.records()[k].q, "sample {n} at {rate} Hz");
            }
            n += 1;
        });
        assert_eq!(n, 10 * sim.records().len(), "{rate}");
    }
    assert_eq!(mpc::samples_per_tick(1000.0 * (1.0 + 1e-5), 0.01), None);
}
