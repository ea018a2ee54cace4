//! The terminal condition: every plan ends in a state from which full
//! braking stops inside the limits, so the plan is safe beyond its horizon,
//! and even a very short horizon never leaves the workspace.

use crate::common;

use common::{limits, reference, Hexapod, REST};
use mpc::{Mpc, Settings, State};
use studies::simulate;

const DT: f64 = 0.05;

/// Applies the braking law `qdd = clamp(−qd/dt)` from `(q, qd)` with exact
/// integration until rest; returns the extreme positions reached, including
/// between samples (braking is monotone, so the samples bound them).
fn brake_extremes(mut q: f64, mut qd: f64, a: f64) -> (f64, f64) {
    let (mut lo, mut hi) = (q, q);
    while qd != 0.0 {
        let u = (-qd / DT).clamp(-a, a);
        q += DT * qd + 0.5 * DT * DT * u;
        qd += DT * u;
        if qd.abs() < 1e-15 {
            qd = 0.0;
        }
        lo = lo.min(q);
        hi = hi.max(q);
    }
    (lo, hi)
}

/// Under aggressive demands (5 m/s² surge, 1 rad/s roll-rate reversal), the
/// plan stays inside the limits and its terminal state satisfies
/// `qd² ≤ 2a(q_max − q)` and `qd² ≤ 2a(q − q_min)` and brakes to rest inside
/// the limits in simulation.
#[test]
fn plans_end_stoppable() {
    let chain = Hexapod::crp();
    let lim = limits();
    let mut mpc = Mpc::new(&chain, Settings::default()).unwrap();
    let mut window = vec![REST; 40];
    let mut state = State::neutral(6).unwrap();
    for step in 0..60 {
        for (k, row) in window.iter_mut().enumerate() {
            let t = (step + k) as f64 * DT;
            row[0] = 5.0;
            row[3] = if t < 1.5 { 1.0 } else { -1.0 };
        }
        let cmd = mpc.step(&state, &window);
        assert!(
            !cmd.status().is_fallback(),
            "step {step}: {:?}",
            cmd.status()
        );
        let plan = mpc.plan();
        let m = plan.stages();
        for i in 0..6 {
            for k in 0..=m {
                assert!(plan.q(k)[i] >= lim.q_min[i] && plan.q(k)[i] <= lim.q_max[i]);
            }
            let (q, qd) = (plan.q(m)[i], plan.qd(m)[i]);
            let a = lim.qdd_max[i];
            assert!(qd * qd <= 2.0 * a * (lim.q_max[i] - q), "dof {i}");
            assert!(qd * qd <= 2.0 * a * (q - lim.q_min[i]), "dof {i}");
            let (lo, hi) = brake_extremes(q, qd, a);
            assert!(
                lo >= lim.q_min[i] && hi <= lim.q_max[i],
                "dof {i}: {lo} {hi}"
            );
        }
        let q: Vec<f64> = (0..6).map(|i| plan.q(1)[i]).collect();
        let qd: Vec<f64> = (0..6).map(|i| plan.qd(1)[i]).collect();
        state = State::new(&q, &qd).unwrap();
    }
}

/// With a horizon of three steps (0.15 s) only the terminal set keeps the
/// MPC from running into the limits under a sustained 5 m/s² demand; it
/// never does, and never needs a fallback.
#[test]
fn short_horizon_stays_inside() {
    let chain = Hexapod::crp();
    let settings = Settings::builder().horizon(3).build().unwrap();
    let mut mpc = Mpc::new(&chain, settings).unwrap();
    let refs = reference(200, DT, |_| {
        let mut r = REST;
        r[0] = 5.0;
        r[1] = -5.0;
        r
    });
    let m = simulate(&chain, &mut mpc, &refs, &State::neutral(6).unwrap()).metrics();
    println!("workspace use {:?}", m.workspace_use);
    assert_eq!(m.limit_violations, 0);
    assert_eq!(m.fallbacks, 0);
    // It does use the range: the surge DoF reaches a limit region.
    assert!(m.workspace_use[0] > 0.9);
}
