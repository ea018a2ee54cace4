//! The interface between generated kinematic chains and their users.
//!
//! `kinematics-gen` writes, for every chain and variant, a module of
//! allocation-free functions and a `pub static CHAIN` that implements
//! [`Chain`]; the tape interpreter implements it for chains that exist only
//! at run time; the MPC (`cuegen-mpc`) takes any implementation. Generated
//! code refers to this crate as `::cuegen_runtime`, so a crate that
//! includes generated chains lists it in `[dependencies]` (and
//! `kinematics-gen` in `[build-dependencies]`), as a crate using prost
//! lists `prost` next to `prost-build`.
//!
//! Conventions (docs/CONVENTIONS.md): body frame x forward, y left, z up;
//! outputs `y = [f_crp (3), omega (3)]`, the specific force at the driver's
//! head (CRP) in m/s² including gravity (`f_z ≈ +9.81` at rest) and the
//! body rates in rad/s. A chain whose hexapod has a geometry also offers its
//! six legs ([`Chain::legs`], [`Legs`]): lengths, rates, `∂l/∂q` and the leg
//! limits.
//!
//! # Example
//!
//! A one-DoF surge sled, written by hand:
//!
//! ```
//! use cuegen_runtime::{Chain, Limits};
//! struct Sled(Limits);
//! impl Chain for Sled {
//!     fn dof(&self) -> usize { 1 }
//!     fn dof_names(&self) -> &[&str] { &["x"] }
//!     fn limits(&self) -> &Limits { &self.0 }
//!     fn jacobian_rows(&self) -> &[usize] { &[0] }
//!     fn jacobian_cols(&self) -> &[usize] { &[2] } // ∂f_x/∂qdd
//!     fn eval(&self, _: &[f64], _: &[f64], qdd: &[f64], y: &mut [f64; 6]) {
//!         *y = [qdd[0], 0.0, 9.81, 0.0, 0.0, 0.0];
//!     }
//!     fn eval_with_jacobian(&self, q: &[f64], qd: &[f64], qdd: &[f64], y: &mut [f64; 6], jac: &mut [f64]) {
//!         self.eval(q, qd, qdd, y);
//!         jac[0] = 1.0;
//!     }
//! }
//! let sled = Sled(Limits::from_slices(&[-1.0], &[1.0], &[-2.0], &[2.0], &[-5.0], &[5.0]));
//! let mut y = [0.0; 6];
//! sled.eval(&[0.0], &[0.0], &[1.5], &mut y);
//! assert_eq!(y[0], 1.5);
//! ```
#![warn(missing_docs)]

mod chain;
mod config_error;
mod euler;
mod layout;
mod legs;
mod limits;
mod outputs;

pub use chain::{state_arrays, Chain};
pub use config_error::ConfigError;
pub use euler::{body_rates, euler_rates};
pub use layout::{HexapodJoints, Layout};
pub use legs::{HexapodLimits, LegLimits, LegOutputs, Legs};
pub use limits::Limits;
pub use outputs::Outputs;
