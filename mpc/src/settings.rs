//! MPC settings: a validated builder with a documented default per field.

use std::time::Duration;

use crate::error::Error;
use crate::grid::Blocking;

/// How the MPC treats the nonlinear chain.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub enum Mode {
    /// Real-time iteration: linearise along the shifted previous plan and
    /// solve one QP per step.
    #[default]
    Rti,
    /// Sequential QP: re-linearise along each new plan, with a line search
    /// on the nonlinear cost, until the step is below
    /// [`Settings::sqp_tolerance`] (or [`Settings::sqp_max_iterations`]);
    /// the cost only decreases, so it is never worse than its first (RTI)
    /// iterate.
    Sqp,
    /// Linear time-invariant: linearise once about neutral at set-up.
    Lti,
    /// RTI on the outputs at the motion reference point, ignoring the CRP
    /// offset; the chain must offer them through [`crate::Chain::mrp`].
    Mrp,
}

/// Cost weights.
///
/// The MPC minimises, over the horizon `k = 0..N`,
///
/// ```text
/// Σ_k [ Σ_c w_f,c (f_c,k − f_ref,c,k)² + Σ_c w_ω,c (ω_c,k − ω_ref,c,k)²
///       + w_qdd Σ_i (qdd_i,k / s_qdd,i)² + w_jerk Σ_i ((qdd_i,k − qdd_i,k−1) / s_qdd,i)² ]
/// + Σ_{k=1..N} [ w_q Σ_i (q_i,k / s_q,i)² + w_qd Σ_i (qd_i,k / s_qd,i)² ]
/// + w_q,N Σ_i (q_i,N / s_q,i)² + w_qd,N Σ_i (qd_i,N / s_qd,i)²
/// + ρ Σ_k Σ_{a∈{x,y}} max(0, |ω_a,k − ω_ref,a,k| − ω_tilt)
/// ```
///
/// where `s_q,i = (q_max,i − q_min,i)/2` (and likewise for `qd`, `qdd`)
/// normalises the DoF terms by the workspace, `qdd_−1` is the last applied
/// command and the last line is the tilt-rate penalty of
/// [`Settings::tilt_rate_limit`]. Specific force in m/s², rates in rad/s.
#[derive(Clone, Debug, PartialEq)]
pub struct Weights {
    /// `w_f`: specific-force tracking per body axis x, y, z, in (m/s²)⁻².
    /// Default `[1, 1, 0.5]`.
    pub specific_force: [f64; 3],
    /// `w_ω`: body-rate tracking per body axis, in (rad/s)⁻². Default
    /// `[10, 10, 10]`.
    pub body_rate: [f64; 3],
    /// `w_q`: washout of positions toward neutral. Default `0.02`.
    pub position: f64,
    /// `w_qd`: washout of velocities toward zero. Default `0.05`.
    pub velocity: f64,
    /// `w_qdd`: input effort. Default `0.001`.
    pub input: f64,
    /// `w_jerk`: input-rate (jerk) penalty; `0` removes the term. Default `0.01`.
    pub input_rate: f64,
    /// `w_q,N`: extra terminal position cost. Default `1`.
    pub terminal_position: f64,
    /// `w_qd,N`: extra terminal velocity cost. Default `1`.
    pub terminal_velocity: f64,
}

impl Default for Weights {
    fn default() -> Self {
        Weights {
            specific_force: [1.0, 1.0, 0.5],
            body_rate: [10.0; 3],
            position: 0.02,
            velocity: 0.05,
            input: 0.001,
            input_rate: 0.01,
            terminal_position: 1.0,
            terminal_velocity: 1.0,
        }
    }
}

impl Weights {
    fn validate(&self) -> Result<(), Error> {
        let named = [
            ("weights.specific_force[0]", self.specific_force[0]),
            ("weights.specific_force[1]", self.specific_force[1]),
            ("weights.specific_force[2]", self.specific_force[2]),
            ("weights.body_rate[0]", self.body_rate[0]),
            ("weights.body_rate[1]", self.body_rate[1]),
            ("weights.body_rate[2]", self.body_rate[2]),
            ("weights.position", self.position),
            ("weights.velocity", self.velocity),
            ("weights.input", self.input),
            ("weights.input_rate", self.input_rate),
            ("weights.terminal_position", self.terminal_position),
            ("weights.terminal_velocity", self.terminal_velocity),
        ];
        for (field, value) in named {
            non_negative(field, value)?;
        }
        if self.input <= 0.0 {
            return Err(Error::InvalidSetting {
                field: "weights.input",
                value: self.input,
                reason: "must be > 0 so the QP is strictly convex in the inputs",
            });
        }
        Ok(())
    }
}

