//! Command-line arguments, and what they turn into: chains, controller
//! settings and metric parameters.

use std::path::PathBuf;
use std::time::Duration;

use clap::builder::{PossibleValuesParser, TypedValueParser};
use clap::{Args, Parser, Subcommand};
use cuegen::chain_source::ResolvedChain;
use cuegen::controller::CueMode;
use cuegen::cue::{ReferenceSource, RunSettings};
use kinematics_gen::{Preset, Variant};
use mpc::{Settings, SettingsBuilder, Weight};

use crate::cli_error::CliError;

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
    /// deadline misses, step-time drift and memory.
    Soak(SoakArgs),
    /// The leg workspace of a hexapod with a geometry: single-DoF reach
    /// next to the box limits, and plots of workspace slices.
    Legs(LegsArgs),
    /// Live motion cueing over UDP: vehicle motion in, setpoints out, until
    /// --duration or SIGINT/SIGTERM, then back to neutral.
    Serve(ServeArgs),
    /// Stream a drive (a scenario or a CSV file) as vehicle-motion packets.
    Replay(ReplayArgs),
    /// Compare kinematic models or cueing modes.
    #[command(subcommand)]
    Compare(CompareCommand),
    /// Tune the washout baseline (derivative-free, on the MPC's tracking
    /// objective, no fallback, inside 95 % of every range) and print a
    /// [washout] table.
    TuneWashout(TuneWashoutArgs),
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

/// Which chain: a preset or a configuration file.
#[derive(Args, Debug, Clone)]
#[group(required = true, multiple = false)]
pub struct ChainSource {
    /// A built-in system: hexapod, ruby-space, sapphire-space, moog-class.
    #[arg(long)]
    pub preset: Option<Preset>,
    /// A TOML configuration file (see kinematics-gen/configs/ for examples;
    /// an [mpc] table in it sets the controller).
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
}

impl ChainSource {
    /// The chain named.
    pub fn resolve(&self) -> Result<ResolvedChain, CliError> {
        match (&self.preset, &self.config) {
            (Some(p), _) => Ok(ResolvedChain::preset(*p)),
            (None, Some(path)) => Ok(ResolvedChain::config(path)?),
            (None, None) => unreachable!("clap requires one of --preset and --config"),
        }
    }

    /// The chain named, for a command that uses no controller: a
    /// configuration file's `[mpc]` and `[washout]` tables are not read
    /// ([`ResolvedChain::config_chain`]).
    pub fn resolve_chain(&self) -> Result<ResolvedChain, CliError> {
        match (&self.preset, &self.config) {
            (None, Some(path)) => Ok(ResolvedChain::config_chain(path)?),
            _ => self.resolve(),
        }
    }
}

/// An optional chain: a preset or a configuration file (default: every
/// preset).
#[derive(Args, Debug, Clone)]
#[group(required = false, multiple = false)]
pub struct OptionalChain {
    /// A built-in system: hexapod, ruby-space, sapphire-space, moog-class.
    #[arg(long)]
    pub preset: Option<Preset>,
    /// A TOML configuration file.
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
}

impl OptionalChain {
    /// The chain named, or every preset.
    pub fn resolve(&self) -> Result<Vec<ResolvedChain>, CliError> {
        match (&self.preset, &self.config) {
            (Some(p), _) => Ok(vec![ResolvedChain::preset(*p)]),
            (None, Some(path)) => Ok(vec![ResolvedChain::config(path)?]),
            (None, None) => Ok(Preset::ALL
                .iter()
                .map(|&p| ResolvedChain::preset(p))
                .collect()),
        }
    }
}

