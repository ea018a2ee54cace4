//! Why a study could not run: the errors of the crates it drives, each
//! kept whole so that callers can tell bad input from a failure.

/// A study or closed-loop run that could not be set up or run.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A chain that could not be loaded or compiled (a configuration file,
    /// its chain, reading it, code generation).
    #[error(transparent)]
    Kinematics(#[from] kinematics_gen::Error),
    /// An invalid `[mpc]` or `[washout]` table in a configuration file.
    #[error(transparent)]
    Config(#[from] kinematics_gen::ConfigError),
    /// Settings, limits or a chain the controller cannot be built from.
    #[error(transparent)]
    Controller(#[from] mpc::Error),
    /// A vehicle reference that cannot be sampled at the step asked for.
    #[error(transparent)]
    Reference(#[from] studies::ReferenceError),
    /// A vehicle CSV file that cannot be read.
    #[error(transparent)]
    ReferenceInput(#[from] studies::ReferenceInputError),
    /// The `washout-oracle` mode on a chain and drive without a committed
    /// per-scenario tuning (it has one for each preset on each built-in
    /// scenario).
    #[error("washout-oracle: no oracle tuning of `{chain}` for this drive (only presets on built-in scenarios have one; tune one with `cuegen tune-washout --scenario` and pass it to the washout mode with --washout)")]
    NoOracleTuning {
        /// The chain's name.
        chain: String,
    },
    /// A study of the legs on a chain without a hexapod geometry.
    #[error("chain `{chain}` has no [hexapod_geometry]: its legs are not known (see kinematics-gen/configs/moog-class.toml)")]
    NoGeometry {
        /// The chain's name.
        chain: String,
    },
    /// A live run whose sockets could not be opened.
    #[error(transparent)]
    Live(#[from] live::LiveError),
}
