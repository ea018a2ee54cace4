//! MPC settings: a validated builder with a documented default per field.

use std::time::Duration;
use strum::{Display, EnumString, IntoStaticStr, VariantNames};

use crate::error::Error;
use crate::grid::Blocking;
use crate::perception::Perception;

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

/// Cost weights, per second of the cost integral: one tuning means the
/// same at every `dt`.
///
/// The MPC minimises, over the horizon `[0, T]` with `T = N·dt`,
///
/// ```text
/// ∫ [ Σ_c w_f,c (f_c − f_ref,c)² + Σ_c w_ω,c (ω_c − ω_ref,c)²
///     + Σ_c w_ḟ,c (ḟ_c − ḟ_ref,c)² + Σ_c w_ω̇,c (ω̇_c − ω̇_ref,c)²
///     + w_qdd Σ_i (qdd_i / s_qdd,i)² + w_jerk Σ_i (d/dt qdd_i / s_qdd,i)²
///     + w_q Σ_i (q_i / s_q,i)² + w_qd Σ_i (qd_i / s_qd,i)² ] dt
/// + w_q,N Σ_i (q_i(T) / s_q,i)² + w_qd,N Σ_i (qd_i(T) / s_qd,i)²
/// + ρ ∫ Σ_{a∈{x,y,z}} max(0, |ω_a − ω_ref,a| − ω_false) dt
/// ```
///
/// where `s_q,i = (q_max,i − q_min,i)/2` (and likewise for `qd`, `qdd`)
/// normalises the DoF terms by the workspace, the rate terms charge
/// changes of the tracking error (corners the vehicle does not have, such
/// as a switch between the limits of tilt coordination; a sustained error
/// where the workspace runs out costs nothing extra) and the last line is the
/// false-rotation penalty of [`Settings::false_rotation_limit`]. On the QP
/// grid each interval's terms are weighted by its length; the jerk of the
/// piecewise-constant accelerations is their change over the time between
/// the middles of two intervals, the first one against the last applied
/// command. Specific force in m/s², rates in rad/s, time in s.
///
/// The tracking, washout and effort defaults are the per-step weights tuned
/// at 20 Hz before they were made per second (times 20 per second). The
/// jerk and error-rate defaults were measured at 100 Hz on every preset and
/// built-in scenario (docs/RESULTS.md, "100 Hz"): they take the content
/// above 3 Hz of the urban drive from 0.031 to 0.005–0.007 m/s² and the
/// false rotation from up to 17 s to where the workspace forces it, at a
/// cost of tracking where the old tuning bought force with rotation.
#[derive(Clone, Debug, PartialEq)]
pub struct Weights {
    /// `w_f`: specific-force tracking per body axis x, y, z, in
    /// (m/s²)⁻² s⁻¹. Default `[20, 20, 10]`.
    pub specific_force: [f64; 3],
    /// `w_ω`: body-rate tracking per body axis, in (rad/s)⁻² s⁻¹. Default
    /// `[200, 200, 200]`.
    pub body_rate: [f64; 3],
    /// `w_ḟ`: rate of the specific-force tracking error per body axis, in
    /// (m/s³)⁻² s⁻¹. Default `[1, 1, 1]`.
    pub specific_force_rate: [f64; 3],
    /// `w_ω̇`: rate of the body-rate tracking error per body axis, in
    /// (rad/s²)⁻² s⁻¹. Default `[10, 10, 100]`: yaw needs the larger weight
    /// against chatter on a hexapod at 100 Hz; on roll and pitch it would
    /// slow tilt coordination so much that the CRP-aware plan tracked the
    /// Sapphire Space corner worse than planning at the MRP (measured in
    /// docs/RESULTS.md).
    pub angular_acceleration: [f64; 3],
    /// `w_q`: washout of positions toward neutral, per s. Default `0.4`.
    pub position: f64,
    /// `w_qd`: washout of velocities toward zero, per s. Default `1`.
    pub velocity: f64,
    /// `w_qdd`: input effort, per s. Default `0.02`.
    pub input: f64,
    /// `w_jerk`: jerk penalty in s (the normalised jerk is in s⁻¹); `0`
    /// removes the term. Default `0.2`.
    pub input_rate: f64,
    /// `w_q,N`: extra terminal position cost. Default `1`.
    pub terminal_position: f64,
    /// `w_qd,N`: extra terminal velocity cost. Default `1`.
    pub terminal_velocity: f64,
}

impl Default for Weights {
    fn default() -> Self {
        Weights {
            specific_force: [20.0, 20.0, 10.0],
            body_rate: [200.0; 3],
            specific_force_rate: [1.0; 3],
            angular_acceleration: [10.0, 10.0, 100.0],
            position: 0.4,
            velocity: 1.0,
            input: 0.02,
            input_rate: 0.2,
            terminal_position: 1.0,
            terminal_velocity: 1.0,
        }
    }
}

impl Weights {
    /// The tracking weights `[w_f, w_ω]` in the order of the outputs
    /// `[f_x, f_y, f_z, ω_x, ω_y, ω_z]`.
    pub fn tracking(&self) -> [f64; 6] {
        let (f, w) = (self.specific_force, self.body_rate);
        [f[0], f[1], f[2], w[0], w[1], w[2]]
    }

