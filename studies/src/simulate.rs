//! Closed-loop simulation: a motion-cueing algorithm drives the chain,
//! integrated exactly as the double integrator it commands. One loop,
//! [`simulate_with`]; what is kept of it is up to its [`Observer`].

use std::time::{Duration, Instant};

use crate::integrator;
use crate::observer::{LegStep, Observer, Step, LEG_SUBSTEPS};
use crate::windows::ReferenceWindows;
use mpc::{
    Chain, HexapodLimits, LegLimits, LegOutputs, Legs, Limits, MotionCueing, State, Status, MAX_DOF,
};

/// One simulated step `k` (time `k·dt`).
#[derive(Clone, Debug, PartialEq)]
pub struct Record {
    /// Positions at the start of the step.
    pub q: Vec<f64>,
    /// Velocities at the start of the step.
    pub qd: Vec<f64>,
    /// Commanded (and applied) accelerations, held for the step.
    pub qdd: Vec<f64>,
    /// Achieved outputs `[f_crp, ω]` of the plant at the start of the step.
    pub y: [f64; 6],
    /// Reference sample of the step.
    pub y_ref: [f64; 6],
    /// Wall-clock time of the controller's step.
    pub step_time: Duration,
    /// Status of the command.
    pub status: Status,
    /// Interior-point iterations of the step.
    pub solver_iterations: u32,
}

/// A closed-loop run with every step recorded; see [`simulate`] and
/// [`Recorder`].
#[derive(Clone, Debug)]
pub struct Simulation {
    dt: f64,
    limits: Limits,
    /// Whether each DoF's position box is a limit of the plant.
    boxed: Vec<bool>,
    records: Vec<Record>,
    /// The leg limits and the legs of every step, with a hexapod geometry.
    legs: Option<(LegLimits, Vec<LegStep>)>,
    final_state: State,
}

impl Simulation {
    /// A run made of hand-made records, for the metrics' tests.
    #[cfg(test)]
    pub(crate) fn from_parts(
        dt: f64,
        limits: Limits,
        records: Vec<Record>,
        final_state: State,
    ) -> Self {
        Simulation {
            dt,
            boxed: vec![true; limits.q_min.len()],
            limits,
            records,
            legs: None,
            final_state,
        }
    }
    /// Step length in s.
    pub fn dt(&self) -> f64 {
        self.dt
    }
    /// The plant's limits.
    pub fn limits(&self) -> &Limits {
        &self.limits
    }
    /// Per-step records.
    pub fn records(&self) -> &[Record] {
        &self.records
    }
    /// Whether the position box of DoF `i` is a limit of the plant (not
    /// for a hexapod's DoFs in [`HexapodLimits::Legs`]).
    pub fn is_boxed(&self, i: usize) -> bool {
        self.boxed[i]
    }
    /// [`Simulation::is_boxed`] of every DoF.
    pub(crate) fn boxed(&self) -> &[bool] {
        &self.boxed
    }
    /// The legs of every step, one per record (`length` holds `l_1 … l_6`
    /// at the step's start), if the plant has a hexapod geometry.
    pub fn legs(&self) -> Option<&[LegStep]> {
        self.legs.as_ref().map(|(_, steps)| steps.as_slice())
    }
    /// The plant's leg limits, if it has a hexapod geometry.
    pub fn leg_limits(&self) -> Option<&LegLimits> {
        self.legs.as_ref().map(|(limits, _)| limits)
    }
    /// State after the last step.
    pub fn final_state(&self) -> &State {
        &self.final_state
    }
}

/// Runs `cueing` on `plant` from `initial` for `reference.len()` steps and
/// records every step ([`Recorder`]); step `k` receives the window
/// `reference[k..]` and the plant evolves by exact integration of the
/// commanded accelerations. Allocates the records.
///
/// # Example
///
/// ```
/// # use mpc::{Chain, Limits};
/// # struct Point(Limits);
/// # impl Chain for Point {
/// #     fn dof(&self) -> usize { 1 }
/// #     fn dof_names(&self) -> &[&str] { &["x"] }
/// #     fn limits(&self) -> &Limits { &self.0 }
/// #     fn jacobian_rows(&self) -> &[usize] { &[0] }
/// #     fn jacobian_cols(&self) -> &[usize] { &[2] }
/// #     fn eval(&self, _: &[f64], _: &[f64], a: &[f64], y: &mut [f64; 6]) { *y = [a[0], 0.0, 9.81, 0.0, 0.0, 0.0]; }
/// #     fn eval_with_jacobian(&self, q: &[f64], v: &[f64], a: &[f64], y: &mut [f64; 6], j: &mut [f64]) { self.eval(q, v, a, y); j[0] = 1.0; }
/// # }
/// # let limits = Limits { q_min: vec![-0.5], q_max: vec![0.5], qd_min: vec![-1.0], qd_max: vec![1.0], qdd_min: vec![-5.0], qdd_max: vec![5.0] };
/// use mpc::{Mpc, Settings, State};
/// use studies::simulate;
/// let chain = Point(limits);
/// let mut mpc = Mpc::new(&chain, Settings::builder().horizon(20).build().unwrap()).unwrap();
/// let reference = vec![[1.0, 0.0, 9.81, 0.0, 0.0, 0.0]; 40];
/// let run = simulate(&chain, &mut mpc, &reference, &State::neutral(1).unwrap());
/// let m = run.metrics();
/// assert_eq!(m.limit_violations, 0);
/// assert!(m.workspace_use[0] <= 1.0);
/// assert!(m.smoothness.jerk_rms[0].is_finite());
/// ```
pub fn simulate<C: MotionCueing + ?Sized>(
    plant: &dyn Chain,
    cueing: &mut C,
    reference: &[[f64; 6]],
    initial: &State,
) -> Simulation {
    let mut recorder = Recorder::new(plant, cueing.dt(), reference.len());
    let last = simulate_with(plant, cueing, reference, initial, &mut recorder);
    recorder.finish(last)
}

