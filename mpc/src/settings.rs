//! MPC settings: a validated builder with a documented default per field.

use std::time::Duration;
use strum::{Display, EnumString, IntoStaticStr, VariantNames};

use crate::error::Error;
use crate::grid::Blocking;
use crate::perception::Perception;
use crate::weight_name::Weight;
use crate::weights::Weights;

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

/// What the MPC's tracking cost compares with the vehicle's motion.
///
/// # Example
/// ```
/// use mpc::{CueObjective, Mode, Settings};
/// assert_eq!("perceived".parse::<CueObjective>().unwrap(), CueObjective::Perceived);
/// let s = Settings::builder().objective(CueObjective::Perceived).build().unwrap();
/// assert_eq!(s.objective(), CueObjective::Perceived);
/// // The SQP line search charges the physical cost.
/// assert!(Settings::builder().objective(CueObjective::Perceived).mode(Mode::Sqp).build().is_err());
/// ```
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Display, EnumString, IntoStaticStr, VariantNames,
)]
#[strum(serialize_all = "snake_case")]
#[non_exhaustive]
pub enum CueObjective {
    /// The specific force and body rates at the CRP against the vehicle's,
    /// with the weights `w_f` and `w_ω`.
    #[default]
    Physical,
    /// What the driver's otoliths and canals make of them
    /// ([`Settings::perception`], states carried from step to step)
    /// against what they make of the vehicle's, with the same weights, and
    /// an exact penalty on perceived false cues beyond the thresholds
    /// (docs/CONVENTIONS.md, "Perceived-motion MPC").
    Perceived,
}

