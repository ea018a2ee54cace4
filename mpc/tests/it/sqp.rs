//! SQP against RTI on the MPC's own nonlinear cost.

use crate::common;

use common::{Hexapod, G};
use mpc::{Blocking, Mode, Mpc, Settings, State, Status};

fn plan_cost(mode: Mode, blocking: &Blocking, state: &State, window: &[[f64; 6]]) -> (f64, u32) {
    let settings = Settings::builder()
        .mode(mode)
        .horizon(30)
        .blocking(blocking.clone())
        .build()
        .unwrap();
    let mut mpc = Mpc::new(Hexapod::crp(), settings).unwrap();
    let cmd = mpc.step(state, window);
    assert_eq!(cmd.status(), Status::Solved, "{mode:?}");
    (mpc.plan_cost(window), cmd.qp_solves())
}

/// From the same states and references (tilted, rotating, with strong
/// lateral and yaw demands, so the chain is far from linear along the
/// first linearisation), the SQP plan never costs more than the RTI plan:
/// SQP's first iterate is the RTI plan and it keeps its cheapest iterate.
/// SQP also improves strictly somewhere, so the comparison is not vacuous.
/// On the uniform grid it converges within its iteration limit; on the
/// growing grid one case (j = 1) still lowers the cost by more than the
/// tolerance after the 20 QPs of the limit, so convergence is checked on
/// the uniform grid only.
#[test]
fn sqp_never_worse_than_rti() {
    for blocking in [Blocking::Uniform, Blocking::default()] {
        sqp_against_rti(&blocking);
    }
}

fn sqp_against_rti(blocking: &Blocking) {
    let mut improved = 0;
    for j in 0..6 {
        let s = j as f64 / 5.0;
        let state = State::new(
            &[
                0.05 * s,
                -0.1,
                0.02,
                0.25 - 0.1 * s,
                -0.2 + 0.08 * s,
                0.3 * s,
            ],
            &[0.1, 0.2 * s, 0.0, -0.3, 0.2, 0.4 - 0.3 * s],
        )
        .unwrap();
        let window: Vec<[f64; 6]> = (0..30)
            .map(|k| {
                let t = 0.05 * k as f64;
                [
                    2.0 * s,
                    -3.0 * (t + s).sin(),
                    G,
                    0.3 * t.cos(),
                    -0.2,
                    0.6 * s,
                ]
            })
            .collect();
        let (rti, _) = plan_cost(Mode::Rti, blocking, &state, &window);
        let (sqp, solves) = plan_cost(Mode::Sqp, blocking, &state, &window);
        println!("{blocking:?} case {j}: rti {rti:.6} sqp {sqp:.6} ({solves} QPs)");
        assert!(sqp <= rti, "{blocking:?} case {j}: {sqp} > {rti}");
        if *blocking == Blocking::Uniform {
            assert!(
                solves < Settings::default().sqp_max_iterations(),
                "case {j}"
            );
        }
        if sqp < rti * (1.0 - 1e-6) {
            improved += 1;
        }
    }
    assert!(improved > 0);
}