/// Validated MPC settings; build them with [`Settings::builder`].
///
/// # Example
///
/// ```
/// use mpc::{Mode, Settings};
/// let s = Settings::builder().horizon(20).dt(0.05).mode(Mode::Sqp).build().unwrap();
/// assert_eq!(s.horizon(), 20);
/// assert!(Settings::builder().dt(-1.0).build().is_err());
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    horizon: usize,
    dt: f64,
    blocking: Blocking,
    blocks: Vec<usize>,
    mode: Mode,
    weights: Weights,
    tilt_rate_limit: Option<f64>,
    tilt_rate_penalty: f64,
    sqp_max_iterations: u32,
    sqp_tolerance: f64,
    solver_max_iterations: u32,
    solver_tolerance: f64,
    iterative_refinement: bool,
    deadline: Option<Duration>,
}

impl Default for Settings {
    fn default() -> Self {
        SettingsBuilder::default()
            .build()
            .expect("the default settings are valid")
    }
}

impl Settings {
    /// A builder holding the defaults.
    pub fn builder() -> SettingsBuilder {
        SettingsBuilder::default()
    }
    /// Number of steps `N` of the prediction horizon.
    pub fn horizon(&self) -> usize {
        self.horizon
    }
    /// Step `dt` of the prediction and of the control loop, in s.
    pub fn dt(&self) -> f64 {
        self.dt
    }
    /// How the horizon's steps are grouped into QP intervals.
    pub fn blocking(&self) -> &Blocking {
        &self.blocking
    }
    /// The QP intervals' lengths in steps (they sum to `N`).
    pub fn blocks(&self) -> &[usize] {
        &self.blocks
    }
    /// How the chain is linearised.
    pub fn mode(&self) -> Mode {
        self.mode
    }
    /// Cost weights.
    pub fn weights(&self) -> &Weights {
        &self.weights
    }
    /// Perception threshold `ω_tilt` for the false roll and pitch rate
    /// `|ω − ω_ref|` (rad/s), or `None` for no tilt-rate penalty.
    pub fn tilt_rate_limit(&self) -> Option<f64> {
        self.tilt_rate_limit
    }
    /// Exact-penalty weight `ρ` of a tilt-rate excess, per rad/s and step.
    pub fn tilt_rate_penalty(&self) -> f64 {
        self.tilt_rate_penalty
    }
    /// Maximum QPs per step in [`Mode::Sqp`].
    pub fn sqp_max_iterations(&self) -> u32 {
        self.sqp_max_iterations
    }
    /// SQP stops when an iteration lowers the cost by less than this
    /// fraction, or changes no input by more than this fraction of its
    /// acceleration half-range.
    pub fn sqp_tolerance(&self) -> f64 {
        self.sqp_tolerance
    }
    /// Clarabel iteration limit per QP.
    pub fn solver_max_iterations(&self) -> u32 {
        self.solver_max_iterations
    }
    /// Clarabel gap and feasibility tolerance (absolute and relative).
    pub fn solver_tolerance(&self) -> f64 {
        self.solver_tolerance
    }
    /// Whether Clarabel refines each KKT solve iteratively.
    pub fn iterative_refinement(&self) -> bool {
        self.iterative_refinement
    }
    /// Wall-clock budget of one step, or `None` for no deadline.
    pub fn deadline(&self) -> Option<Duration> {
        self.deadline
    }
}

/// Builder of [`Settings`]; every field has a documented default and
/// [`SettingsBuilder::build`] validates them.
#[derive(Clone, Debug)]
pub struct SettingsBuilder {
    inner: Settings,
}

impl Default for SettingsBuilder {
    fn default() -> Self {
        SettingsBuilder {
            inner: Settings {
                horizon: 40,
                dt: 0.05,
                blocking: Blocking::Growing(2),
                blocks: Vec::new(),
                mode: Mode::Rti,
                weights: Weights::default(),
                tilt_rate_limit: Some(3f64.to_radians()),
                tilt_rate_penalty: 100.0,
                sqp_max_iterations: 20,
                sqp_tolerance: 1e-6,
                solver_max_iterations: 100,
                solver_tolerance: 1e-7,
                iterative_refinement: false,
                deadline: None,
            },
        }
    }
}

