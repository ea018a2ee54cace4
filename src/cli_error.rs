//! Errors of the command-line tool, each keeping the error it comes from;
//! the exit code follows from the variant: 2 for bad input (arguments,
//! configuration and vehicle files, settings, a chain the controller
//! cannot run), 1 for a failure while running.

use std::path::PathBuf;

/// A failed command.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// A study or run that could not be set up or run.
    #[error(transparent)]
    Study(#[from] cuegen::Error),
    /// Controller or metric settings from the flags that are invalid.
    #[error(transparent)]
    Settings(#[from] mpc::Error),
    /// A chain that could not be generated.
    #[error(transparent)]
    Kinematics(#[from] kinematics_gen::Error),
    /// A flag's value out of its range.
    #[error("--{flag} must be {expected}, got {value}")]
    FlagRange {
        /// The flag, without dashes.
        flag: &'static str,
        /// What it must be.
        expected: &'static str,
        /// The value given.
        value: f64,
    },
    /// A flag's value that is not finite and positive
    /// ([`mpc::check_positive`]'s rule, through [`CliError::positive`]).
    #[error("--{flag} must be finite and > 0{unit}, got {value}")]
    NotPositive {
        /// The flag, without dashes.
        flag: &'static str,
        /// Its unit, after a space (` ms`), or empty.
        unit: &'static str,
        /// The value given.
        value: f64,
    },
    /// A list of values given to a flag that does not fit the chain.
    #[error("--{flag}: {problem}")]
    FlagList {
        /// The flag, without dashes.
        flag: &'static str,
        /// What is wrong with the list.
        problem: ListProblem,
    },
    /// A drive named by a flag that is not among the drives of the run.
    #[error("--{flag}: `{name}` is not one of the drives: {}", drives.join(", "))]
    UnknownDrive {
        /// The flag, without dashes.
        flag: &'static str,
        /// The name given.
        name: String,
        /// The drives' names.
        drives: Vec<String>,
    },
    /// Writing an output file failed.
    #[error("{}: {source}", path.display())]
    Write {
        /// The file or directory.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// Writing a CSV file failed.
    #[error("{}: {source}", path.display())]
    Csv {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: csv::Error,
    },
    /// Drawing a figure failed.
    #[error(transparent)]
    Plot(#[from] plot::PlotError),
    /// Serialising the JSON output failed.
    #[error(transparent)]
    Json(#[from] serde_json::Error),
    /// A key file that cannot be used.
    #[error(transparent)]
    Key(#[from] live::KeyError),
    /// `--allow` values that do not go together.
    #[error("--allow: {0}")]
    Allow(#[from] live::AllowError),
    /// A key given with a format that has no tags.
    #[error("--key needs --format cuegen: {format} packets carry no tag")]
    KeyFormat {
        /// The format given.
        format: live::Format,
    },
    /// Installing the SIGINT/SIGTERM handler failed.
    #[error("installing the signal handler: {0}")]
    Signal(std::io::Error),
}

/// What is wrong with a comma-separated list of numbers.
#[derive(Debug, PartialEq, thiserror::Error)]
pub enum ListProblem {
    /// An entry that does not parse.
    #[error("value {index} (`{text}`) is not a number")]
    NotANumber {
        /// 1-based position.
        index: usize,
        /// The entry.
        text: String,
    },
    /// A NaN or infinite entry.
    #[error("value {index} ({dof}) must be finite")]
    NonFinite {
        /// 1-based position.
        index: usize,
        /// The DoF it is for.
        dof: String,
    },
    /// The wrong number of entries.
    #[error("{given} values given, the chain has {} DoFs: {}", names.len(), names.join(","))]
    Count {
        /// Entries given.
        given: usize,
        /// The chain's DoF names.
        names: Vec<String>,
    },
}

impl CliError {
    /// `value` of `--flag` (in `unit`: ` ms`, ` s`, or empty) if it is
    /// finite and `> 0` (the rule of [`mpc::check_positive`]), else
    /// [`CliError::NotPositive`].
    pub fn positive(flag: &'static str, value: f64, unit: &'static str) -> Result<f64, CliError> {
        match mpc::check_positive(flag, value) {
            Ok(()) => Ok(value),
            Err(_) => Err(CliError::NotPositive { flag, unit, value }),
        }
    }

    /// The process exit code: 2 for input errors, 1 for runtime failures.
    pub fn exit_code(&self) -> u8 {
        if self.is_input() {
            2
        } else {
            1
        }
    }

    fn is_input(&self) -> bool {
        match self {
            CliError::Study(e) => match e {
                cuegen::Error::Kinematics(e) => kinematics_input(e),
                cuegen::Error::Controller(e) | cuegen::Error::Live(live::LiveError::Mpc(e)) => {
                    controller_input(e)
                }
                cuegen::Error::Config(_)
                | cuegen::Error::Reference(_)
                | cuegen::Error::ReferenceInput(_)
                | cuegen::Error::NoOracleTuning { .. }
                | cuegen::Error::NoGeometry { .. }
                | cuegen::Error::Live(live::LiveError::OutputRate { .. })
                | cuegen::Error::Live(live::LiveError::KeyFormat { .. }) => true,
                _ => false,
            },
            CliError::Settings(e) => controller_input(e),
            CliError::Kinematics(e) => kinematics_input(e),
            CliError::FlagRange { .. }
            | CliError::NotPositive { .. }
            | CliError::FlagList { .. }
            | CliError::UnknownDrive { .. }
            | CliError::Key(_)
            | CliError::Allow(_)
            | CliError::KeyFormat { .. } => true,
            CliError::Write { .. }
            | CliError::Signal(_)
            | CliError::Csv { .. }
            | CliError::Plot(_)
            | CliError::Json(_) => false,
        }
    }
}

/// A configuration file that cannot be read or describes no valid chain;
/// not code generation.
fn kinematics_input(e: &kinematics_gen::Error) -> bool {
    matches!(
        e,
        kinematics_gen::Error::Config(_)
            | kinematics_gen::Error::Chain(_)
            | kinematics_gen::Error::Io { .. }
    )
}

/// Settings out of range, or a chain the controller cannot run (too many
/// DoF, limits it cannot use, stages the washout filter cannot drive); not a failure
/// of the formulation or the solver's set-up.
fn controller_input(e: &mpc::Error) -> bool {
    matches!(
        e,
        mpc::Error::InvalidSetting { .. }
            | mpc::Error::InvalidLimit { .. }
            | mpc::Error::TooManyDof { .. }
            | mpc::Error::UnsupportedChain { .. }
            | mpc::Error::WeightValues { .. }
    )
}