/// The closed loop: runs `cueing` on `plant` from `initial` for
/// `reference.steps()` steps, step `k` on the window
/// `reference.window(k)`, the plant integrated exactly under each command,
/// and shows every step to `observer` (see [`Observer`]), with the legs
/// over the step if the plant has a hexapod geometry ([`Step::legs`]).
/// Returns the state after the last step. Allocates nothing of its own, so
/// the memory of a run is what the observer keeps.
///
/// See [`Observer`] for an example.
pub fn simulate_with<C, R, O>(
    plant: &dyn Chain,
    cueing: &mut C,
    reference: &R,
    initial: &State,
    observer: &mut O,
) -> State
where
    C: MotionCueing + ?Sized,
    R: ReferenceWindows + ?Sized,
    O: Observer<C> + ?Sized,
{
    let dt = cueing.dt();
    let mut state = *initial;
    for k in 0..reference.steps() {
        let window = reference.window(k);
        let start = Instant::now();
        let command = cueing.step(&state, window);
        let step_time = start.elapsed();
        let qdd = command.qdd();
        let mut y = [0.0; 6];
        plant.eval(state.q(), state.qd(), qdd, &mut y);
        let step = Step {
            k,
            dt,
            state: &state,
            command: &command,
            y,
            y_ref: window[0],
            start,
            step_time,
            legs: plant.legs().map(|legs| leg_step(legs, &state, qdd, dt)),
        };
        observer.observe(&step, cueing);
        state = state
            .advanced(qdd, dt)
            .expect("exact integration of finite commands is finite");
    }
    state
}

/// The legs of the step from `state` under `qdd` for `dt`.
fn leg_step(legs: &dyn Legs, state: &State, qdd: &[f64], dt: f64) -> LegStep {
    let n = state.dof();
    let mut jac = [0.0; 6 * MAX_DOF];
    let jac = &mut jac[..legs.leg_jacobian_rows().len()];
    let mut out = LegOutputs::default();
    let mut step = LegStep {
        length: [0.0; 6],
        shortest: [f64::INFINITY; 6],
        longest: [f64::NEG_INFINITY; 6],
        fastest: [0.0; 6],
    };
    let (mut q, mut qd) = ([0.0; MAX_DOF], [0.0; MAX_DOF]);
    for j in 0..=LEG_SUBSTEPS {
        let tau = dt * j as f64 / LEG_SUBSTEPS as f64;
        for i in 0..n {
            (q[i], qd[i]) = integrator::step(state.q()[i], state.qd()[i], qdd[i], tau);
        }
        legs.eval_legs(&q[..n], &qd[..n], qdd, &mut out, jac);
        if j == 0 {
            step.length = out.length;
        }
        for leg in 0..6 {
            step.shortest[leg] = step.shortest[leg].min(out.length[leg]);
            step.longest[leg] = step.longest[leg].max(out.length[leg]);
            let speed = out.velocity[leg].abs();
            step.fastest[leg] = if speed.is_nan() {
                f64::INFINITY
            } else {
                step.fastest[leg].max(speed)
            };
        }
    }
    step
}

/// Whether the position box of each DoF of `plant` is a limit: not for the
/// DoFs of its legs in [`HexapodLimits::Legs`].
pub(crate) fn boxed_dofs(plant: &dyn Chain) -> Vec<bool> {
    let mut boxed = vec![true; plant.dof()];
    if let Some(legs) = plant
        .legs()
        .filter(|l| l.hexapod_limits() == HexapodLimits::Legs)
    {
        for &i in legs.leg_jacobian_cols() {
            boxed[i] = false;
        }
    }
    boxed
}

/// The [`Observer`] that keeps every step as a [`Record`]; the
/// [`Simulation`] it makes gives the run's [`Metrics`].
#[derive(Clone, Debug)]
pub struct Recorder {
    dt: f64,
    limits: Limits,
    boxed: Vec<bool>,
    records: Vec<Record>,
    legs: Option<(LegLimits, Vec<LegStep>)>,
}

impl Recorder {
    /// A recorder for a run on `plant` at step `dt`, with room for
    /// `steps` records.
    pub fn new(plant: &dyn Chain, dt: f64, steps: usize) -> Self {
        Recorder {
            dt,
            limits: plant.limits().clone(),
            boxed: boxed_dofs(plant),
            records: Vec::with_capacity(steps),
            legs: plant
                .legs()
                .map(|l| (*l.leg_limits(), Vec::with_capacity(steps))),
        }
    }

    /// The run, ending in `final_state` (what [`simulate_with`] returns).
    pub fn finish(self, final_state: State) -> Simulation {
        Simulation {
            dt: self.dt,
            limits: self.limits,
            boxed: self.boxed,
            records: self.records,
            legs: self.legs,
            final_state,
        }
    }
}

impl<C: ?Sized> Observer<C> for Recorder {
    fn observe(&mut self, step: &Step<'_>, _: &C) {
        let qdd = step.command.qdd();
        self.records.push(Record {
            q: step.state.q().to_vec(),
            qd: step.state.qd().to_vec(),
            qdd: qdd.to_vec(),
            y: step.y,
            y_ref: step.y_ref,
            step_time: step.step_time,
            status: step.command.status(),
            solver_iterations: step.command.solver_iterations(),
        });
        if let (Some((_, steps)), Some(legs)) = (&mut self.legs, step.legs) {
            steps.push(legs);
        }
    }
}
