//! The Riccati solver against Clarabel on the MPC's own QPs: the first
//! command from the same state and reference, and whole closed-loop runs
//! on the presets (hexapod without legs, Sapphire Space with leg rows).

use kinematics_gen::{Preset, Variant};
use mpc::{Settings, Solver, State};
use studies::Scenario;

fn settings(solver: Solver) -> Settings {
    Settings::builder().solver(solver).build().unwrap()
}

/// From neutral and from a moving state, the first command of both
/// solvers agrees to 1e-4 of each DoF's acceleration range.
#[test]
fn first_commands_agree() {
    for preset in [Preset::Hexapod, Preset::SapphireSpace, Preset::MoogClass] {
        let chain =
            presets::chain(preset.name(), Variant::Exact.name()).expect("a generated preset");
        let n = chain.dof();
        let reference = Scenario::Braking.reference(0.05).unwrap();
        let window: Vec<[f64; 6]> = reference.samples()[30..].to_vec();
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
            assert_eq!(ca.status(), cb.status(), "{preset}");
            for i in 0..n {
                let range = limits.qdd_max[i] - limits.qdd_min[i];
                let d = (ca.qdd()[i] - cb.qdd()[i]).abs();
                assert!(d <= 1e-4 * range, "{preset} DoF {i}: {d:e} of {range}");
            }
        }
    }
}

/// Closed loop at 20 Hz (the hexapod braking, Sapphire Space with leg
/// rows in the corner): no fallback
/// and no violation with either solver, and the Riccati run's f RMSE (the
/// three axes' RMSE combined) within 1 % of Clarabel's.
#[test]
fn closed_loop_matches_clarabel() {
    for (preset, scenario) in [
        (Preset::Hexapod, Scenario::Braking),
        (Preset::SapphireSpace, Scenario::Corner),
    ] {
        {
            let chain =
                presets::chain(preset.name(), Variant::Exact.name()).expect("a generated preset");
            let run = |solver| {
                let s = settings(solver);
                let reference = scenario.reference(s.dt()).unwrap();
                let mut controller = mpc::Mpc::new(chain, s).unwrap();
                let initial = State::neutral(chain.dof()).unwrap();
                studies::simulate(chain, &mut controller, reference.samples(), &initial).metrics()
            };
            let (c, r) = (run(Solver::Clarabel), run(Solver::Riccati));
            for m in [&c, &r] {
                assert_eq!(m.fallbacks, 0, "{preset} {scenario}");
                assert_eq!(m.limit_violations, 0, "{preset} {scenario}");
            }
            let f_rmse =
                |m: &studies::Metrics| m.rmse[..3].iter().map(|e| e * e).sum::<f64>().sqrt();
            let (fc, fr) = (f_rmse(&c), f_rmse(&r));
            assert!(
                (fr - fc).abs() <= 0.01 * fc,
                "{preset} {scenario}: {fr} vs {fc}"
            );
        }
    }
}