/// Arguments of `cuegen generate`.
#[derive(Args, Debug)]
pub struct GenerateArgs {
    /// The chain.
    #[command(flatten)]
    pub chain: ChainSource,
    /// Kinematic variant: exact, paper, small-angle.
    #[arg(long, default_value = "exact")]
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
    #[arg(long, default_value = "exact")]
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
    #[arg(long)]
    pub preset: Option<Preset>,
    /// QP grids to time the MPC on (repeatable): uniform, growing, growing:R
    /// or block lengths like 1,1,2,4 (summing to each N). Default: growing.
    #[arg(long)]
    pub blocking: Vec<mpc::Blocking>,
    /// MPC rates to time: 20hz (dt 0.05 s, N = 20, 40, 80), 100hz (dt
    /// 0.01 s, N = 200) or all.
    #[arg(long, default_value = "all")]
    pub profile: BenchProfile,
    /// Run the MPC one tick ahead in a worker thread (mpc::Pipelined); the
    /// rows then give the worker's time per tick.
    #[arg(long)]
    pub pipelined: bool,
    /// Pace the loop at dt in wall-clock time, so that the step time is
    /// the latency a real-time loop sees.
    #[arg(long)]
    pub realtime: bool,
    /// Time the MPC with the QP's leg rows on or off
    /// (mpc::SettingsBuilder::leg_rows); repeatable: `--leg-rows on
    /// --leg-rows off` times each case with both, back to back. Default: on.
    /// A chain without a hexapod geometry (hexapod) has no leg rows: it
    /// gets one row per case, with "leg_rows": false.
    #[arg(long, value_parser = PossibleValuesParser::new(["on", "off"]).map(|v| v == "on"))]
    pub leg_rows: Vec<bool>,
    /// The QP solver of the MPC rows; repeatable: `--solver clarabel
    /// --solver riccati` times each case with both, side by side.
    /// Default: riccati.
    #[arg(long, value_parser = PossibleValuesParser::new(
        <mpc::Solver as strum::VariantNames>::VARIANTS,
    )
    .map(|v| v.parse::<mpc::Solver>().expect("a listed solver")))]
    pub solver: Vec<mpc::Solver>,
}

/// The MPC rates `cuegen bench` times.
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, strum::EnumString, strum::Display, strum::VariantNames,
)]
#[strum(
    serialize_all = "lowercase",
    parse_err_ty = UnknownProfile,
    parse_err_fn = UnknownProfile::new
)]
pub enum BenchProfile {
    /// dt = 0.05 s at N = 20, 40 and 80.
    #[strum(serialize = "20hz")]
    Hz20,
    /// dt = 0.01 s at N = 200 (a 2 s preview).
    #[strum(serialize = "100hz")]
    Hz100,
    /// Both.
    All,
}

/// A profile name that is not one of [`BenchProfile`]'s.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("unknown profile `{0}`: expected one of {names}", names = <BenchProfile as strum::VariantNames>::VARIANTS.join(", "))]
pub struct UnknownProfile(String);

impl UnknownProfile {
    fn new(name: &str) -> Self {
        UnknownProfile(name.to_owned())
    }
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

/// Where the vehicle motion comes from.
#[derive(Args, Debug, Clone)]
#[group(required = true, multiple = false)]
pub struct ReferenceArgs {
    /// A built-in scenario: corner, lane-change, braking, slalom, urban.
    #[arg(long)]
    pub scenario: Option<studies::Scenario>,
    /// A CSV file with columns t,f_x,f_y,f_z,omega_x,omega_y,omega_z (SI units,
    /// specific force including gravity, at the driver's head).
    #[arg(long, value_name = "FILE")]
    pub input: Option<PathBuf>,
}

impl ReferenceArgs {
    /// The reference source named.
    pub fn source(&self) -> ReferenceSource {
        match (&self.scenario, &self.input) {
            (Some(s), _) => ReferenceSource::Scenario(*s),
            (None, Some(p)) => ReferenceSource::Csv(p.clone()),
            (None, None) => unreachable!("clap requires one of --scenario and --input"),
        }
    }
}

/// A `--weight NAME=VALUES` of the command line.
#[derive(Clone, Debug, PartialEq)]
pub struct WeightArg {
    /// The weight.
    pub weight: Weight,
    /// Its values: one, or three per body axis.
    pub values: Vec<f64>,
}

/// A `--weight` that is not `NAME=V` or `NAME=X,Y,Z`.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum WeightArgError {
    /// No `=`.
    #[error("`{0}` is not NAME=VALUES")]
    Form(String),
    /// An unknown name.
    #[error(transparent)]
    Name(#[from] mpc::UnknownWeight),
    /// A value that is not a number.
    #[error("`{0}` is not a number")]
    Value(String),
}

impl std::str::FromStr for WeightArg {
    type Err = WeightArgError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let (name, values) = s
            .split_once('=')
            .ok_or_else(|| WeightArgError::Form(s.to_owned()))?;
        Ok(WeightArg {
            weight: name.trim().parse()?,
            values: values
                .split(',')
                .map(|v| {
                    v.trim()
                        .parse()
                        .map_err(|_| WeightArgError::Value(v.trim().to_owned()))
                })
                .collect::<Result<_, _>>()?,
        })
    }
}

