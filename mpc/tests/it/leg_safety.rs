//! The exact leg check: whatever the plan, no leg of a hexapod with a
//! geometry leaves its stroke or exceeds its speed, at any sample or
//! between samples, and the braking fallback keeps it so.

use kinematics_gen::{Preset, Variant};
use mpc::{integrate, Chain, LegOutputs, Mpc, Settings, State};
use studies::{simulate, Scenario};

/// Leg lengths and speeds at 20 points of every step of a run.
fn worst_legs(chain: &dyn Chain, records: &[studies::Record], dt: f64) -> (f64, f64, f64) {
    let legs = chain.legs().expect("a geometry");
    let l = *legs.leg_limits();
    let n = chain.dof();
    let mut jac = vec![0.0; legs.leg_jacobian_rows().len()];
    let mut out = LegOutputs::default();
    let (mut shortest, mut longest, mut fastest) = (f64::INFINITY, 0.0f64, 0.0f64);
    for r in records {
        for j in 0..=20 {
            let tau = dt * j as f64 / 20.0;
            let (mut q, mut qd) = (vec![0.0; n], vec![0.0; n]);
            for i in 0..n {
                (q[i], qd[i]) = integrate(r.q[i], r.qd[i], r.qdd[i], tau);
            }
            legs.eval_legs(&q, &qd, &r.qdd, &mut out, &mut jac);
            for i in 0..6 {
                shortest = shortest.min(out.length[i]);
                longest = longest.max(out.length[i]);
                fastest = fastest.max(out.velocity[i].abs());
            }
        }
    }
    (
        shortest - l.length_min,
        l.length_max - longest,
        l.velocity_max - fastest,
    )
}

/// The MPC planning on boxes only (no leg rows in its QP) on the
/// moog-class hexapod: the plans would push legs past their stroke, the
/// exact check turns them into fallbacks, and every leg stays inside its
/// stroke and speed limit throughout, between samples too.
#[test]
fn legs_stay_inside_whatever_the_plan() {
    let chain = presets::chain(Preset::MoogClass.name(), Variant::Exact.name())
        .expect("a generated preset");
    for scenario in [Scenario::Braking, Scenario::Corner] {
        let settings = Settings::builder().build().unwrap();
        let mut mpc = Mpc::new(chain, settings).unwrap();
        let reference = scenario.reference(0.05).unwrap();
        let sim = simulate(
            chain,
            &mut mpc,
            reference.samples(),
            &State::neutral(6).unwrap(),
        );
        let (short, long, speed) = worst_legs(chain, sim.records(), 0.05);
        println!(
            "{scenario}: margins {short:.4} m (min), {long:.4} m (max), {speed:.4} m/s; {} fallbacks",
            sim.metrics().fallbacks
        );
        assert!(short >= 0.0 && long >= 0.0 && speed >= 0.0, "{scenario}");
        assert_eq!(sim.metrics().limit_violations, 0);
    }
}
