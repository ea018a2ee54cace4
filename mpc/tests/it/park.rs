//! `Park`: back to neutral within the limits from any stoppable state.

use crate::common;

use common::{advance, limits, Hexapod, CRP};
use mpc::{position_range, MotionCueing, Park, State};

/// From states spread over the workspace (positions up to 90 % of each
/// limit, velocities up to 60 % toward or away from it) the hexapod parks
/// within 10 s at 100 Hz, never leaving its position, velocity and
/// acceleration limits, also between samples.
#[test]
fn parks_from_across_the_workspace() {
    let chain = Hexapod::at(CRP);
    let l = limits();
    let dt = 0.01;
    let mut park = Park::new(&chain, dt, 0.25).unwrap();
    let mut checked = 0;
    for a in [-0.9, -0.3, 0.0, 0.5, 0.9] {
        for b in [-0.6, 0.0, 0.6] {
            let q: Vec<f64> = (0..6)
                .map(|i| a * l.q_max[i] * if i % 2 == 0 { 1.0 } else { -1.0 })
                .collect();
            let qd: Vec<f64> = (0..6).map(|i| b * l.qd_max[i]).collect();
            let mut state = State::new(&q, &qd).unwrap();
            let mut steps = 0;
            while !park.is_parked(&state) {
                let cmd = park.step(&state, &[]);
                for i in 0..6 {
                    let u = cmd.qdd()[i];
                    assert!(u >= l.qdd_min[i] && u <= l.qdd_max[i]);
                    let (lo, hi) = position_range(state.q()[i], state.qd()[i], u, dt);
                    assert!(lo >= l.q_min[i] && hi <= l.q_max[i], "a {a} b {b} dof {i}");
                }
                state = advance(&state, cmd.qdd(), dt);
                for i in 0..6 {
                    assert!(state.qd()[i] >= l.qd_min[i] && state.qd()[i] <= l.qd_max[i]);
                }
                steps += 1;
                assert!(
                    steps < 1000,
                    "not parked after 10 s from a {a} b {b}: {state:?}"
                );
            }
            checked += 1;
        }
    }
    assert_eq!(checked, 15);
}

#[test]
fn rejects_bad_fraction() {
    let chain = Hexapod::at(CRP);
    assert!(Park::new(&chain, 0.01, 0.0).is_err());
    assert!(Park::new(&chain, 0.01, 1.5).is_err());
    assert!(Park::new(&chain, f64::NAN, 0.5).is_err());
}

/// A wrong-sized state gets the one wrong-DoF answer from parking and the
/// washout alike: zero accelerations of the chain's DoF, a
/// `StateDimension` fallback with the `Zero` action.
#[test]
fn wrong_sized_state_gets_the_same_answer_from_park_and_washout() {
    use mpc::{FallbackAction, FallbackReason, Status};
    use washout::{Washout, WashoutSettings};
    let chain = Hexapod::at(CRP);
    let mut park = Park::new(&chain, 0.05, 0.25).unwrap();
    let mut washout = Washout::new(&chain, &common::layout(), WashoutSettings::default()).unwrap();
    let rest = [[0.0, 0.0, 9.81, 0.0, 0.0, 0.0]];
    let wrong = State::neutral(4).unwrap();
    let (p, w) = (park.step(&wrong, &rest), washout.step(&wrong, &rest));
    let expected = Status::Fallback {
        reason: FallbackReason::StateDimension {
            expected: 6,
            got: 4,
        },
        action: FallbackAction::Zero,
    };
    assert_eq!((p.status(), w.status()), (expected, expected));
    assert_eq!((p.qdd(), w.qdd()), (&[0.0; 6][..], &[0.0; 6][..]));
    assert_eq!(washout.fallbacks(), 1);
}