/// Controller settings shared by `cue`, `soak` and `compare cueing`; each
/// given flag overrides the configuration's `[mpc]` table (or the default).
#[derive(Args, Debug, Clone)]
pub struct ControllerArgs {
    /// Controller step, s (default: the MPC default).
    #[arg(long, allow_hyphen_values = true)]
    pub dt: Option<f64>,
    /// MPC horizon in steps (default: the MPC default).
    #[arg(long)]
    pub horizon: Option<usize>,
    /// QP stages: uniform (one per step), growing (the default: 1, 1, 2,
    /// 2, 4, 4, … steps), growing:R (each length R times) or block lengths
    /// in steps like 1,1,2,4.
    #[arg(long)]
    pub blocking: Option<mpc::Blocking>,
    /// The QP solver's tolerance (default: the MPC default).
    #[arg(long)]
    pub solver_tolerance: Option<f64>,
    /// A cost weight (repeatable), NAME=V or NAME=X,Y,Z for the per-axis
    /// ones: specific_force, body_rate, specific_force_rate,
    /// angular_acceleration, position, velocity, input, input_rate,
    /// terminal_position, terminal_velocity (mpc::Weights).
    #[arg(long, value_name = "NAME=VALUES", allow_hyphen_values = true)]
    pub weight: Vec<WeightArg>,
    /// Step deadline, ms: a step that takes longer falls back to a safe
    /// command and counts as a deadline miss (default: none; soak and
    /// serve: 80 % of the step, 8 ms at 100 Hz).
    #[arg(long, value_name = "MS", allow_hyphen_values = true)]
    pub deadline: Option<f64>,
    /// Run the MPC one tick ahead in a worker thread (mpc::Pipelined).
    #[arg(long)]
    pub pipelined: bool,
    /// What the MPC tracks: physical (f and ω at the head, the default) or
    /// perceived (what the vestibular models make of them, with false cues
    /// penalised; modes rti, lti, mrp).
    #[arg(long, value_parser = PossibleValuesParser::new(
        <mpc::CueObjective as strum::VariantNames>::VARIANTS,
    )
    .map(|v| v.parse::<mpc::CueObjective>().expect("a listed objective")))]
    pub objective: Option<mpc::CueObjective>,
    /// The QP solver: riccati (the default, the structured interior-point
    /// solver) or clarabel (the reference).
    #[arg(long, value_parser = PossibleValuesParser::new(
        <mpc::Solver as strum::VariantNames>::VARIANTS,
    )
    .map(|v| v.parse::<mpc::Solver>().expect("a listed solver")))]
    pub solver: Option<mpc::Solver>,
}

impl ControllerArgs {
    /// `base` (a configuration's settings) with the given flags applied,
    /// validated: the one validation of a run's settings.
    pub fn settings(&self, base: &SettingsBuilder) -> Result<Settings, CliError> {
        let mut b = base.clone();
        if let Some(dt) = self.dt {
            b = b.dt(dt);
        }
        if let Some(n) = self.horizon {
            b = b.horizon(n);
        }
        if let Some(blocking) = &self.blocking {
            b = b.blocking(blocking.clone());
        }
        if let Some(tol) = self.solver_tolerance {
            b = b.solver_tolerance(tol);
        }
        if let Some(objective) = self.objective {
            b = b.objective(objective);
        }
        if let Some(solver) = self.solver {
            b = b.solver(solver);
        }
        for w in &self.weight {
            b = b.weight(w.weight, &w.values)?;
        }
        if let Some(ms) = self.deadline {
            let ms = CliError::positive("deadline", ms, " ms")?;
            b = b.deadline(Some(Duration::from_secs_f64(ms / 1e3)));
        }
        Ok(b.build()?)
    }

