//! `Plan::sample`: commands at a servo rate faster than the MPC, exact
//! between ticks and continuous across them.

use crate::common;

use common::{advance, lateral_sine, reference, Hexapod, CRP};
use mpc::{Mpc, Settings, State};

/// A 1 kHz servo loop samples the plan between 100 Hz MPC ticks on the
/// test hexapod. Within each tick the samples follow the applied command
/// exactly (`q(τ) = q + qd τ + qdd τ²/2`, `qdd(τ)` the command); the
/// plan's state at `τ = dt` equals the measured state the next tick starts
/// from, so `q` and `qd` are continuous across ticks.
#[test]
fn servo_samples_are_exact_and_continuous() {
    let chain = Hexapod::at(CRP);
    let dt = 0.01;
    let settings = Settings::builder().dt(dt).horizon(100).build().unwrap();
    let mut mpc = Mpc::new(&chain, settings).unwrap();
    let refs = reference(300, dt, lateral_sine(2.0, 3.0));
    let mut state = State::neutral(6).unwrap();
    let mut end_of_last_tick: Option<mpc::Sample> = None;
    let mut max_jump: f64 = 0.0;
    for k in 0..refs.len() {
        let cmd = mpc.step(&state, &refs[k..]);
        let plan = mpc.plan();
        let start = plan.sample(0.0).unwrap();
        if let Some(end) = end_of_last_tick {
            for i in 0..6 {
                max_jump = max_jump
                    .max((start.q()[i] - end.q()[i]).abs())
                    .max((start.qd()[i] - end.qd()[i]).abs());
            }
        }
        // τ < dt: at τ = dt the sample is the start of the next interval.
        for j in 0..10 {
            let tau = dt * j as f64 / 10.0;
            let s = plan.sample(tau).unwrap();
            for i in 0..6 {
                let u = cmd.qdd()[i];
                let q = state.q()[i] + state.qd()[i] * tau + 0.5 * u * tau * tau;
                let qd = state.qd()[i] + u * tau;
                assert!((s.q()[i] - q).abs() < 1e-14, "tick {k} τ {tau} dof {i}");
                assert!((s.qd()[i] - qd).abs() < 1e-14, "tick {k} τ {tau} dof {i}");
                assert_eq!(s.qdd()[i], u);
            }
        }
        end_of_last_tick = plan.sample(dt);
        state = advance(&state, cmd.qdd(), dt);
    }
    // The next tick starts exactly where the last sample ended.
    assert!(max_jump < 1e-14, "{max_jump}");
}

/// Times outside the horizon (or NaN) have no sample; the horizon's end
/// has one.
#[test]
fn sample_outside_the_horizon_is_none() {
    let chain = Hexapod::at(CRP);
    let settings = Settings::builder().horizon(20).build().unwrap();
    let mut mpc = Mpc::new(&chain, settings).unwrap();
    mpc.step(
        &State::neutral(6).unwrap(),
        &reference(20, 0.05, lateral_sine(1.0, 1.0)),
    );
    let plan = mpc.plan();
    assert!(plan.sample(-1e-9).is_none());
    assert!(plan.sample(f64::NAN).is_none());
    assert!(plan.sample(1.0 + 1e-9).is_none());
    let end = plan.sample(1.0).unwrap();
    let last = plan.stages();
    for i in 0..6 {
        assert!((end.q()[i] - plan.q(last)[i]).abs() < 1e-12);
    }
}

/// After a fallback the plan's first step is the substitute command (here
/// braking from a moving state, with no plan to fall back to), so the
/// servo samples follow what is applied, not the stale plan.
#[test]
fn sample_follows_a_fallback_command() {
    let chain = Hexapod::at(CRP);
    let settings = Settings::builder().dt(0.01).horizon(50).build().unwrap();
    let mut mpc = Mpc::new(&chain, settings).unwrap();
    let state = State::new(
        &[0.1, 0.0, 0.0, 0.0, 0.0, 0.0],
        &[0.3, 0.0, 0.0, 0.0, 0.0, 0.0],
    )
    .unwrap();
    let mut bad = common::REST;
    bad[0] = f64::NAN;
    let cmd = mpc.step(&state, &[bad]);
    assert!(cmd.status().is_fallback());
    assert!(cmd.qdd()[0] < 0.0, "brakes x: {:?}", cmd.qdd());
    let s = mpc.plan().sample(0.005).unwrap();
    assert_eq!(s.qdd(), cmd.qdd());
    let q = 0.1 + 0.3 * 0.005 + 0.5 * cmd.qdd()[0] * 0.005 * 0.005;
    assert!((s.q()[0] - q).abs() < 1e-15);
}
