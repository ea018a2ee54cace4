//! The next state under a command is one rule, `mpc::State::advanced`:
//! the closed loop's record of each step is the previous one advanced by
//! its command, bit for bit.

use mpc::{MotionCueing, Park, State};

#[test]
fn the_closed_loop_advances_by_the_one_rule() {
    let chain = presets::chain("hexapod", "exact").expect("a generated preset");
    let mut park = Park::new(chain, 0.01, 0.5).expect("a park");
    let initial = State::new(
        &[0.1, -0.05, 0.02, 0.03, -0.02, 0.2],
        &[0.1, 0.0, -0.05, 0.0, 0.02, -0.1],
    )
    .unwrap();
    let rest = [[0.0, 0.0, 9.81, 0.0, 0.0, 0.0]; 200];
    let sim = studies::simulate(chain, &mut park, &rest, &initial);
    let records = sim.records();
    assert_eq!(records.len(), rest.len());
    for (k, pair) in records.windows(2).enumerate() {
        let state = State::new(&pair[0].q, &pair[0].qd).unwrap();
        let next = state.advanced(&pair[0].qdd, park.dt()).unwrap();
        assert_eq!(
            (next.q(), next.qd()),
            (&pair[1].q[..], &pair[1].qd[..]),
            "step {k}"
        );
    }
    assert!(records.iter().any(|r| r.qdd.iter().any(|&u| u != 0.0)));
}
