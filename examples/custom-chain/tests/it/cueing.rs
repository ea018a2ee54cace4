//! MPC cueing on the chain this crate generates in its build script: inside
//! the limits, no fallbacks, and a specific force closer to the vehicle's
//! than the classical washout gives on the same chain.

use custom_chain_example::{cue, f_rmse, washout};
use studies::Scenario;

#[test]
fn mpc_on_the_generated_rail_hexapod_beats_the_washout() {
    for scenario in [Scenario::Corner, Scenario::LaneChange] {
        let m = cue(scenario).unwrap();
        let w = washout(scenario).unwrap();
        println!(
            "{}: f RMSE MPC {:.3}, washout {:.3} m/s²",
            scenario.name(),
            f_rmse(&m),
            f_rmse(&w)
        );
        assert_eq!(m.limit_violations, 0, "{}", scenario.name());
        assert_eq!(m.fallbacks, 0, "{}", scenario.name());
        assert!(m.workspace_use.iter().all(|&u| u <= 1.0));
        // Measured: corner 1.06 vs 3.08, lane change 0.90 vs 3.39 m/s².
        assert!(f_rmse(&m) < 0.5 * f_rmse(&w), "{}", scenario.name());
    }
}
