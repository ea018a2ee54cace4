//! Fallbacks: bad references, deadline misses, solver failures, unsafe and
//! wrong-sized states. Every case returns a command within the limits and
//! is counted.

use crate::common;

use common::{advance, Hexapod, REST};
use mpc::{FallbackAction, FallbackReason, Mpc, QpFailure, Settings, Solver, State, Status};
use std::time::Duration;

const DT: f64 = 0.05;

fn mpc(settings: Settings) -> Mpc<Hexapod> {
    Mpc::new(Hexapod::crp(), settings).unwrap()
}

fn forward(a: f64) -> [f64; 6] {
    let mut r = REST;
    r[0] = a;
    r
}

/// A NaN in row 7 is reported with its index; the shifted previous plan
/// is applied exactly; without a plan the MPC brakes.
#[test]
fn non_finite_reference_uses_previous_plan_then_brakes() {
    let mut m = mpc(Settings::default());
    let window = vec![forward(1.0); 40];
    let mut state = State::neutral(6).unwrap();
    for _ in 0..5 {
        let cmd = m.step(&state, &window);
        assert_eq!(cmd.status(), Status::Solved);
        state = advance(&state, cmd.qdd(), DT);
    }
    let planned: Vec<f64> = m.plan().qdd(1).to_vec();
    let mut bad = window.clone();
    bad[7][2] = f64::NAN;
    let cmd = m.step(&state, &bad);
    assert_eq!(
        cmd.status(),
        Status::Fallback {
            reason: FallbackReason::NonFiniteReference { sample: 7 },
            action: FallbackAction::PreviousPlan
        }
    );
    assert_eq!(cmd.qdd(), &planned[..]);
    assert_eq!(m.stats().fallbacks, 1);

    let mut fresh = mpc(Settings::default());
    let moving = State::new(&[0.0; 6], &[0.3, -0.1, 0.0, 0.0, 0.2, 0.0]).unwrap();
    bad[0][4] = f64::INFINITY;
    let cmd = fresh.step(&moving, &bad);
    assert_eq!(
        cmd.status(),
        Status::Fallback {
            reason: FallbackReason::NonFiniteReference { sample: 0 },
            action: FallbackAction::Brake
        }
    );
    // Braking: qdd = clamp(−qd/dt): −6 clamps to −5 m/s², +2, and −4 rad/s²
    // clamps to −200°/s² = −3.49 rad/s².
    let expected = [-5.0, 2.0, 0.0, 0.0, -(200f64.to_radians()), 0.0];
    for (u, e) in cmd.qdd().iter().zip(expected) {
        assert!((u - e).abs() < 1e-12, "{:?}", cmd.qdd());
    }
}

/// A one-row window is held over the horizon (same command as N equal
/// rows), rows after N are ignored, and an empty window falls back.
#[test]
fn window_length_rules() {
    let state = State::neutral(6).unwrap();
    let short = mpc(Settings::default()).step(&state, &[forward(1.0)]);
    let full = mpc(Settings::default()).step(&state, &vec![forward(1.0); 40]);
    assert_eq!(short.qdd(), full.qdd());
    let mut long = vec![forward(1.0); 41];
    long[40][0] = f64::NAN;
    assert_eq!(
        mpc(Settings::default()).step(&state, &long).qdd(),
        full.qdd()
    );
    let empty = mpc(Settings::default()).step(&state, &[]);
    assert!(matches!(
        empty.status(),
        Status::Fallback {
            reason: FallbackReason::EmptyReference,
            ..
        }
    ));
    assert!(empty.qdd().iter().all(|&u| u == 0.0));
}

/// With either solver: a deadline that has always passed stops the solve
/// (Clarabel through its termination callback, the Riccati solver at its
/// next iteration) and falls back to braking; an iteration limit of 1 is a
/// solver failure; a generous deadline changes nothing.
#[test]
fn deadline_and_iteration_limit() {
    let state = State::neutral(6).unwrap();
    let window = [forward(1.0)];
    for solver in [Solver::Clarabel, Solver::Riccati] {
        let builder = || Settings::builder().solver(solver);
        let mut late = mpc(builder()
            .deadline(Some(Duration::from_nanos(1)))
            .build()
            .unwrap());
        let cmd = late.step(&state, &window);
        assert!(
            matches!(
                cmd.status(),
                Status::Fallback {
                    reason: FallbackReason::DeadlineMiss,
                    action: FallbackAction::Brake
                }
            ),
            "{solver}: {:?}",
            cmd.status()
        );
        assert_eq!(late.stats().fallbacks, 1);
        let mut short = mpc(builder().solver_max_iterations(1).build().unwrap());
        let cmd = short.step(&state, &window);
        assert_eq!(
            cmd.status(),
            Status::Fallback {
                reason: FallbackReason::SolverFailed(QpFailure::MaxIterations),
                action: FallbackAction::Brake
            },
            "{solver}"
        );
        let mut relaxed = mpc(builder()
            .deadline(Some(Duration::from_secs(10)))
            .build()
            .unwrap());
        assert_eq!(
            relaxed.step(&state, &window).status(),
            Status::Solved,
            "{solver}"
        );
    }
}

/// A state that cannot stop inside the limits (0.27 m at 0.5 m/s needs
/// 0.025 m at 5 m/s²): the QP, whose state bounds are soft, still solves,
/// but no command from there passes the exact safety check, so the MPC
/// brakes fully. A wrong-sized state gets zero acceleration.
#[test]
fn unsafe_and_wrong_sized_states() {
    let mut m = mpc(Settings::default());
    let state = State::new(
        &[0.27, 0.0, 0.0, 0.0, 0.0, 0.0],
        &[0.5, 0.0, 0.0, 0.0, 0.0, 0.0],
    )
    .unwrap();
    let cmd = m.step(&state, &[REST]);
    assert_eq!(
        cmd.status(),
        Status::Fallback {
            reason: FallbackReason::UnsafeCommand,
            action: FallbackAction::Brake
        }
    );
    assert_eq!(cmd.qdd()[0], -5.0);
    let cmd = m.step(&State::neutral(3).unwrap(), &[REST]);
    assert_eq!(
        cmd.status(),
        Status::Fallback {
            reason: FallbackReason::StateDimension {
                expected: 6,
                got: 3
            },
            action: FallbackAction::Zero
        }
    );
    assert_eq!(cmd.qdd(), &[0.0; 6]);
    assert_eq!(m.stats().fallbacks, 2);
}