    /// The closed-loop run of `mode` with these flags over `base`.
    pub fn run(&self, mode: CueMode, base: &SettingsBuilder) -> Result<RunSettings, CliError> {
        Ok(RunSettings {
            pipelined: self.pipelined,
            ..RunSettings::new(mode, self.settings(base)?)
        })
    }
}

/// Metric parameters shared by `cue` and `compare cueing`.
#[derive(Args, Debug, Clone)]
pub struct MetricsArgs {
    /// Rate error |ω − ω_ref|, °/s, that the MPC holds false rotation
    /// below (mpc::Settings::false_rotation_limit) and above which a step
    /// counts as false rotation (`false_rotation_s`). Default: the
    /// configuration's [mpc] false_rotation_limit, else 3 °/s.
    #[arg(long, value_name = "DEG_PER_S", allow_hyphen_values = true)]
    pub false_rotation_threshold: Option<f64>,
}

impl MetricsArgs {
    /// `base` with the threshold as the MPC's false-rotation limit (the
    /// run's metric parameters then measure against the same threshold:
    /// [`cuegen::cue::metrics_settings`]).
    pub fn apply(&self, base: &SettingsBuilder) -> Result<SettingsBuilder, CliError> {
        if let Some(deg) = self.false_rotation_threshold {
            if !(deg.is_finite() && deg >= 0.0) {
                return Err(CliError::FlagRange {
                    flag: "false-rotation-threshold",
                    expected: "finite and >= 0 °/s",
                    value: deg,
                });
            }
            return Ok(base.clone().false_rotation_limit(Some(deg.to_radians())));
        }
        Ok(base.clone())
    }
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
    /// rti (default), sqp, lti, mrp, washout (the chain's global tuning) or
    /// washout-oracle (the committed tuning of a preset on the scenario).
    #[arg(long, default_value = "rti")]
    pub mode: CueMode,
    /// Washout parameters from the [washout] table of this file (for
    /// example a per-scenario oracle tuning by `tune-washout --scenario`)
    /// instead of the chain's.
    #[arg(long, value_name = "FILE")]
    pub washout: Option<PathBuf>,
    /// Controller settings.
    #[command(flatten)]
    pub controller: ControllerArgs,
    /// How the run is measured.
    #[command(flatten)]
    pub metrics: MetricsArgs,
    /// The reference ahead of the present sample: recorded (the drive's
    /// future, default), hold (the present sample held, as live) or
    /// decay[:TAU] (held, fading to neutral with time constant TAU s), so
    /// that a live run can be reproduced offline.
    #[arg(long, default_value = "recorded")]
    pub preview: mpc::Preview,
    /// Rate of the CSV rows, Hz (for example 1000, a servo loop's): the
    /// motion between MPC ticks sampled exactly (constant acceleration per
    /// tick), the outputs at each row evaluated on the chain, the reference
    /// held. Default: the MPC rate, one row per tick.
    #[arg(long, value_name = "HZ", allow_hyphen_values = true)]
    pub output_rate: Option<f64>,
    /// Directory for the CSV file and plots.
    #[arg(long, default_value = "out/cue", value_name = "DIR")]
    pub out: PathBuf,
    /// Print one JSON object instead of the summary.
    #[arg(long)]
    pub json: bool,
}

