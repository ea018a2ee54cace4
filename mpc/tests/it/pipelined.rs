//! `Pipelined`: the MPC one tick ahead in a worker thread.

use crate::common;

use std::time::Duration;

use common::{advance, lateral_sine, longitudinal_step, reference, Hexapod, CRP};
use mpc::{FallbackReason, Mpc, Pipelined, Settings, State, Status};
use studies::simulate;

fn settings(deadline: Option<Duration>) -> Settings {
    Settings::builder()
        .dt(0.01)
        .horizon(100)
        .deadline(deadline)
        .build()
        .unwrap()
}

/// Without a deadline the pipelined MPC applies exactly the commands of
/// the MPC stepped directly (the plant follows the commands, so every
/// predicted state is the measured one), with the statuses and solver
/// iterations of the direct run.
#[test]
fn same_commands_as_the_direct_mpc() {
    let chain = Hexapod::at(CRP);
    let refs = reference(150, 0.01, lateral_sine(2.0, 3.0));
    let neutral = State::neutral(6).unwrap();
    let mut direct = Mpc::new(Hexapod::at(CRP), settings(None)).unwrap();
    let mut pipelined =
        Pipelined::new(Mpc::new(Hexapod::at(CRP), settings(None)).unwrap()).unwrap();
    let a = simulate(&chain, &mut direct, &refs, &neutral);
    let b = simulate(&chain, &mut pipelined, &refs, &neutral);
    for (k, (ra, rb)) in a.records().iter().zip(b.records()).enumerate() {
        assert_eq!(ra.qdd, rb.qdd, "tick {k}");
        assert_eq!(ra.status, rb.status, "tick {k}");
        assert_eq!(ra.solver_iterations, rb.solver_iterations, "tick {k}");
    }
    // One tick ahead: the worker has also planned the tick after the last.
    let mpc = pipelined.into_inner();
    assert_eq!(mpc.stats().steps, 151);
    assert_eq!(mpc.stats().steps, direct.stats().steps + 1);
}

/// A worker that never finishes in time (a 1 µs deadline) gives a counted
/// deadline fallback on every tick after the first, and the fallbacks keep
/// the motion system inside its limits while the reference pushes it out.
#[test]
fn late_worker_falls_back_safely() {
    let refs = reference(200, 0.01, longitudinal_step(4.0, 0.0));
    let mut pipelined = Pipelined::new(
        Mpc::new(Hexapod::at(CRP), settings(Some(Duration::from_micros(1)))).unwrap(),
    )
    .unwrap();
    let mut state = State::neutral(6).unwrap();
    let mut misses = 0;
    for k in 0..refs.len() {
        let cmd = pipelined.step(&state, &refs[k..]);
        if let Status::Fallback {
            reason: FallbackReason::DeadlineMiss,
            ..
        } = cmd.status()
        {
            misses += 1;
        }
        let limits = common::limits();
        for i in 0..6 {
            assert!(cmd.qdd()[i] >= limits.qdd_min[i] && cmd.qdd()[i] <= limits.qdd_max[i]);
        }
        state = advance(&state, cmd.qdd(), 0.01);
        for i in 0..6 {
            assert!(
                state.q()[i] >= limits.q_min[i] && state.q()[i] <= limits.q_max[i],
                "tick {k}"
            );
            assert!(state.qd()[i] >= limits.qd_min[i] && state.qd()[i] <= limits.qd_max[i]);
        }
    }
    // The first tick is planned synchronously; a few later solves may beat
    // a 1 µs wait only if the worker was already done, which a solve of
    // several hundred µs never is.
    assert!(misses >= refs.len() - 5, "{misses} misses");
}

/// Dropping a pipelined MPC with a job in flight stops its worker.
#[test]
fn drop_with_a_job_in_flight() {
    let mut pipelined =
        Pipelined::new(Mpc::new(Hexapod::at(CRP), settings(None)).unwrap()).unwrap();
    let refs = reference(10, 0.01, lateral_sine(1.0, 1.0));
    pipelined.step(&State::neutral(6).unwrap(), &refs);
    drop(pipelined);
}