/// Which solver takes the MPC's QP.
///
/// # Example
/// ```
/// use mpc::{Settings, Solver};
/// assert_eq!("riccati".parse::<Solver>().unwrap(), Solver::Riccati);
/// let s = Settings::builder().solver(Solver::Riccati).build().unwrap();
/// assert_eq!(s.solver(), Solver::Riccati);
/// ```
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Display, EnumString, IntoStaticStr, VariantNames,
)]
#[strum(serialize_all = "snake_case")]
#[non_exhaustive]
pub enum Solver {
    /// Clarabel on the sparse QP: the reference.
    Clarabel,
    /// The Riccati interior-point solver of `cuegen-qp` on the QP in stage
    /// form: the default, 5–20× faster than Clarabel on the presets
    /// (docs/RESULTS.md, "The Riccati solver").
    #[default]
    Riccati,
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
    false_rotation_limit: Option<f64>,
    false_rotation_penalty: f64,
    sqp_max_iterations: u32,
    sqp_tolerance: f64,
    solver_max_iterations: u32,
    solver_tolerance: f64,
    iterative_refinement: bool,
    deadline: Option<Duration>,
    leg_rows: bool,
    objective: CueObjective,
    solver: Solver,
    perception: Perception,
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
    /// How the horizon's steps are grouped into QP stages.
    pub fn blocking(&self) -> &Blocking {
        &self.blocking
    }
    /// The QP stages' lengths in steps (they sum to `N`).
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
    /// Perception threshold `ω_false` of the false rotation `|ω − ω_ref|`
    /// about every body axis (rad/s), or `None` for no false-rotation
    /// penalty.
    pub fn false_rotation_limit(&self) -> Option<f64> {
        self.false_rotation_limit
    }
    /// Exact-penalty weight `ρ` of a false-rotation excess, per rad/s and s.
    pub fn false_rotation_penalty(&self) -> f64 {
        self.false_rotation_penalty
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
    /// The QP solver's iteration limit per QP.
    pub fn solver_max_iterations(&self) -> u32 {
        self.solver_max_iterations
    }
    /// The QP solver's gap and feasibility tolerance, absolute and relative.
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
    /// Whether the QP constrains the legs of a chain with a hexapod
    /// geometry ([`crate::Chain::legs`]); the safety check always does.
    pub fn leg_rows(&self) -> bool {
        self.leg_rows
    }
    /// What the tracking cost compares.
    pub fn objective(&self) -> CueObjective {
        self.objective
    }

    /// The QP solver. Default [`Solver::Riccati`].
    pub fn solver(&self) -> Solver {
        self.solver
    }
    /// The vestibular models and thresholds of [`CueObjective::Perceived`].
    pub fn perception(&self) -> &Perception {
        &self.perception
    }

    /// A builder holding these settings, to change some and validate
    /// again.
    pub fn to_builder(&self) -> SettingsBuilder {
        SettingsBuilder {
            inner: self.clone(),
        }
    }

    /// These settings in `mode`: only the rule that ties the mode to the
    /// objective is checked again, the rest is validated already.
    ///
    /// # Example
    ///
    /// ```
    /// use mpc::{CueObjective, Mode, Settings};
    /// let s = Settings::builder().objective(CueObjective::Perceived).build().unwrap();
    /// assert_eq!(s.clone().with_mode(Mode::Lti).unwrap().mode(), Mode::Lti);
    /// assert!(s.with_mode(Mode::Sqp).is_err());
    /// ```
    pub fn with_mode(mut self, mode: Mode) -> Result<Settings, Error> {
        check_objective(mode, self.objective)?;
        self.mode = mode;
        Ok(self)
    }

    /// These settings with the step `deadline`; only the deadline is
    /// checked.
    pub fn with_deadline(mut self, deadline: Option<Duration>) -> Result<Settings, Error> {
        check_deadline(deadline)?;
        self.deadline = deadline;
        Ok(self)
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
                false_rotation_limit: Some(crate::perception::ROTATION_RATE),
                false_rotation_penalty: 2e4,
                sqp_max_iterations: 20,
                sqp_tolerance: 1e-6,
                solver_max_iterations: 100,
                solver_tolerance: 1e-7,
                iterative_refinement: false,
                deadline: None,
                leg_rows: true,
                objective: CueObjective::Physical,
                solver: Solver::default(),
                perception: Perception::default(),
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
    /// Step `dt` in s, in [`crate::DT_RANGE`] (`[1e-4, 1]`). Default `0.05`.
    pub fn dt(mut self, dt: f64) -> Self {
        self.inner.dt = dt;
        self
    }
    /// Grouping of the horizon's steps into QP stages. Default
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
    /// The cost weights the builder holds (not yet validated).
    pub(crate) fn current_weights(&self) -> &Weights {
        &self.inner.weights
    }

    /// One cost weight set to `values` over the builder's weights (as
    /// [`Weights::set`]: three per body axis for the tracking weights, one
    /// for the others); the values are checked by
    /// [`SettingsBuilder::build`].
    pub fn weight(mut self, weight: Weight, values: &[f64]) -> Result<Self, Error> {
        self.inner.weights.set(weight, values)?;
        Ok(self)
    }
    /// False-rotation perception threshold in rad/s (`≥ 0`; `0` charges
    /// every rate error), or `None`. Default `Some(3°/s)`.
    pub fn false_rotation_limit(mut self, limit: Option<f64>) -> Self {
        self.inner.false_rotation_limit = limit;
        self
    }
    /// False-rotation exact-penalty weight per rad/s and s, `> 0`. Default
    /// `2e4`.
    pub fn false_rotation_penalty(mut self, rho: f64) -> Self {
        self.inner.false_rotation_penalty = rho;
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
    /// The QP solver's iteration limit, `≥ 1`. Default `100`.
    pub fn solver_max_iterations(mut self, n: u32) -> Self {
        self.inner.solver_max_iterations = n;
        self
    }
    /// The QP solver's tolerance, `(0, 1e-2]`. Default `1e-7`.
    pub fn solver_tolerance(mut self, tol: f64) -> Self {
        self.inner.solver_tolerance = tol;
        self
    }
    /// Clarabel's iterative refinement of KKT solves (Clarabel only; the
    /// Riccati solver has none). Default `false`: on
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

    /// Leg length, velocity and acceleration rows and the legs' terminal
    /// stoppability in the QP, for a chain with a hexapod geometry. Default
    /// `true`; `false` plans on the DoF boxes alone (the paper's reading),
    /// which a chain in [`crate::HexapodLimits::Legs`] does not allow
    /// ([`crate::Mpc::new`] rejects it). The safety check keeps the legs
    /// inside either way, by fallbacks.
    pub fn leg_rows(mut self, on: bool) -> Self {
        self.inner.leg_rows = on;
        self
    }
    /// The QP solver. Default [`Solver::Riccati`]; [`Solver::Clarabel`]
    /// is the reference.
    pub fn solver(mut self, solver: Solver) -> Self {
        self.inner.solver = solver;
        self
    }

    /// What the tracking cost compares. Default [`CueObjective::Physical`];
    /// [`CueObjective::Perceived`] needs [`Mode::Rti`], [`Mode::Lti`] or
    /// [`Mode::Mrp`].
    pub fn objective(mut self, objective: CueObjective) -> Self {
        self.inner.objective = objective;
        self
    }
    /// Vestibular models and thresholds of the perceived objective. Default
    /// [`Perception::default`] (Reid and Nahon).
    pub fn perception(mut self, perception: Perception) -> Self {
        self.inner.perception = perception;
        self
    }

    /// Validates and returns the settings.
    pub fn build(self) -> Result<Settings, Error> {
        let blocks = self.check()?;
        let mut s = self.inner;
        s.blocks = blocks;
        Ok(s)
    }

    /// What [`SettingsBuilder::build`] checks, without building: the error
    /// it would give, else the QP stages' lengths.
    pub(crate) fn check(&self) -> Result<Vec<usize>, Error> {
        let s = &self.inner;
        if !(1..=1000).contains(&s.horizon) {
            return Err(Error::InvalidSetting {
                field: "horizon",
                value: s.horizon as f64,
                reason: "must be in 1..=1000",
            });
        }
        crate::timing::check_dt(s.dt)?;
        let blocks = s.blocking.blocks(s.horizon)?;
        s.weights.validate()?;
        if let Some(limit) = s.false_rotation_limit {
            non_negative("false_rotation_limit", limit)?;
        }
        positive("false_rotation_penalty", s.false_rotation_penalty)?;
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
        check_objective(s.mode, s.objective)?;
        check_deadline(s.deadline)?;
        Ok(blocks)
    }
}

/// The perceived objective needs a mode other than SQP.
fn check_objective(mode: Mode, objective: CueObjective) -> Result<(), Error> {
    if objective == CueObjective::Perceived && mode == Mode::Sqp {
        return Err(Error::InvalidSetting {
            field: "objective",
            value: 1.0,
            reason: "perceived needs mode rti, lti or mrp: the SQP line search charges the physical cost",
        });
    }
    Ok(())
}

/// A deadline, if any, is positive.
fn check_deadline(deadline: Option<Duration>) -> Result<(), Error> {
    if deadline == Some(Duration::ZERO) {
        return Err(Error::InvalidSetting {
            field: "deadline",
            value: 0.0,
            reason: "must be positive",
        });
    }
    Ok(())
}

// The washout's settings check with the same rule.
use crate::check::check_non_negative as non_negative;
pub(crate) use crate::check::check_positive as positive;
