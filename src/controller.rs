//! The cueing algorithms a run can use, built the same way for every
//! command: an MPC mode (directly or pipelined over a worker thread) or
//! the washout baseline.

use std::time::Duration;
use strum::{Display, EnumString, IntoStaticStr, VariantArray, VariantNames};

use kinematics_gen::Variant;
use mpc::{Command, Mode, MotionCueing, Mpc, Pipelined, Settings, State, StepTimes};
use washout::Washout;

use crate::chain_source::{LoadedChain, ResolvedChain};
use crate::error::Error;

/// A cueing algorithm to run.
///
/// # Example
///
/// ```
/// use cuegen::controller::CueMode;
/// assert_eq!("washout".parse::<CueMode>().unwrap(), CueMode::Washout);
/// assert_eq!(CueMode::ALL.len(), 6);
/// assert!("fast".parse::<CueMode>().unwrap_err().to_string().contains("rti, sqp"));
/// ```
#[derive(
    Clone,
    Copy,
    Debug,
    PartialEq,
    Eq,
    Hash,
    Display,
    EnumString,
    IntoStaticStr,
    VariantArray,
    VariantNames,
)]
#[strum(
    serialize_all = "kebab-case",
    parse_err_ty = UnknownMode,
    parse_err_fn = UnknownMode::new
)]
pub enum CueMode {
    /// MPC, one QP per step along the shifted plan.
    Rti,
    /// MPC iterated to convergence on the nonlinear chain.
    Sqp,
    /// MPC linearised once about neutral.
    Lti,
    /// MPC that ignores the CRP offset.
    Mrp,
    /// Classical washout filter with tilt coordination, with the chain's
    /// washout parameters ([`ResolvedChain::washout`]: a preset's global
    /// tuning).
    Washout,
    /// The washout with the per-scenario oracle tuning of the run's
    /// scenario ([`ResolvedChain::oracle`]).
    WashoutOracle,
}

/// A mode name that is not one of [`CueMode`]'s.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("unknown mode `{0}`: expected one of {names}", names = <CueMode as strum::VariantNames>::VARIANTS.join(", "))]
pub struct UnknownMode(pub String);

impl UnknownMode {
    fn new(name: &str) -> Self {
        UnknownMode(name.to_owned())
    }
}

impl CueMode {
    /// Every mode, MPC modes first.
    pub const ALL: &'static [CueMode] = <CueMode as VariantArray>::VARIANTS;

    /// Name on the command line (`rti`).
    pub fn name(self) -> &'static str {
        self.into()
    }

    /// The MPC mode, or `None` for the washout filter.
    pub fn mpc_mode(self) -> Option<Mode> {
        match self {
            CueMode::Rti => Some(Mode::Rti),
            CueMode::Sqp => Some(Mode::Sqp),
            CueMode::Lti => Some(Mode::Lti),
            CueMode::Mrp => Some(Mode::Mrp),
            CueMode::Washout | CueMode::WashoutOracle => None,
        }
    }

    /// What a run of this mode with `settings` tracks: the settings'
    /// objective for an MPC mode, the physical cues for the washout.
    pub fn objective(self, settings: &mpc::Settings) -> mpc::CueObjective {
        match self.mpc_mode() {
            Some(_) => settings.objective(),
            None => mpc::CueObjective::Physical,
        }
    }
}

/// A controller of any [`CueMode`] on an owned chain, with the timings an
/// observer of the loop can read from it.
pub enum Controller {
    /// An MPC stepped on the loop's thread.
    Mpc(Box<Mpc<LoadedChain>>),
    /// An MPC one tick ahead in a worker thread ([`mpc::Pipelined`]).
    Pipelined(Box<Pipelined<LoadedChain>>),
    /// The washout filter.
    Washout(Box<Washout>),
}

impl Controller {
    /// The controller of `mode` on the exact variant of `chain`: `settings`
    /// apply to the MPC modes (their step also sets the washout filter's,
    /// whose parameters are the chain's [`ResolvedChain::washout`]),
    /// `pipelined` runs an MPC mode in a worker thread (the washout filter
    /// always runs directly).
    pub fn new(
        chain: &ResolvedChain,
        mode: CueMode,
        settings: &Settings,
        pipelined: bool,
    ) -> Result<Self, Error> {
        Ok(match mode.mpc_mode() {
            Some(m) => {
                let mpc = Mpc::new(chain.chain(Variant::Exact)?, settings.clone().with_mode(m)?)?;
                if pipelined {
                    Controller::Pipelined(Box::new(Pipelined::new(mpc)?))
                } else {
                    Controller::Mpc(Box::new(mpc))
                }
            }
            None => {
                let dt = settings.dt();
                let tuning = match mode {
                    CueMode::WashoutOracle => {
                        chain.oracle().ok_or_else(|| Error::NoOracleTuning {
                            chain: chain.name().to_owned(),
                        })?
                    }
                    _ => chain.washout(),
                };
                let w = tuning.clone().dt(dt).build()?;
                let layout = chain.layout()?;
                let plant = chain.chain(Variant::Exact)?;
                Controller::Washout(Box::new(Washout::new(&plant, &layout, w)?))
            }
        })
    }

    /// Where the time of the last step went, for an MPC on this thread.
    pub fn phase_times(&self) -> Option<StepTimes> {
        match self {
            Controller::Mpc(m) => Some(m.last_step_times()),
            _ => None,
        }
    }

    /// The worker's time on the command the last step applied, for a
    /// pipelined MPC.
    pub fn worker_time(&self) -> Option<Duration> {
        match self {
            Controller::Pipelined(p) => Some(p.last_solve_time()),
            _ => None,
        }
    }
}

impl MotionCueing for Controller {
    fn dt(&self) -> f64 {
        match self {
            Controller::Mpc(m) => m.dt(),
            Controller::Pipelined(p) => p.dt(),
            Controller::Washout(w) => w.dt(),
        }
    }

    fn step(&mut self, state: &State, reference: &[[f64; 6]]) -> Command {
        match self {
            Controller::Mpc(m) => m.step(state, reference),
            Controller::Pipelined(p) => p.step(state, reference),
            Controller::Washout(w) => w.step(state, reference),
        }
    }
}
