//! Command-line arguments.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};
use kinematics_gen::{Preset, Variant};

/// Kinematic chains and model-predictive motion cueing for driving
/// simulators.
#[derive(Parser, Debug)]
#[command(name = "cuegen", version, about)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Subcommand, Debug)]
pub enum Command {
    /// Print or write the generated Rust of a chain.
    Generate(GenerateArgs),
    /// Evaluate a chain at one state: f_C, f_M, ω, ω̇ and the Jacobian.
    Eval(EvalArgs),
    /// Time the generated chains and the tape interpreter.
    Bench(BenchArgs),
    /// Reproduce the paper's simulations (Figs. 4-6) and compare variants.
    Paper(PaperArgs),
    /// Run motion cueing in closed loop on a scenario or a CSV file.
    Cue(CueArgs),
    /// Long closed-loop run (urban scenario on repeat): failures, limits,
    /// step-time drift and memory.
    Soak(SoakArgs),
    /// Compare kinematic models or cueing modes.
    #[command(subcommand)]
    Compare(CompareCommand),
}

/// What `cuegen compare` compares.
#[derive(Subcommand, Debug)]
pub enum CompareCommand {
    /// The `paper` and `small-angle` variants against `exact` over amplitude
    /// sweeps of the rotational DoFs.
    Kinematics(CompareKinematicsArgs),
    /// Every cueing mode on every scenario in closed loop.
    Cueing(CompareCueingArgs),
}

/// Arguments of `cuegen compare cueing`.
#[derive(Args, Debug)]
pub struct CompareCueingArgs {
    /// Only this preset (default: every preset).
    #[arg(long, value_parser = parse_preset)]
    pub preset: Option<Preset>,
    /// Only this scenario (default: every scenario).
    #[arg(long, value_parser = parse_scenario)]
    pub scenario: Option<mpc::Scenario>,
    /// Controller settings.
    #[command(flatten)]
    pub controller: ControllerArgs,
    /// Directory for CSV files and plots.
    #[arg(long, default_value = "out/compare", value_name = "DIR")]
    pub out: PathBuf,
    /// Print one JSON object instead of tables.
    #[arg(long)]
    pub json: bool,
}

/// An optional chain: a preset or a configuration file (default: every
/// preset).
#[derive(Args, Debug, Clone)]
#[group(required = false, multiple = false)]
pub struct OptionalChain {
    /// A built-in system: hexapod, ruby-space, sapphire-space.
    #[arg(long, value_parser = parse_preset)]
    pub preset: Option<Preset>,
    /// A TOML configuration file.
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
}

/// Arguments of `cuegen compare kinematics`.
#[derive(Args, Debug)]
pub struct CompareKinematicsArgs {
    /// The chain (default: every preset).
    #[command(flatten)]
    pub chain: OptionalChain,
    /// Directory for CSV files and plots.
    #[arg(long, default_value = "out/compare", value_name = "DIR")]
    pub out: PathBuf,
    /// Print one JSON object instead of tables.
    #[arg(long)]
    pub json: bool,
}

/// Which chain: a preset or a configuration file.
#[derive(Args, Debug, Clone)]
#[group(required = true, multiple = false)]
pub struct ChainSource {
    /// A built-in system: hexapod, ruby-space, sapphire-space.
    #[arg(long, value_parser = parse_preset)]
    pub preset: Option<Preset>,
    /// A TOML configuration file (see configs/ for examples).
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
}

fn parse_preset(s: &str) -> Result<Preset, String> {
    s.parse()
        .map_err(|e: kinematics_gen::UnknownPreset| e.to_string())
}

fn parse_variant(s: &str) -> Result<Variant, String> {
    s.parse()
        .map_err(|e: kinematics_gen::UnknownVariant| e.to_string())
}

/// Arguments of `cuegen generate`.
#[derive(Args, Debug)]
pub struct GenerateArgs {
    /// The chain.
    #[command(flatten)]
    pub chain: ChainSource,
    /// Kinematic variant: exact, paper, small-angle.
    #[arg(long, default_value = "exact", value_parser = parse_variant)]
    pub variant: Variant,
    /// Write to this file instead of standard output.
    #[arg(short, long, value_name = "FILE")]
    pub output: Option<PathBuf>,
}

/// Arguments of `cuegen eval`.
#[derive(Args, Debug)]
pub struct EvalArgs {
    /// The chain.
    #[command(flatten)]
    pub chain: ChainSource,
    /// Kinematic variant: exact, paper, small-angle.
    #[arg(long, default_value = "exact", value_parser = parse_variant)]
    pub variant: Variant,
    /// Positions, comma-separated in DoF order (m, rad); default all zero.
    #[arg(long, value_name = "a,b,…", allow_hyphen_values = true)]
    pub q: Option<String>,
    /// Velocities (m/s, rad/s); default all zero.
    #[arg(long, value_name = "a,b,…", allow_hyphen_values = true)]
    pub qd: Option<String>,
    /// Accelerations (m/s², rad/s²); default all zero.
    #[arg(long, value_name = "a,b,…", allow_hyphen_values = true)]
    pub qdd: Option<String>,
    /// Print one JSON object instead of tables.
    #[arg(long)]
    pub json: bool,
}

