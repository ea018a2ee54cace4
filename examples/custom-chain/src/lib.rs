//! A user's crate: its build script generates its own chains (a rail
//! hexapod from `rail-hexapod.toml`, a robot arm built in code), and
//! [`cue`] runs MPC motion cueing on the generated rail hexapod. The
//! README's "Using a chain from your own crate" quotes this file and
//! `build.rs` (checked by `tests/it/readme.rs`).

include!(concat!(env!("OUT_DIR"), "/chains.rs"));

/// MPC cueing of a built-in scenario on the generated rail hexapod, with
/// the default settings, from neutral: the metrics of the closed-loop run.
pub fn cue(scenario: studies::Scenario) -> Result<studies::Metrics, Box<dyn std::error::Error>> {
    let chain = &rail_hexapod::exact::CHAIN;
    let settings = mpc::Settings::default();
    let reference = scenario.reference(settings.dt())?;
    let mut controller = mpc::Mpc::new(chain, settings)?;
    let initial = mpc::State::neutral(rail_hexapod::exact::DOF)?;
    let run = studies::simulate(chain, &mut controller, reference.samples(), &initial);
    Ok(run.metrics())
}

/// The washout's view of the rail hexapod, stated in code: the hexapod's
/// six DoFs after the rail (the rail and the yaw table have no role and
/// are held at neutral), the head and gravity of the generated module.
pub fn layout() -> washout::Layout {
    washout::Layout {
        hexapod: Some([1, 2, 3, 4, 5, 6]),
        crp_offset: rail_hexapod::exact::CRP_OFFSET,
        gravity: rail_hexapod::exact::GRAVITY,
        ..washout::Layout::default()
    }
}

/// The classical washout (default settings) on the same chain and
/// scenario, the baseline of [`cue`], with the DoF roles of [`layout`].
pub fn washout(
    scenario: studies::Scenario,
) -> Result<studies::Metrics, Box<dyn std::error::Error>> {
    let chain = &rail_hexapod::exact::CHAIN;
    let settings = washout::WashoutSettings::default();
    let reference = scenario.reference(settings.dt())?;
    let mut controller = washout::Washout::new(chain, &layout(), settings)?;
    let initial = mpc::State::neutral(rail_hexapod::exact::DOF)?;
    Ok(studies::simulate(chain, &mut controller, reference.samples(), &initial).metrics())
}

/// RMSE of the specific force over its three axes, m/s²:
/// `sqrt(rmse_x² + rmse_y² + rmse_z²)`.
pub fn f_rmse(m: &studies::Metrics) -> f64 {
    m.rmse[..3].iter().map(|r| r * r).sum::<f64>().sqrt()
}
