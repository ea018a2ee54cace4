//! Set-up errors: bad settings, limits, dimensions or chain patterns.
//!
//! Numerical outcomes of a step (solved, fallback used) are not errors; they
//! are reported in [`crate::Status`].

/// An input that the MPC, the washout filter or a [`crate::State`] cannot be
/// built from. Every variant carries the offending data.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A setting is out of its valid range.
    #[error("setting `{field}` = {value} is invalid: {reason}")]
    InvalidSetting {
        /// Name of the setting.
        field: &'static str,
        /// The rejected value.
        value: f64,
        /// What the value must satisfy.
        reason: &'static str,
    },
    /// A limit of the chain is unusable.
    #[error("limit `{field}` of DoF {dof} (`{name}`) is {value}: {reason}")]
    InvalidLimit {
        /// DoF index.
        dof: usize,
        /// DoF name.
        name: String,
        /// Limit field (`q_min`, `qd_max`, ...).
        field: &'static str,
        /// The rejected value.
        value: f64,
        /// What the limit must satisfy.
        reason: &'static str,
    },
    /// A vector has the wrong number of entries.
    #[error("`{what}` has {got} entries, expected {expected}")]
    DimensionMismatch {
        /// What was measured.
        what: &'static str,
        /// Required length.
        expected: usize,
        /// Actual length.
        got: usize,
    },
    /// The chain has more DoF than [`crate::MAX_DOF`].
    #[error("chain has {dof} DoF, at most {max} are supported")]
    TooManyDof {
        /// DoF of the chain.
        dof: usize,
        /// The supported maximum.
        max: usize,
    },
    /// A Jacobian pattern entry lies outside the 6 × 3·dof Jacobian or
    /// repeats an earlier entry.
    #[error("Jacobian entry {index} at (row {row}, col {col}) is outside 6 x {cols} or repeated")]
    InvalidJacobianPattern {
        /// Index of the entry in the pattern lists.
        index: usize,
        /// Its row.
        row: usize,
        /// Its column.
        col: usize,
        /// Number of Jacobian columns (3·dof).
        cols: usize,
    },
    /// A leg Jacobian pattern entry lies outside the 6 × dof Jacobian
    /// `∂l/∂q` or repeats an earlier entry.
    #[error(
        "leg Jacobian entry {index} at (row {row}, col {col}) is outside 6 x {cols} or repeated"
    )]
    InvalidLegPattern {
        /// Index of the entry in the pattern lists.
        index: usize,
        /// Its row (leg).
        row: usize,
        /// Its column (DoF).
        col: usize,
        /// Number of columns (dof).
        cols: usize,
    },
    /// A state value is not finite.
    #[error("state `{what}[{index}]` = {value} is not finite")]
    NonFiniteState {
        /// `q` or `qd`.
        what: &'static str,
        /// DoF index.
        index: usize,
        /// The value.
        value: f64,
    },
    /// `Mode::Mrp` was chosen but [`crate::Chain::mrp`] returned `None`.
    #[error("mode Mrp needs a chain whose `Chain::mrp` returns the MRP outputs")]
    MrpUnavailable,
    /// The MRP chain does not match the CRP chain.
    #[error("the MRP chain differs from the chain in `{what}`")]
    MrpMismatch {
        /// What differs (`dof`, `dof_names`, `limits`).
        what: &'static str,
    },
    /// The washout filter cannot drive this chain's stages.
    #[error("the washout filter cannot drive this chain: {reason}")]
    UnsupportedChain {
        /// Why.
        reason: &'static str,
    },
    /// The washout tuning's optimiser (argmin) failed.
    #[error("the washout tuning's optimiser failed: {0}")]
    Optimizer(String),
    /// A cost weight given the wrong number of values.
    #[error("weight `{weight}` takes {expected} value(s), got {got}")]
    WeightValues {
        /// The weight.
        weight: crate::weight_name::Weight,
        /// Values it takes (3 per body axis, or 1).
        expected: usize,
        /// Values given.
        got: usize,
    },
    /// Clarabel rejected the problem at set-up (a bug in the formulation).
    #[error("Clarabel set-up failed: {0}")]
    Solver(String),
}