/// Arguments of `cuegen tune-washout`.
#[derive(Args, Debug)]
pub struct TuneWashoutArgs {
    /// The chain.
    #[command(flatten)]
    pub chain: ChainSource,
    /// Tune on this built-in scenario only (an oracle tuning); default:
    /// every built-in scenario (the global tuning).
    #[arg(long, conflicts_with = "input")]
    pub scenario: Option<studies::Scenario>,
    /// Tune on this CSV file (columns t,f_x,f_y,f_z,omega_x,omega_y,omega_z).
    #[arg(long, value_name = "FILE")]
    pub input: Option<PathBuf>,
    /// Controller step, s.
    #[arg(long, default_value_t = 0.05)]
    pub dt: f64,
    /// Budget of closed-loop evaluations (each runs every drive).
    #[arg(long, default_value_t = 3000)]
    pub evaluations: usize,
    /// Start from the defaults rather than the chain's [washout] table.
    #[arg(long)]
    pub from_defaults: bool,
    /// Require the rails (an xy-drive) to use at least this fraction of
    /// their position range on every drive (a constraint of the search).
    #[arg(long, default_value_t = 0.0, value_name = "FRACTION")]
    pub min_rail_use: f64,
    /// Require --min-rail-use only on this drive (a scenario name or the
    /// CSV path as given; repeatable). Default: every drive.
    #[arg(long, value_name = "DRIVE")]
    pub rail_use_on: Vec<String>,
    /// Require on drive DRIVE (a scenario name, a CSV path as given to
    /// --input or --check) an f_x RMSE of at most RATIO times the RMS of
    /// its reference's f_x (what sending nothing gives; repeatable).
    #[arg(long, value_name = "DRIVE=RATIO", value_parser = parse_drive_ratio)]
    pub max_fx_ratio: Vec<(String, f64)>,
    /// A check drive (CSV, columns as --input; repeatable): the tuning
    /// must stay inside the workspace on it without fallback, but it does
    /// not enter the objective.
    #[arg(long, value_name = "FILE")]
    pub check: Vec<PathBuf>,
    /// A held specific force as a check drive, `FX,FY,SECONDS` in m/s² and
    /// s: from rest, ramped in over 0.5 s, then held (repeatable).
    #[arg(long, value_name = "FX,FY,SECONDS", allow_hyphen_values = true,
          value_parser = parse_held)]
    pub check_held: Vec<[f64; 3]>,
    /// Write the table to this file instead of standard output.
    #[arg(short, long, value_name = "FILE")]
    pub output: Option<PathBuf>,
}

/// Arguments of `cuegen soak`.
#[derive(Args, Debug)]
pub struct SoakArgs {
    /// Only this preset (default: every preset).
    #[arg(long)]
    pub preset: Option<Preset>,
    /// Simulated minutes per preset.
    #[arg(long, default_value_t = 60)]
    pub minutes: usize,
    /// rti (default), sqp, lti, mrp, washout or washout-oracle.
    #[arg(long, default_value = "rti")]
    pub mode: CueMode,
    /// Controller settings (the soak default step is 0.01 s: 100 Hz).
    #[command(flatten)]
    pub controller: ControllerArgs,
    /// Pace the loop at dt in wall-clock time, so that the step time is
    /// the latency a real-time loop sees.
    #[arg(long)]
    pub realtime: bool,
    /// Print one JSON object instead of the summary.
    #[arg(long)]
    pub json: bool,
}

