//! Closed-loop motion cueing runs: a chain, a reference, a controller
//! (an MPC mode or the washout baseline), simulated with the exact chain as
//! the plant.

use std::fmt;
use std::path::{Path, PathBuf};
use std::str::FromStr;

use kinematics_gen::{Preset, Variant};
use mpc::{
    Chain, GeneratedChain, Mode, MotionCueing, Mpc, Reference, RuntimeChain, Scenario,
    SettingsBuilder, Simulation, State, Washout, WashoutSettings,
};

/// A cueing algorithm to run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum CueMode {
    /// MPC, one QP per step along the shifted plan.
    Rti,
    /// MPC iterated to convergence on the nonlinear chain.
    Sqp,
    /// MPC linearised once about neutral.
    Lti,
    /// MPC that ignores the CRP offset.
    Mrp,
    /// Classical washout filter with tilt coordination.
    Washout,
}

impl CueMode {
    /// Every mode, MPC modes first.
    pub const ALL: [CueMode; 5] = [
        CueMode::Rti,
        CueMode::Sqp,
        CueMode::Lti,
        CueMode::Mrp,
        CueMode::Washout,
    ];

    /// Name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            CueMode::Rti => "rti",
            CueMode::Sqp => "sqp",
            CueMode::Lti => "lti",
            CueMode::Mrp => "mrp",
            CueMode::Washout => "washout",
        }
    }

    fn mpc_mode(self) -> Option<Mode> {
        match self {
            CueMode::Rti => Some(Mode::Rti),
            CueMode::Sqp => Some(Mode::Sqp),
            CueMode::Lti => Some(Mode::Lti),
            CueMode::Mrp => Some(Mode::Mrp),
            CueMode::Washout => None,
        }
    }
}

impl fmt::Display for CueMode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for CueMode {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        CueMode::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| {
                format!("unknown mode `{s}`: expected one of rti, sqp, lti, mrp, washout")
            })
    }
}

/// The chain a run uses: a preset's generated code or a configuration file
/// through the tape interpreter (exact variant).
pub fn load_chain(preset: Option<Preset>, config: Option<&Path>) -> Result<Box<dyn Chain>, String> {
    match (preset, config) {
        (Some(p), _) => Ok(Box::new(GeneratedChain::new(p, Variant::Exact))),
        (None, Some(path)) => {
            let def = kinematics_gen::load_config(path).map_err(|e| e.to_string())?;
            Ok(Box::new(
                RuntimeChain::new(&def, Variant::Exact).map_err(|e| e.to_string())?,
            ))
        }
        (None, None) => Err("give --preset NAME or --config FILE".into()),
    }
}

/// Where the vehicle motion comes from.
#[derive(Clone, Debug, PartialEq)]
pub enum ReferenceSource {
    /// A built-in scenario.
    Scenario(Scenario),
    /// A CSV file (`t, f_x, f_y, f_z, omega_x, omega_y, omega_z`).
    Csv(PathBuf),
}

impl ReferenceSource {
    /// Name for reports: the scenario name or the file name.
    pub fn name(&self) -> String {
        match self {
            ReferenceSource::Scenario(s) => s.name().to_owned(),
            ReferenceSource::Csv(p) => p.display().to_string(),
        }
    }

    /// The reference sampled at `dt`.
    pub fn load(&self, dt: f64) -> Result<Reference, String> {
        match self {
            ReferenceSource::Scenario(s) => s.reference(dt).map_err(|e| e.to_string()),
            ReferenceSource::Csv(p) => mpc::read_reference_csv(p, dt).map_err(|e| e.to_string()),
        }
    }
}

/// The controller of `mode` on `chain`; `settings` apply to the MPC modes
/// (their step also sets the washout filter's step).
pub fn controller<'c>(
    chain: &'c dyn Chain,
    mode: CueMode,
    settings: &SettingsBuilder,
) -> Result<Box<dyn MotionCueing + 'c>, mpc::Error> {
    match mode.mpc_mode() {
        Some(m) => {
            let s = settings.clone().mode(m).build()?;
            Ok(Box::new(Mpc::new(chain, s)?))
        }
        None => {
            let w = WashoutSettings {
                dt: settings.clone().build()?.dt(),
                ..WashoutSettings::default()
            };
            Ok(Box::new(Washout::new(chain, w)?))
        }
    }
}

/// Runs `mode` on `chain` over `reference` from the neutral state, calling
/// `progress(k)` after step `k`.
pub fn run(
    chain: &dyn Chain,
    reference: &Reference,
    mode: CueMode,
    settings: &SettingsBuilder,
    progress: &mut dyn FnMut(usize),
) -> Result<Simulation, mpc::Error> {
    let mut c = controller(chain, mode, settings)?;
    let initial = State::neutral(chain.dof())?;
    Ok(mpc::simulate_with_progress(
        chain,
        c.as_mut(),
        reference.samples(),
        &initial,
        progress,
    ))
}

/// Steps whose fallback was caused by Clarabel not solving the QP.
pub fn solver_failures(sim: &Simulation) -> usize {
    sim.records()
        .iter()
        .filter(|r| {
            matches!(
                r.status,
                mpc::Status::Fallback {
                    reason: mpc::FallbackReason::SolverFailed(_),
                    ..
                }
            )
        })
        .count()
}