impl SettingsBuilder {
    /// Horizon `N` in steps, `1..=1000`. Default `40`.
    pub fn horizon(mut self, n: usize) -> Self {
        self.inner.horizon = n;
        self
    }
    /// Step `dt` in s, `(0, 1]`. Default `0.05`.
    pub fn dt(mut self, dt: f64) -> Self {
        self.inner.dt = dt;
        self
    }
    /// Grouping of the horizon's steps into QP intervals. Default
    /// [`Blocking::Growing`]`(2)`: 9 QP stages for `N = 40`, 5–8× faster per
    /// step than [`Blocking::Uniform`] and within 6 % of its tracking at
    /// `N = 20, 40` (docs/RESULTS.md).
    pub fn blocking(mut self, blocking: Blocking) -> Self {
        self.inner.blocking = blocking;
        self
    }
    /// Mode. Default [`Mode::Rti`].
    pub fn mode(mut self, mode: Mode) -> Self {
        self.inner.mode = mode;
        self
    }
    /// Cost weights, all `≥ 0` and finite, `input > 0`. Default
    /// [`Weights::default`].
    pub fn weights(mut self, weights: Weights) -> Self {
        self.inner.weights = weights;
        self
    }
    /// Tilt-rate perception threshold in rad/s (`> 0`), or `None`.
    /// Default `Some(3°/s)`.
    pub fn tilt_rate_limit(mut self, limit: Option<f64>) -> Self {
        self.inner.tilt_rate_limit = limit;
        self
    }
    /// Tilt-rate exact-penalty weight, `> 0`. Default `100`.
    pub fn tilt_rate_penalty(mut self, rho: f64) -> Self {
        self.inner.tilt_rate_penalty = rho;
        self
    }
    /// SQP iterations per step, `≥ 1`. Default `20`.
    pub fn sqp_max_iterations(mut self, n: u32) -> Self {
        self.inner.sqp_max_iterations = n;
        self
    }
    /// SQP tolerance (relative cost decrease or input change), `> 0`.
    /// Default `1e-6`.
    pub fn sqp_tolerance(mut self, tol: f64) -> Self {
        self.inner.sqp_tolerance = tol;
        self
    }
    /// Clarabel iteration limit, `≥ 1`. Default `100`.
    pub fn solver_max_iterations(mut self, n: u32) -> Self {
        self.inner.solver_max_iterations = n;
        self
    }
    /// Clarabel tolerance, `(0, 1e-2]`. Default `1e-7`.
    pub fn solver_tolerance(mut self, tol: f64) -> Self {
        self.inner.solver_tolerance = tol;
        self
    }
    /// Clarabel's iterative refinement of KKT solves. Default `false`: on
    /// the MPC's QPs it costs a third of the solve time without changing
    /// the solution (Clarabel's termination test still uses the true
    /// residuals, and every command passes the exact safety check).
    pub fn iterative_refinement(mut self, on: bool) -> Self {
        self.inner.iterative_refinement = on;
        self
    }
    /// Step deadline (`> 0`), or `None`. Default `None`.
    pub fn deadline(mut self, deadline: Option<Duration>) -> Self {
        self.inner.deadline = deadline;
        self
    }

    /// Validates and returns the settings.
    pub fn build(self) -> Result<Settings, Error> {
        let mut s = self.inner;
        if !(1..=1000).contains(&s.horizon) {
            return Err(Error::InvalidSetting {
                field: "horizon",
                value: s.horizon as f64,
                reason: "must be in 1..=1000",
            });
        }
        if !(s.dt > 0.0 && s.dt <= 1.0) {
            return Err(Error::InvalidSetting {
                field: "dt",
                value: s.dt,
                reason: "must be in (0, 1] s",
            });
        }
        s.blocks = s.blocking.blocks(s.horizon)?;
        s.weights.validate()?;
        if let Some(limit) = s.tilt_rate_limit {
            positive("tilt_rate_limit", limit)?;
        }
        positive("tilt_rate_penalty", s.tilt_rate_penalty)?;
        positive("sqp_tolerance", s.sqp_tolerance)?;
        if s.sqp_max_iterations == 0 {
            return Err(Error::InvalidSetting {
                field: "sqp_max_iterations",
                value: 0.0,
                reason: "must be at least 1",
            });
        }
        if s.solver_max_iterations == 0 {
            return Err(Error::InvalidSetting {
                field: "solver_max_iterations",
                value: 0.0,
                reason: "must be at least 1",
            });
        }
        if !(s.solver_tolerance > 0.0 && s.solver_tolerance <= 1e-2) {
            return Err(Error::InvalidSetting {
                field: "solver_tolerance",
                value: s.solver_tolerance,
                reason: "must be in (0, 1e-2]",
            });
        }
        if s.deadline == Some(Duration::ZERO) {
            return Err(Error::InvalidSetting {
                field: "deadline",
                value: 0.0,
                reason: "must be positive",
            });
        }
        Ok(s)
    }
}

fn non_negative(field: &'static str, value: f64) -> Result<(), Error> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(Error::InvalidSetting {
            field,
            value,
            reason: "must be finite and >= 0",
        })
    }
}

fn positive(field: &'static str, value: f64) -> Result<(), Error> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(Error::InvalidSetting {
            field,
            value,
            reason: "must be finite and > 0",
        })
    }
}