/// Arguments of `cuegen compare cueing`.
#[derive(Args, Debug)]
pub struct CompareCueingArgs {
    /// Only this preset (default: every preset).
    #[arg(long)]
    pub preset: Option<Preset>,
    /// Only this scenario (default: every scenario).
    #[arg(long)]
    pub scenario: Option<studies::Scenario>,
    /// Only this mode (repeatable; default: every mode): for example
    /// `--mode rti --mode washout` for figures of the MPC and the washout
    /// alone.
    #[arg(long = "mode", value_name = "MODE")]
    pub modes: Vec<CueMode>,
    /// Controller settings.
    #[command(flatten)]
    pub controller: ControllerArgs,
    /// How the runs are measured.
    #[command(flatten)]
    pub metrics: MetricsArgs,
    /// Directory for CSV files and plots.
    #[arg(long, default_value = "out/compare", value_name = "DIR")]
    pub out: PathBuf,
    /// Print one JSON object instead of tables.
    #[arg(long)]
    pub json: bool,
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

/// Arguments of `cuegen serve`.
#[derive(Args, Debug)]
pub struct ServeArgs {
    /// The chain.
    #[command(flatten)]
    pub chain: ChainSource,
    /// Address to receive vehicle-motion packets on (docs/PROTOCOL.md).
    #[arg(long, value_name = "ADDR")]
    pub listen: std::net::SocketAddr,
    /// Address to send a setpoint to every tick.
    #[arg(long, value_name = "ADDR")]
    pub send: std::net::SocketAddr,
    /// Input packets: cuegen (CUE1), beamng (BeamNG MotionSim BNG1) or
    /// forza (Forza Data Out, Sled or Dash).
    #[arg(long, default_value = "cuegen")]
    pub format: live::Format,
    /// Senders that may drive the cabin: an IP address or a network
    /// ADDR/PREFIX, repeatable; one sender at a time takes the latch.
    /// Default: the first valid sender (address and port) takes it. `any`:
    /// every sender's packets (any host on the network moves the cabin).
    #[arg(long, value_name = "ADDR|CIDR|any")]
    pub allow: Vec<live::Allow>,
    /// Only CUE1 packets tagged with this key (32 random bytes, raw or as
    /// 64 hex digits, readable by its owner only) are used.
    #[arg(long, value_name = "FILE")]
    pub key: Option<std::path::PathBuf>,
    /// Seconds of silence after which the reference fades to neutral and
    /// the sender loses the latch.
    #[arg(long, value_name = "S", default_value_t = 0.5)]
    pub silence: f64,
    /// rti (default), sqp, lti, mrp or washout.
    #[arg(long, default_value = "rti")]
    pub mode: CueMode,
    /// The reference ahead of the present sample: hold (default) or
    /// decay[:TAU].
    #[arg(long, default_value = "hold")]
    pub preview: mpc::Preview,
    /// Controller settings.
    #[command(flatten)]
    pub controller: ControllerArgs,
    /// Stop after this many seconds (default: until SIGINT or SIGTERM).
    #[arg(long, value_name = "S")]
    pub duration: Option<f64>,
    /// Setpoints per second, a whole multiple of 1/dt: each tick's command
    /// sampled exactly along its constant acceleration (default: one per
    /// tick), e.g. `--dt 0.05 --output-rate 100`.
    #[arg(long, value_name = "HZ")]
    pub output_rate: Option<f64>,
    /// Print one JSON object instead of the summary.
    #[arg(long)]
    pub json: bool,
}

/// Arguments of `cuegen replay`.
#[derive(Args, Debug)]
pub struct ReplayArgs {
    /// The drive.
    #[command(flatten)]
    pub reference: ReferenceArgs,
    /// Address to send the packets to.
    #[arg(long, value_name = "ADDR")]
    pub to: std::net::SocketAddr,
    /// Packet format: cuegen (CUE1), beamng (BNG1) or forza (Forza Data
    /// Out Sled).
    #[arg(long, default_value = "cuegen")]
    pub format: live::Format,
    /// Tag every CUE1 packet with this key (as `serve --key`).
    #[arg(long, value_name = "FILE")]
    pub key: Option<std::path::PathBuf>,
    /// Time scale (2: twice as fast as recorded).
    #[arg(long, default_value_t = 1.0)]
    pub speed: f64,
    /// The step the drive is sampled and sent at, s.
    #[arg(long, default_value_t = 0.01)]
    pub dt: f64,
    /// Print one JSON object instead of the summary.
    #[arg(long)]
    pub json: bool,
}

/// Arguments of `cuegen legs`.
#[derive(Args, Debug)]
pub struct LegsArgs {
    /// The chain (its hexapod stage must have a [hexapod_geometry]).
    #[command(flatten)]
    pub chain: ChainSource,
    /// Directory for the plots.
    #[arg(long, default_value = "out/legs", value_name = "DIR")]
    pub out: std::path::PathBuf,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
}

/// `FX,FY,SECONDS` of `--check-held`: three finite numbers, the duration
/// positive.
fn parse_held(text: &str) -> Result<[f64; 3], String> {
    let values: Vec<f64> = text
        .split(',')
        .map(|v| v.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|e| format!("`{text}`: {e}"))?;
    match values[..] {
        [fx, fy, seconds] if values.iter().all(|v| v.is_finite()) && seconds > 0.0 => {
            Ok([fx, fy, seconds])
        }
        _ => Err(format!(
            "`{text}`: expected FX,FY,SECONDS (finite, SECONDS > 0)"
        )),
    }
}

/// `DRIVE=RATIO` of `--max-fx-ratio`: a name and a positive number.
fn parse_drive_ratio(text: &str) -> Result<(String, f64), String> {
    let bad = || format!("`{text}`: expected DRIVE=RATIO with RATIO > 0");
    let (drive, ratio) = text.rsplit_once('=').ok_or_else(bad)?;
    match ratio.trim().parse::<f64>() {
        Ok(r) if mpc::check_positive("ratio", r).is_ok() && !drive.is_empty() => {
            Ok((drive.to_owned(), r))
        }
        _ => Err(bad()),
    }
}