/// Arguments of `cuegen bench`.
#[derive(Args, Debug)]
pub struct BenchArgs {
    /// Print one JSON object instead of tables.
    #[arg(long)]
    pub json: bool,
    /// Approximate wall time per measured function, seconds.
    #[arg(long, default_value_t = 0.3)]
    pub seconds: f64,
    /// Skip the MPC timings (about two minutes).
    #[arg(long)]
    pub skip_mpc: bool,
    /// Time the MPC only on this preset (default: every preset).
    #[arg(long, value_parser = parse_preset)]
    pub preset: Option<Preset>,
    /// QP grids to time the MPC on (repeatable): uniform, growing, growing:R
    /// or block lengths like 1,1,2,4 (summing to each N). Default: growing.
    #[arg(long)]
    pub blocking: Vec<mpc::Blocking>,
}

/// Arguments of `cuegen paper`.
#[derive(Args, Debug)]
pub struct PaperArgs {
    /// Directory for CSV files and plots.
    #[arg(long, default_value = "out/paper", value_name = "DIR")]
    pub out: PathBuf,
    /// Print one JSON object instead of tables.
    #[arg(long)]
    pub json: bool,
}

fn parse_mode(s: &str) -> Result<cuegen::cue::CueMode, String> {
    s.parse()
}

fn parse_scenario(s: &str) -> Result<mpc::Scenario, String> {
    s.parse()
        .map_err(|e: mpc::ParseScenarioError| e.to_string())
}

/// Where the vehicle motion comes from.
#[derive(Args, Debug, Clone)]
#[group(required = true, multiple = false)]
pub struct ReferenceArgs {
    /// A built-in scenario: corner, lane-change, braking, slalom, urban.
    #[arg(long, value_parser = parse_scenario)]
    pub scenario: Option<mpc::Scenario>,
    /// A CSV file with columns t,f_x,f_y,f_z,omega_x,omega_y,omega_z (SI units,
    /// specific force including gravity, at the driver's head).
    #[arg(long, value_name = "FILE")]
    pub input: Option<PathBuf>,
}

/// Controller settings shared by `cue` and `compare cueing`.
#[derive(Args, Debug, Clone)]
pub struct ControllerArgs {
    /// Controller step, s (default: the MPC default).
    #[arg(long, allow_hyphen_values = true)]
    pub dt: Option<f64>,
    /// MPC horizon in steps (default: the MPC default).
    #[arg(long)]
    pub horizon: Option<usize>,
    /// QP intervals: uniform (one per step), growing (the default: 1, 1, 2,
    /// 2, 4, 4, … steps), growing:R (each length R times) or block lengths
    /// in steps like 1,1,2,4.
    #[arg(long)]
    pub blocking: Option<mpc::Blocking>,
    /// Clarabel tolerance (default: the MPC default).
    #[arg(long)]
    pub solver_tolerance: Option<f64>,
}

/// Arguments of `cuegen cue`.
#[derive(Args, Debug)]
pub struct CueArgs {
    /// The chain.
    #[command(flatten)]
    pub chain: ChainSource,
    /// The vehicle motion.
    #[command(flatten)]
    pub reference: ReferenceArgs,
    /// rti (default), sqp, lti, mrp or washout.
    #[arg(long, default_value = "rti", value_parser = parse_mode)]
    pub mode: cuegen::cue::CueMode,
    /// Controller settings.
    #[command(flatten)]
    pub controller: ControllerArgs,
    /// Directory for the CSV file and plots.
    #[arg(long, default_value = "out/cue", value_name = "DIR")]
    pub out: PathBuf,
    /// Print one JSON object instead of the summary.
    #[arg(long)]
    pub json: bool,
}

/// Arguments of `cuegen soak`.
#[derive(Args, Debug)]
pub struct SoakArgs {
    /// Only this preset (default: every preset).
    #[arg(long, value_parser = parse_preset)]
    pub preset: Option<Preset>,
    /// Simulated minutes per preset.
    #[arg(long, default_value_t = 60)]
    pub minutes: usize,
    /// rti (default), sqp, lti, mrp or washout.
    #[arg(long, default_value = "rti", value_parser = parse_mode)]
    pub mode: cuegen::cue::CueMode,
    /// Controller settings (the soak default step is 0.01 s: 100 Hz).
    #[command(flatten)]
    pub controller: ControllerArgs,
    /// Print one JSON object instead of the summary.
    #[arg(long)]
    pub json: bool,
}
