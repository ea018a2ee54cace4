//! Kinematic chains of driving-simulator motion systems.
//!
//! A [`ChainDef`] is a sequence of [`Stage`]s from ground to cabin (xy-drive,
//! yaw-drive, hexapod, generic prismatic and revolute joints, fixed
//! offsets), with workspace limits per DoF, the CRP offset and gravity. It
//! comes from a [`Preset`] (the three systems of Kolff et al.), a TOML file
//! ([`load_config`]) or code ([`ChainDef::builder`]).
//!
//! [`derive`] produces, symbolically, the MRP pose, body rates `ω`, `ω̇` and
//! the specific force at the MRP and the CRP in a [`Variant`]; the
//! `Builder` (feature `emit`, as `generate_source`) writes them as allocation-free Rust with analytic sparse
//! Jacobians from a build script, each module with a `pub static CHAIN`
//! that implements `cuegen_runtime::Chain` (the trait the MPC takes), and
//! [`TapeChain`] evaluates the same functions at run time ([`RuntimeChain`]:
//! the same as a `cuegen_runtime::Chain`).
//!
//! Conventions (docs/CONVENTIONS.md): x forward, y left, z up; intrinsic
//! z-y'-x'' Euler angles `R_IB = Rz(ψ) Ry(θ) Rx(φ)`; `S(ω) = R_IBᵀ Ṙ_IB`;
//! `f = R_IBᵀ (p̈ + [0, 0, g])`.
#![warn(missing_docs)]

#[cfg(feature = "emit")]
mod builder;
mod chain;
mod config;
mod derive;
mod error;
mod functions;
#[cfg(feature = "emit")]
mod generate;
mod layout;
mod legs;
mod preset;
mod runtime_chain;
mod stage;
mod tape_chain;
mod variant;

#[cfg(feature = "emit")]
pub use builder::{compile_presets, Builder};
pub use chain::{ChainBuilder, ChainDef, Dof, DofLimits, Range, MAX_PITCH};
pub use config::{load_config, parse_config};
pub use cuegen_runtime::{HexapodLimits, LegOutputs, Outputs};
pub use derive::{derive, derive_legs, Kinematics, LegKinematics, Symbols, Vec3};
pub use error::{ChainError, ConfigError, Error};
#[cfg(feature = "emit")]
pub use generate::generate_source;
pub use layout::UnsupportedLayout;
pub use legs::{DofReach, HexapodGeometry, LegBound, LegStop, Reach};
pub use preset::{Preset, UnknownPreset};
pub use runtime_chain::RuntimeChain;
pub use stage::{Axis, DofKind, Stage, X, Y, Z};
pub use tape_chain::TapeChain;
pub use variant::{UnknownVariant, Variant};
