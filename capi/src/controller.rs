//! The MPC on an opened chain, stepped into a C-layout command.

use std::path::Path;

use cuegen::chain_source::LoadedChain;
use kinematics_gen::ConfigError;
use mpc::{FallbackReason, Mode, Mpc, SettingsBuilder, State, Status};

use crate::chain::{check_finite, OpenChain};
use crate::error::Error;

/// Largest number of DoF of a chain the MPC runs, and the length of the
/// arrays of a command.
pub const CUEGEN_MAX_DOF: usize = 16;
const _: () = assert!(CUEGEN_MAX_DOF == mpc::MAX_DOF);

/// How a command was obtained (`cuegen_status` in C, the `int32_t`
/// `status` of a command).
#[repr(i32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StatusCode {
    /// The MPC's plan was applied.
    Solved = 0,
    /// Clarabel reached only its reduced tolerances; the plan passed the
    /// safety check and was applied.
    ReducedAccuracy = 1,
    /// The plan could not be used; a safe substitute (the previous plan
    /// or braking) was applied; `fallback` says why.
    Fallback = 2,
}

/// Why a command fell back (`cuegen_fallback` in C, the `int32_t`
/// `fallback` of a command).
#[repr(i32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FallbackCode {
    /// No fallback.
    None = 0,
    /// Clarabel did not solve the QP.
    SolverFailed = 1,
    /// The step's deadline passed before a QP was solved.
    DeadlineMiss = 2,
    /// The reference window has a NaN or infinite entry.
    NonFiniteReference = 3,
    /// The reference window has no rows.
    EmptyReference = 4,
    /// The state has the wrong number of DoF.
    StateDimension = 5,
    /// The planned command would have left the safe set.
    UnsafeCommand = 6,
    /// A reason added to the MPC after this library was built.
    Other = 7,
}

impl StatusCode {
    /// The name in Python (`solved`, `reduced-accuracy`, `fallback`).
    pub fn name(self) -> &'static str {
        match self {
            StatusCode::Solved => "solved",
            StatusCode::ReducedAccuracy => "reduced-accuracy",
            StatusCode::Fallback => "fallback",
        }
    }
}

impl FallbackCode {
    /// The name in Python (`solver-failed`, …), `None` for no fallback.
    pub fn name(self) -> Option<&'static str> {
        Some(match self {
            FallbackCode::None => return None,
            FallbackCode::SolverFailed => "solver-failed",
            FallbackCode::DeadlineMiss => "deadline-miss",
            FallbackCode::NonFiniteReference => "non-finite-reference",
            FallbackCode::EmptyReference => "empty-reference",
            FallbackCode::StateDimension => "state-dimension",
            FallbackCode::UnsafeCommand => "unsafe-command",
            FallbackCode::Other => "other",
        })
    }

    /// The code of `reason`: the variant whose value (for the C header) is
    /// the reason's number [`FallbackReason::code`], the live packets' too;
    /// `Other` for a number this library does not know.
    pub fn of(reason: &FallbackReason) -> Self {
        match Self::from_number(i32::from(reason.code())) {
            Some(FallbackCode::None) | None => FallbackCode::Other,
            Some(code) => code,
        }
    }

    /// The variant whose C value is `number`, if there is one.
    pub fn from_number(number: i32) -> Option<Self> {
        [
            FallbackCode::None,
            FallbackCode::SolverFailed,
            FallbackCode::DeadlineMiss,
            FallbackCode::NonFiniteReference,
            FallbackCode::EmptyReference,
            FallbackCode::StateDimension,
            FallbackCode::UnsafeCommand,
            FallbackCode::Other,
        ]
        .into_iter()
        .find(|&c| c as i32 == number)
    }
}

/// One step's command (`cuegen_command` in C): the accelerations to
/// apply for `dt` and the state they lead to (exact double integrator).
/// Entries past the chain's DoF are zero.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Command {
    /// Commanded accelerations (m/s², rad/s²), within the limits.
    pub qdd: [f64; CUEGEN_MAX_DOF],
    /// Positions after `dt` under `qdd`.
    pub q_next: [f64; CUEGEN_MAX_DOF],
    /// Velocities after `dt` under `qdd`.
    pub qd_next: [f64; CUEGEN_MAX_DOF],
    /// How it was obtained: a `cuegen_status` ([`StatusCode`]).
    pub status: i32,
    /// Why it fell back: a `cuegen_fallback` ([`FallbackCode`]), 0 unless
    /// `status` is `CUEGEN_STATUS_FALLBACK`.
    pub fallback: i32,
}

impl Default for Command {
    fn default() -> Self {
        Command {
            qdd: [0.0; CUEGEN_MAX_DOF],
            q_next: [0.0; CUEGEN_MAX_DOF],
            qd_next: [0.0; CUEGEN_MAX_DOF],
            status: StatusCode::Solved as i32,
            fallback: FallbackCode::None as i32,
        }
    }
}

/// An MPC on an [`OpenChain`] (`cuegen_mpc` in C); it owns a copy of the
/// chain, so the chain may be freed first.
pub struct OpenMpc {
    mpc: Mpc<LoadedChain>,
}

