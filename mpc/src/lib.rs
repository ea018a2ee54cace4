//! Model-predictive motion cueing on generated kinematic chains, solved with
//! Clarabel.
#![warn(missing_docs)]

mod chain;
mod command;
mod csc;
mod cueing;
mod error;
mod generated;
mod integrator;
mod metrics;
mod mpc;
mod objective;
mod plan;
mod problem;
mod reference;
mod reference_input;
mod runtime_chain;
mod safety;
mod scenario;
mod settings;
mod simulate;
mod state;
mod vehicle;
mod washout;

pub use chain::{Chain, Limits};
pub use command::{Command, FallbackAction, FallbackReason, QpFailure, Status};
pub use cueing::MotionCueing;
pub use error::Error;
pub use generated::{presets, GeneratedChain, MrpChain};
pub use integrator::{position_range, step as integrate};
pub use metrics::Metrics;
pub use mpc::{Mpc, Stats};
pub use plan::Plan;
pub use reference::{Reference, ReferenceError};
pub use reference_input::{
    read_reference, read_reference_csv, write_reference_csv, ReferenceInputError,
};
pub use runtime_chain::RuntimeChain;
pub use scenario::{ParseScenarioError, Scenario};
pub use settings::{Mode, Settings, SettingsBuilder, Weights};
pub use simulate::{simulate, simulate_with_progress, Record, Simulation};
pub use state::{State, MAX_DOF};
pub use vehicle::{Pose, Trajectory};
pub use washout::{Washout, WashoutSettings};
