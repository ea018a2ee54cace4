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

/// The classical washout (default settings) on the same chain and
/// scenario, the baseline of [`cue`]; it reads the DoF roles from the
/// chain's definition (its stages).
pub fn washout(
    scenario: studies::Scenario,
) -> Result<studies::Metrics, Box<dyn std::error::Error>> {
    let chain = &rail_hexapod::exact::CHAIN;
    let definition = kinematics_gen::parse_config(
        include_str!("../rail-hexapod.toml"),
        std::path::Path::new("rail-hexapod.toml"),
    )?;
    let settings = washout::WashoutSettings::default();
    let reference = scenario.reference(settings.dt())?;
    let mut controller = washout::Washout::new(&definition, settings)?;
    let initial = mpc::State::neutral(rail_hexapod::exact::DOF)?;
    Ok(studies::simulate(chain, &mut controller, reference.samples(), &initial).metrics())
}

/// RMSE of the specific force over its three axes, m/s²:
/// `sqrt(rmse_x² + rmse_y² + rmse_z²)`.
pub fn f_rmse(m: &studies::Metrics) -> f64 {
    m.rmse[..3].iter().map(|r| r * r).sum::<f64>().sqrt()
}
