//! The Riccati solver against Clarabel on the MPC's own QPs: the first
//! command from the same state and reference, and whole closed-loop runs
//! on the presets (hexapod without legs, Sapphire Space with leg rows).

use kinematics_gen::{Preset, Variant};
use mpc::{CueObjective, Mode, Settings, Solver, State};
use studies::Scenario;

/// From neutral and from a moving state, the first command of both
/// solvers agrees to 1e-4 of each DoF's acceleration range: every preset,
/// every mode (on Ruby Space, with leg rows), the perceived objective, and
/// 100 Hz.
#[test]
fn first_commands_agree() {
    use CueObjective::{Perceived, Physical};
    use Mode::{Lti, Mrp, Rti, Sqp};
    for (preset, objective, mode, dt) in [
        (Preset::Hexapod, Physical, Rti, 0.05),
        (Preset::SapphireSpace, Physical, Rti, 0.05),
        (Preset::MoogClass, Physical, Rti, 0.05),
        (Preset::RubySpace, Physical, Rti, 0.05),
        (Preset::RubySpace, Physical, Sqp, 0.05),
        (Preset::RubySpace, Physical, Lti, 0.05),
        (Preset::RubySpace, Physical, Mrp, 0.05),
        (Preset::Hexapod, Perceived, Rti, 0.05),
        (Preset::SapphireSpace, Perceived, Rti, 0.05),
        (Preset::SapphireSpace, Physical, Rti, 0.01),
    ] {
        let settings = |solver| {
            Settings::builder()
                .solver(solver)
                .objective(objective)
                .mode(mode)
                .dt(dt)
                .horizon((2.0 / dt).round() as usize)
                .build()
                .unwrap()
        };
        let label = format!("{preset} {mode:?} {objective:?} dt {dt}");
        let chain =
            presets::chain(preset.name(), Variant::Exact.name()).expect("a generated preset");
        let n = chain.dof();
        let reference = Scenario::Braking.reference(dt).unwrap();
        let window: Vec<[f64; 6]> = reference.samples()[(1.5 / dt) as usize..].to_vec();
        let limits = chain.limits().clone();
        let moving = State::new(
            &(0..n).map(|i| 0.2 * limits.q_max[i]).collect::<Vec<_>>(),
            &(0..n).map(|i| -0.1 * limits.qd_max[i]).collect::<Vec<_>>(),
        )
        .unwrap();
        for state in [State::neutral(n).unwrap(), moving] {
            let mut a = mpc::Mpc::new(chain, settings(Solver::Clarabel)).unwrap();
            let mut b = mpc::Mpc::new(chain, settings(Solver::Riccati)).unwrap();
            let (ca, cb) = (a.step(&state, &window), b.step(&state, &window));
            assert_eq!(ca.status(), cb.status(), "{label}");
            for i in 0..n {
                let range = limits.qdd_max[i] - limits.qdd_min[i];
                let d = (ca.qdd()[i] - cb.qdd()[i]).abs();
                assert!(d <= 1e-4 * range, "{label} DoF {i}: {d:e} of {range}");
            }
        }
    }
}

/// A closed-loop case: preset, scenario, objective and the solver
/// tolerance both solvers run at.
struct Case {
    preset: Preset,
    scenario: Scenario,
    objective: CueObjective,
    tolerance: Option<f64>,
}

/// Closed loop at 20 Hz: no fallback and no violation with either solver,
/// and the Riccati run's f RMSE (the three axes' RMSE combined) within 1 %
/// of Clarabel's: the hexapod braking, Sapphire Space with leg rows in the
/// corner. With the perceived objective both solve to 1e-8, where their
/// closed loops agree (at the default tolerance Clarabel's stops 2 % off
/// the tight solution on the urban drive, the Riccati solver's within
/// 0.2 %), and the perceived RMSE of every channel agrees to 1e-3.
#[test]
fn closed_loop_matches_clarabel() {
    let physical = |preset, scenario| Case {
        preset,
        scenario,
        objective: CueObjective::Physical,
        tolerance: None,
    };
    for case in [
        physical(Preset::Hexapod, Scenario::Braking),
        physical(Preset::SapphireSpace, Scenario::Corner),
        Case {
            preset: Preset::SapphireSpace,
            scenario: Scenario::Braking,
            objective: CueObjective::Perceived,
            tolerance: Some(1e-8),
        },
    ] {
        let Case {
            preset,
            scenario,
            objective,
            tolerance,
        } = case;
        let chain =
            presets::chain(preset.name(), Variant::Exact.name()).expect("a generated preset");
        let run = |solver| {
            let mut s = Settings::builder().solver(solver).objective(objective);
            if let Some(tol) = tolerance {
                s = s.solver_tolerance(tol);
            }
            let s = s.build().unwrap();
            let reference = scenario.reference(s.dt()).unwrap();
            let mut controller = mpc::Mpc::new(chain, s).unwrap();
            let initial = State::neutral(chain.dof()).unwrap();
            studies::simulate(chain, &mut controller, reference.samples(), &initial).metrics()
        };
        let (c, r) = (run(Solver::Clarabel), run(Solver::Riccati));
        for m in [&c, &r] {
            assert_eq!(m.fallbacks, 0, "{preset} {scenario} {objective:?}");
            assert_eq!(m.limit_violations, 0, "{preset} {scenario} {objective:?}");
        }
        let f_rmse = |m: &studies::Metrics| m.rmse[..3].iter().map(|e| e * e).sum::<f64>().sqrt();
        let (fc, fr) = (f_rmse(&c), f_rmse(&r));
        assert!(
            (fr - fc).abs() <= 0.01 * fc,
            "{preset} {scenario} {objective:?}: {fr} vs {fc}"
        );
        if objective == CueObjective::Perceived {
            for (ch, (pc, pr)) in c.perceived.rmse.iter().zip(&r.perceived.rmse).enumerate() {
                assert!(
                    (pc - pr).abs() <= 1e-3 * pc.max(1e-3),
                    "{preset} {scenario} channel {ch}: {pr} vs {pc}"
                );
            }
        }
    }
}

/// The Riccati solver's longest QPs at 100 Hz stay short: on drives where
/// the full Mehrotra corrector of a blocked affine step cycled or jammed
/// (moog-class's corner up to 63 iterations in one QP, the hexapod's 55,
/// with cold retries), no step takes more than 30 iterations (21 and 19
/// with the corrector's safeguard, `qp::riccati`'s `SHORT_AFFINE_STEP`).
#[test]
fn longest_qps_stay_short_at_100_hz() {
    for preset in [Preset::MoogClass, Preset::Hexapod] {
        let chain =
            presets::chain(preset.name(), Variant::Exact.name()).expect("a generated preset");
        let settings = Settings::builder()
            .solver(Solver::Riccati)
            .dt(0.01)
            .horizon(200)
            .build()
            .unwrap();
        let reference = Scenario::Corner.reference(settings.dt()).unwrap();
        let mut controller = mpc::Mpc::new(chain, settings).unwrap();
        let initial = State::neutral(chain.dof()).unwrap();
        let mut longest = 0;
        let mut watch = |s: &studies::Step| longest = longest.max(s.command.solver_iterations());
        studies::simulate_with(
            chain,
            &mut controller,
            reference.samples(),
            &initial,
            &mut watch,
        );
        assert!(longest <= 30, "{preset}: a QP of {longest} iterations");
        assert_eq!(controller.stats().fallbacks, 0, "{preset}");
    }
}