impl OpenMpc {
    /// An MPC in `mode` with `settings`, or, for `None`, the chain's own
    /// (its configuration's `[mpc]` table; the defaults for a preset).
    ///
    /// # Example
    /// ```
    /// use cuegen_capi::{Command, OpenChain, OpenMpc};
    /// let chain = OpenChain::open("hexapod").unwrap();
    /// let settings = cuegen_capi::settings_table("[mpc]\nhorizon = 20\n", "example".as_ref()).unwrap();
    /// let rti = Default::default(); // mpc::Mode::Rti
    /// let mut mpc = OpenMpc::new(&chain, Some(settings), rti).unwrap();
    /// let reference = vec![[0.5, 0.0, 9.81, 0.0, 0.0, 0.0]; mpc.horizon()];
    /// let mut cmd = Command::default();
    /// mpc.step(&[0.0; 6], &[0.0; 6], &reference, &mut cmd).unwrap();
    /// assert!(cmd.qdd[0] > 0.0);
    /// ```
    pub fn new(
        chain: &OpenChain,
        settings: Option<SettingsBuilder>,
        mode: Mode,
    ) -> Result<Self, Error> {
        let settings = settings.unwrap_or_else(|| chain.resolved().settings().clone());
        Ok(OpenMpc {
            mpc: Mpc::new(chain.chain().clone(), settings.mode(mode).build()?)?,
        })
    }

    /// Horizon in steps: the rows of a full reference window.
    pub fn horizon(&self) -> usize {
        self.mpc.settings().horizon()
    }

    /// Controller step, s.
    pub fn dt(&self) -> f64 {
        self.mpc.settings().dt()
    }

    /// Number of DoF.
    pub fn dof(&self) -> usize {
        mpc::Chain::dof(self.mpc.chain())
    }

    /// The Rust MPC inside.
    pub fn mpc(&self) -> &Mpc<LoadedChain> {
        &self.mpc
    }

    /// One control step from the measured `q`, `qd` (`dof` entries each,
    /// finite) on the `reference` window (rows `[f_x, f_y, f_z, omega_x,
    /// omega_y, omega_z]` at `dt`, row 0 now; rows past the horizon are
    /// ignored, fewer rows hold the last). A non-finite reference entry in
    /// the horizon is an error, but `out` still receives the MPC's safe
    /// fallback command; on any other error `out` is untouched. Allocates
    /// nothing (Clarabel's solve allocates once inside, see `mpc`).
    pub fn step(
        &mut self,
        q: &[f64],
        qd: &[f64],
        reference: &[[f64; 6]],
        out: &mut Command,
    ) -> Result<(), Error> {
        let n = self.dof();
        check_finite("q", q, n)?;
        check_finite("qd", qd, n)?;
        if reference.is_empty() {
            return Err(Error::Dimension {
                what: "reference",
                expected: self.horizon(),
                got: 0,
            });
        }
        let state = State::new(q, qd)?;
        let cmd = self.mpc.step(&state, reference);
        // The MPC's commands are within the limits, so the next state is
        // finite; the state held is only a guard.
        let next = state.advanced(cmd.qdd(), self.dt()).unwrap_or(state);
        *out = Command::default();
        out.qdd[..cmd.qdd().len()].copy_from_slice(cmd.qdd());
        out.q_next[..n].copy_from_slice(next.q());
        out.qd_next[..n].copy_from_slice(next.qd());
        let (status, fallback) = match cmd.status() {
            Status::Solved => (StatusCode::Solved, FallbackCode::None),
            Status::ReducedAccuracy => (StatusCode::ReducedAccuracy, FallbackCode::None),
            Status::Fallback { reason, .. } => (StatusCode::Fallback, FallbackCode::of(&reason)),
            _ => (StatusCode::Fallback, FallbackCode::Other),
        };
        out.status = status as i32;
        out.fallback = fallback as i32;
        if let Status::Fallback {
            reason: FallbackReason::NonFiniteReference { sample },
            ..
        } = cmd.status()
        {
            let row = reference[sample];
            let column = row.iter().position(|x| !x.is_finite()).unwrap_or(0);
            return Err(Error::NonFiniteReference {
                row: sample,
                column,
                value: row[column],
            });
        }
        Ok(())
    }
}

/// The settings of `text`, a TOML document with an `[mpc]` table as in a
/// configuration file (its keys over the defaults; other tables are
/// ignored, so a whole configuration file works), errors located in
/// `file`. Text with keys but no `[mpc]` table is an error rather than
/// silently the defaults.
pub fn settings_table(text: &str, file: &Path) -> Result<SettingsBuilder, Error> {
    settings_over(&SettingsBuilder::default(), text, file)
}

/// `base` with the keys of the `[mpc]` table of `text` over it, key by key
/// (as the command line's flags go over a configuration's table), else as
/// [`settings_table`]: Python's keyword settings over a chain's own.
pub fn settings_over(
    base: &SettingsBuilder,
    text: &str,
    file: &Path,
) -> Result<SettingsBuilder, Error> {
    let doc: toml::Table =
        toml::from_str(text).map_err(|e| ConfigError::from_toml(file, text, &e))?;
    if !doc.is_empty() && !doc.contains_key("mpc") {
        return Err(ConfigError::at(
            file,
            text,
            0,
            "mpc",
            "no [mpc] table: write `[mpc]` above the keys",
        )
        .into());
    }
    Ok(base.clone().with_config(text, file)?)
}
