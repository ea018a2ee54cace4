//! The MPC on the generated preset chains (analytic sparse Jacobians, the
//! paper's Table I limits): every preset and mode runs a sustained
//! longitudinal step inside its limits without fallbacks and pitches back.

use crate::common;

use common::{longitudinal_step, reference};
use kinematics_gen::{Preset, Variant};
use mpc::{Mode, Mpc, Settings, State};
use studies::simulate;

#[test]
fn presets_track_a_step_inside_their_limits() {
    let refs = reference(120, 0.05, longitudinal_step(1.0, 0.2));
    for &preset in Preset::ALL {
        let chain =
            presets::chain(preset.name(), Variant::Exact.name()).expect("a generated preset");
        let theta = chain
            .dof_names()
            .iter()
            .position(|&n| n == "theta")
            .unwrap();
        for mode in [Mode::Rti, Mode::Lti, Mode::Mrp] {
            let settings = Settings::builder().mode(mode).build().unwrap();
            let mut mpc = Mpc::new(chain, settings).unwrap();
            let run = simulate(
                chain,
                &mut mpc,
                &refs,
                &State::neutral(chain.dof()).unwrap(),
            );
            let m = run.metrics();
            println!(
                "{preset:?} {mode:?}: rmse f_x {:.4}, workspace {:.3?}",
                m.rmse[0], m.workspace_use
            );
            assert_eq!(m.limit_violations, 0, "{preset:?} {mode:?}");
            assert_eq!(m.fallbacks, 0, "{preset:?} {mode:?}");
            // Nose-up pitch renders the sustained forward force.
            assert!(run.final_state().q()[theta] < -0.05, "{preset:?} {mode:?}");
        }
    }
}
