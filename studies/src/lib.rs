//! Motion-cueing studies on the controller of `cuegen-mpc`: what a study
//! drives a controller with, the closed loop, and how a run is judged.
//!
//! - References: [`Reference`] (vehicle motion at the driver's head,
//!   sampled at a fixed step), the built-in [`Scenario`]s on a vehicle
//!   model ([`Trajectory`], [`Pose`]), recorded drives in CSV
//!   ([`read_reference`], [`write_reference_csv`]), and what a loop reads
//!   of them ([`ReferenceWindows`], [`Repeated`]).
//! - The closed loop: [`simulate_with`] runs any [`mpc::MotionCueing`]
//!   (the MPC, the washout) on a plant chain, integrated exactly as the
//!   double integrator it commands, and shows every step to an
//!   [`Observer`]: [`Recorder`] ([`simulate`]) keeps them all, [`Tally`]
//!   counts in bounded memory, [`Pacer`] sleeps to the wall clock.
//! - Judging a run: [`Metrics`] (tracking, workspace, [`Smoothness`]:
//!   content above 3 Hz and jerk, false rotation, deadline misses, step
//!   times), [`Perceived`] (the cues as the vestibular models perceive
//!   them, against the perception thresholds), [`percentile`].
//! - Tuning the washout baseline as a study would (`tune_washout`, feature
//!   `tune`: argmin).
//!
//! # Example
//!
//! ```
//! use kinematics_gen::{Preset, Variant};
//! use mpc::{Mpc, Settings, State};
//! use studies::{simulate, Scenario};
//!
//! let chain = presets::chain(Preset::Hexapod.name(), Variant::Exact.name()).unwrap();
//! let settings = Settings::default();
//! let reference = Scenario::Braking.reference(settings.dt()).unwrap();
//! let mut mpc = Mpc::new(chain, settings).unwrap();
//! let neutral = State::neutral(chain.dof_names().len()).unwrap();
//! let run = simulate(chain, &mut mpc, &reference.samples()[..20], &neutral);
//! assert_eq!(run.records().len(), 20);
//! assert_eq!(run.metrics().fallbacks, 0);
//! ```
#![warn(missing_docs)]

mod highpass;
mod metrics;
mod observer;
mod perceived;
mod reference;
mod reference_input;
mod scenario;
mod simulate;
mod smoothness;
mod stats;
mod tally;
#[cfg(feature = "tune")]
mod tuning;
mod vehicle;
mod windows;

/// The controller's exact double integrator, by the names the studies use.
mod integrator {
    pub(crate) use mpc::{integrate as step, position_range};
}

pub use metrics::{Metrics, MetricsSettings, MetricsSettingsBuilder, LEG_NAMES};
pub use observer::{LegStep, Observer, Pacer, Step};
pub use perceived::Perceived;
pub use reference::{Reference, ReferenceError};
pub use reference_input::{
    read_reference, read_reference_csv, write_reference_csv, ReferenceInputError,
};
pub use scenario::{ParseScenarioError, Scenario};
pub use simulate::{simulate, simulate_with, Record, Recorder, Simulation};
pub use smoothness::Smoothness;
pub use stats::percentile;
pub use tally::Tally;
#[cfg(feature = "tune")]
pub use tuning::{tracking_cost, tune_washout, Tuning, TuningSettings, TuningSettingsBuilder};
pub use vehicle::{Pose, Trajectory};
pub use windows::{ReferenceWindows, Repeated};