    /// The weights of the tracking error's rate `[w_ḟ, w_ω̇]` in the order
    /// of the outputs.
    ///
    /// # Example
    ///
    /// ```
    /// let mut w = mpc::Weights::default();
    /// w.specific_force_rate = [1.0, 2.0, 3.0];
    /// w.angular_acceleration = [4.0, 5.0, 6.0];
    /// assert_eq!(w.error_rate(), [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
    /// ```
    pub fn error_rate(&self) -> [f64; 6] {
        let (f, w) = (self.specific_force_rate, self.angular_acceleration);
        [f[0], f[1], f[2], w[0], w[1], w[2]]
    }
}

/// A field of [`Weights`] by its name (`specific_force`, `input_rate`,
/// ...): the keys of a configuration's `[mpc.weights]` table and of the
/// command line's `--weight`.
///
/// # Example
///
/// ```
/// use mpc::{Weight, Weights};
/// let mut w = Weights::default();
/// w.set("body_rate".parse().unwrap(), &[100.0, 100.0, 300.0]).unwrap();
/// w.set(Weight::Input, &[0.05]).unwrap();
/// assert_eq!((w.body_rate, w.input), ([100.0, 100.0, 300.0], 0.05));
/// assert!(w.set(Weight::Input, &[1.0, 2.0]).is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Display, EnumString, IntoStaticStr, VariantNames)]
#[strum(
    serialize_all = "snake_case",
    parse_err_ty = UnknownWeight,
    parse_err_fn = UnknownWeight::new
)]
pub enum Weight {
    /// [`Weights::specific_force`] (three values).
    SpecificForce,
    /// [`Weights::body_rate`] (three values).
    BodyRate,
    /// [`Weights::specific_force_rate`] (three values).
    SpecificForceRate,
    /// [`Weights::angular_acceleration`] (three values).
    AngularAcceleration,
    /// [`Weights::position`].
    Position,
    /// [`Weights::velocity`].
    Velocity,
    /// [`Weights::input`].
    Input,
    /// [`Weights::input_rate`].
    InputRate,
    /// [`Weights::terminal_position`].
    TerminalPosition,
    /// [`Weights::terminal_velocity`].
    TerminalVelocity,
}

/// A weight name that is not one of [`Weight`]'s.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("unknown weight `{0}`: expected one of {names}", names = <Weight as strum::VariantNames>::VARIANTS.join(", "))]
pub struct UnknownWeight(pub String);

impl UnknownWeight {
    fn new(name: &str) -> Self {
        UnknownWeight(name.to_owned())
    }
}

impl Weights {
    /// Sets `weight` to `values`: three (per body axis x, y, z) for the
    /// tracking weights, one for the others. The values are checked by
    /// [`SettingsBuilder::build`].
    pub fn set(&mut self, weight: Weight, values: &[f64]) -> Result<(), Error> {
        let axes = match weight {
            Weight::SpecificForce => Some(&mut self.specific_force),
            Weight::BodyRate => Some(&mut self.body_rate),
            Weight::SpecificForceRate => Some(&mut self.specific_force_rate),
            Weight::AngularAcceleration => Some(&mut self.angular_acceleration),
            _ => None,
        };
        let expected = if axes.is_some() { 3 } else { 1 };
        if values.len() != expected {
            return Err(Error::WeightValues {
                weight,
                expected,
                got: values.len(),
            });
        }
        let slot = match (axes, weight) {
            (Some(axes), _) => {
                axes.copy_from_slice(values);
                return Ok(());
            }
            (None, Weight::Position) => &mut self.position,
            (None, Weight::Velocity) => &mut self.velocity,
            (None, Weight::Input) => &mut self.input,
            (None, Weight::InputRate) => &mut self.input_rate,
            (None, Weight::TerminalPosition) => &mut self.terminal_position,
            (None, _) => &mut self.terminal_velocity,
        };
        *slot = values[0];
        Ok(())
    }

    fn validate(&self) -> Result<(), Error> {
        let named = [
            ("weights.specific_force[0]", self.specific_force[0]),
            ("weights.specific_force[1]", self.specific_force[1]),
            ("weights.specific_force[2]", self.specific_force[2]),
            ("weights.body_rate[0]", self.body_rate[0]),
            ("weights.body_rate[1]", self.body_rate[1]),
            ("weights.body_rate[2]", self.body_rate[2]),
            (
                "weights.specific_force_rate[0]",
                self.specific_force_rate[0],
            ),
            (
                "weights.specific_force_rate[1]",
                self.specific_force_rate[1],
            ),
            (
                "weights.specific_force_rate[2]",
                self.specific_force_rate[2],
            ),
            (
                "weights.angular_acceleration[0]",
                self.angular_acceleration[0],
            ),
            (
                "weights.angular_acceleration[1]",
                self.angular_acceleration[1],
            ),
            (
                "weights.angular_acceleration[2]",
                self.angular_acceleration[2],
            ),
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
        let mut s = self.inner;
        if !(1..=1000).contains(&s.horizon) {
            return Err(Error::InvalidSetting {
                field: "horizon",
                value: s.horizon as f64,
                reason: "must be in 1..=1000",
            });
        }
        crate::timing::check_dt(s.dt)?;
        s.blocks = s.blocking.blocks(s.horizon)?;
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
        Ok(s)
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
