//! Errors of chain definition, configuration files and code generation.

use std::path::PathBuf;

pub use cuegen_runtime::ConfigError;

/// A chain definition that is not valid.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ChainError {
    /// A chain without stages.
    #[error("the chain has no stages")]
    NoStages,
    /// Two DoFs with one name.
    #[error("DoF name `{name}` is used twice")]
    DuplicateDof {
        /// The name.
        name: String,
    },
    /// A DoF name that is not an identifier.
    #[error("DoF name `{name}` must be non-empty ASCII letters, digits or `_`")]
    InvalidDofName {
        /// The name.
        name: String,
    },
    /// Limits or an order entry for a DoF the chain does not have.
    #[error("unknown DoF `{name}`")]
    UnknownDof {
        /// The name.
        name: String,
    },
    /// A DoF missing from an explicit DoF order.
    #[error("DoF `{name}` is missing from the DoF order")]
    MissingFromOrder {
        /// The name.
        name: String,
    },
    /// A rename list of the wrong length.
    #[error("stage `{stage}` has {expected} DoFs but {got} names were given")]
    RenameCount {
        /// Stage kind.
        stage: &'static str,
        /// DoFs of the stage.
        expected: usize,
        /// Names given.
        got: usize,
    },
    /// A DoF without limits.
    #[error("DoF `{name}` has no limits (position, velocity and acceleration are required)")]
    MissingLimits {
        /// The name.
        name: String,
    },
    /// A limit range with `min >= max`.
    #[error("DoF `{dof}`: {what} range is empty: min {min} >= max {max}")]
    EmptyRange {
        /// The DoF.
        dof: String,
        /// `position`, `velocity` or `acceleration`.
        what: &'static str,
        /// Lower bound.
        min: f64,
        /// Upper bound.
        max: f64,
    },
    /// A limit range that excludes the neutral value 0.
    #[error("DoF `{dof}`: {what} range must contain 0 (the neutral state)")]
    NeutralOutside {
        /// The DoF.
        dof: String,
        /// `position`, `velocity` or `acceleration`.
        what: &'static str,
    },
    /// A NaN or infinite number.
    #[error("{field}: numbers must be finite")]
    NonFinite {
        /// The field.
        field: String,
    },
    /// A pitch limit at or beyond the Euler-angle singularity.
    #[error(
        "DoF `{dof}`: pitch limit {limit_deg}° reaches the z-y'-x'' Euler singularity at ±90°"
    )]
    PitchSingularity {
        /// The pitch DoF.
        dof: String,
        /// The offending limit, degrees.
        limit_deg: f64,
    },
    /// A joint axis that is not a unit vector.
    #[error("DoF `{dof}`: axis {axis:?} must be a finite unit vector")]
    AxisNotUnit {
        /// The DoF.
        dof: String,
        /// The axis given.
        axis: [f64; 3],
    },
    /// A hexapod geometry quantity that must be positive.
    #[error("{field} must be positive, got {value}")]
    NotPositive {
        /// The field (`hexapod_geometry.leg_velocity`).
        field: String,
        /// The value given.
        value: f64,
    },
    /// A leg length range with `min >= max`.
    #[error("leg length range is empty: min {min} m >= max {max} m")]
    EmptyLegRange {
        /// Shortest leg, m.
        min: f64,
        /// Longest leg, m.
        max: f64,
    },
    /// A leg whose length at `q = 0` is not strictly inside the leg range.
    #[error(
        "leg {leg} is {length} m long at q = 0, not inside the leg length range ({min}, {max}) m"
    )]
    NeutralLegLength {
        /// The leg, 0..6.
        leg: usize,
        /// Its length at neutral, m.
        length: f64,
        /// Shortest leg, m.
        min: f64,
        /// Longest leg, m.
        max: f64,
    },
    /// Six legs that are linearly dependent at `q = 0`: the platform is
    /// singular (not held in some direction) at neutral.
    #[error(
        "the six legs are (nearly) linearly dependent at q = 0, so the platform is singular \
         there (smallest singular value of the scaled leg Jacobian {singular_value:e}): check for coincident \
         or coplanar joints"
    )]
    SingularGeometry {
        /// Smallest singular value of `∂l/∂q` at neutral, rotations scaled
        /// by the hexapod's size.
        singular_value: f64,
    },
    /// A hexapod geometry in a chain without a hexapod stage.
    #[error("a hexapod geometry is given but the chain has no hexapod stage")]
    GeometryWithoutHexapod,
    /// `hexapod_limits = "legs"` without a hexapod geometry to bound the
    /// hexapod.
    #[error("hexapod limits `legs` drop the hexapod's position boxes, which needs legs: give a [hexapod_geometry]")]
    LegLimitsWithoutGeometry,
    /// A hexapod geometry in a chain with several hexapod stages.
    #[error("a hexapod geometry is given but the chain has {count} hexapod stages: which one it belongs to is ambiguous")]
    GeometryHexapods {
        /// Hexapod stages of the chain.
        count: usize,
    },
    /// Negative or non-finite gravity.
    #[error("gravity must be finite and non-negative, got {value}")]
    Gravity {
        /// The value given.
        value: f64,
    },
}

/// Any failure of the build-script API.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// An invalid chain.
    #[error(transparent)]
    Chain(#[from] ChainError),
    /// An invalid configuration file.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// Code generation failed.
    #[error(transparent)]
    Codegen(#[from] codegen::Error),
    /// Reading or writing a file failed.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// `OUT_DIR` is not set and no output directory was given.
    #[error("OUT_DIR is not set: call from a build script or set an output directory")]
    NoOutDir,
}
