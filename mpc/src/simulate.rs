//! Closed-loop simulation: a motion-cueing algorithm drives the chain,
//! integrated exactly as the double integrator it commands.

use std::time::{Duration, Instant};

use crate::chain::{Chain, Limits};
use crate::command::Status;
use crate::cueing::MotionCueing;
use crate::integrator;
use crate::metrics::Metrics;
use crate::state::{State, MAX_DOF};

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

/// A closed-loop run; see [`simulate`].
#[derive(Clone, Debug)]
pub struct Simulation {
    dt: f64,
    limits: Limits,
    records: Vec<Record>,
    final_state: State,
}

impl Simulation {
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
    /// State after the last step.
    pub fn final_state(&self) -> &State {
        &self.final_state
    }
    /// Cueing and timing metrics of the run.
    pub fn metrics(&self) -> Metrics {
        Metrics::new(self)
    }
}

/// Runs `cueing` on `plant` from `initial` for `reference.len()` steps;
/// step `k` receives the window `reference[k..]` and the plant evolves by
/// exact integration of the commanded accelerations. Allocates the records.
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
/// use mpc::{simulate, Mpc, Settings, State};
/// let chain = Point(limits);
/// let mut mpc = Mpc::new(&chain, Settings::builder().horizon(20).build().unwrap()).unwrap();
/// let reference = vec![[1.0, 0.0, 9.81, 0.0, 0.0, 0.0]; 40];
/// let run = simulate(&chain, &mut mpc, &reference, &State::neutral(1).unwrap());
/// let m = run.metrics();
/// assert_eq!(m.limit_violations, 0);
/// assert!(m.workspace_use[0] <= 1.0);
/// ```
pub fn simulate(
    plant: &dyn Chain,
    cueing: &mut dyn MotionCueing,
    reference: &[[f64; 6]],
    initial: &State,
) -> Simulation {
    simulate_with_progress(plant, cueing, reference, initial, &mut |_| {})
}

/// [`simulate`], calling `progress(k)` after step `k` (for progress bars).
pub fn simulate_with_progress(
    plant: &dyn Chain,
    cueing: &mut dyn MotionCueing,
    reference: &[[f64; 6]],
    initial: &State,
    progress: &mut dyn FnMut(usize),
) -> Simulation {
    let n = plant.dof();
    let dt = cueing.dt();
    let mut state = *initial;
    let mut records = Vec::with_capacity(reference.len());
    for (k, y_ref) in reference.iter().enumerate() {
        let start = Instant::now();
        let command = cueing.step(&state, &reference[k..]);
        let step_time = start.elapsed();
        let qdd = command.qdd();
        let mut y = [0.0; 6];
        plant.eval(state.q(), state.qd(), qdd, &mut y);
        records.push(Record {
            q: state.q().to_vec(),
            qd: state.qd().to_vec(),
            qdd: qdd.to_vec(),
            y,
            y_ref: *y_ref,
            step_time,
            status: command.status(),
            solver_iterations: command.solver_iterations(),
        });
        let (mut q, mut qd) = ([0.0; MAX_DOF], [0.0; MAX_DOF]);
        for i in 0..n {
            (q[i], qd[i]) = integrator::step(state.q()[i], state.qd()[i], qdd[i], dt);
        }
        state =
            State::new(&q[..n], &qd[..n]).expect("exact integration of finite commands is finite");
        progress(k);
    }
    Simulation {
        dt,
        limits: plant.limits().clone(),
        records,
        final_state: state,
    }
}
