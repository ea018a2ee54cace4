//! The MPC one tick ahead in a worker thread: the solve for the next tick
//! runs while the motion system executes the current one.

use std::sync::{Arc, Condvar, Mutex, MutexGuard};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use crate::chain::Chain;
use crate::command::{Command, FallbackAction, FallbackReason, Status};
use crate::cueing::MotionCueing;
use crate::error::Error;
use crate::mpc::Mpc;
use crate::safety::Envelope;
use crate::state::{State, MAX_DOF};

/// Largest difference between the measured state and the state a command
/// was planned for (relative to the position and velocity half-ranges)
/// that still counts as the same state.
const STATE_MATCH: f64 = 1e-9;

/// [`Mpc`] pipelined over a worker thread.
///
/// At tick `k` the caller's [`Pipelined::step`] takes the command the
/// worker planned during tick `k − 1` for the state predicted at `k`,
/// checks it on the measured state (the exact admissibility check of the
/// MPC) and hands the worker the next job: the state at `k + 1` predicted
/// by exact integration of the command (the plant is a double integrator
/// per DoF, so the prediction is exact when the motion system follows its
/// commands), and the reference window from row 1 on. So the solve has a
/// whole tick, and the step itself only waits for it, checks and copies.
///
/// The commands are those of [`Mpc::step`] on the same states: when the
/// measured state equals the prediction (to 1e-9 of the ranges), the
/// command applied at `k` is the one the MPC computes at `k`, and the
/// reference the MPC sees at `k` is the window passed at `k − 1` from its
/// second row (a live reference is one tick older). Every command was
/// checked by the MPC (legs included) for the state it is applied at. A
/// step waits for the worker at most [`crate::Settings::deadline`] (without
/// a deadline, as long as it takes: offline runs then give exactly the
/// MPC's commands); if the worker is late, the step applies the substitute
/// the worker checked for this state with its last plan (that plan's next
/// input if safe, else braking) and tells the worker what was applied; if
/// the motion system did not follow the last command (the state differs
/// from the prediction), the step plans for the measured state and waits
/// for it. The worker's own solve has the same deadline, counted from the
/// hand-over a tick earlier.
///
/// `step` allocates nothing; the worker runs until the `Pipelined` is
/// dropped or [`Pipelined::into_inner`] returns the MPC.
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
/// # let limits = || Limits { q_min: vec![-0.5], q_max: vec![0.5], qd_min: vec![-1.0], qd_max: vec![1.0], qdd_min: vec![-5.0], qdd_max: vec![5.0] };
/// use mpc::{Mpc, Pipelined, Settings, State};
/// use studies::simulate;
/// let settings = Settings::builder().horizon(20).build().unwrap();
/// let reference = vec![[1.0, 0.0, 9.81, 0.0, 0.0, 0.0]; 40];
/// let neutral = State::neutral(1).unwrap();
/// let mut direct = Mpc::new(Point(limits()), settings.clone()).unwrap();
/// let mut pipelined = Pipelined::new(Mpc::new(Point(limits()), settings).unwrap()).unwrap();
/// let a = simulate(&Point(limits()), &mut direct, &reference, &neutral);
/// let b = simulate(&Point(limits()), &mut pipelined, &reference, &neutral);
/// assert_eq!(a.records()[39].qdd, b.records()[39].qdd); // the same commands
/// ```
pub struct Pipelined<C: Chain + Send + 'static> {
    shared: Arc<Shared>,
    worker: Option<JoinHandle<Mpc<C>>>,
    envelope: Envelope,
    dt: f64,
    /// How long a step waits for the worker (`None`: until it is done).
    wait: Option<Duration>,
    /// Rows of the reference window the MPC uses.
    horizon: usize,
    /// The last outcome taken from the worker (for the fallback's
    /// previous-plan input).
    last: Outcome,
    /// Whether a job is with the worker.
    pending: bool,
    /// Ticks stepped.
    tick: u64,
}

/// The slot between the caller and the worker, behind one mutex.
struct Shared {
    slot: Mutex<Slot>,
    changed: Condvar,
}

struct Slot {
    /// The job for the worker (taken by it), with its buffer.
    job: Job,
    job_ready: bool,
    /// The worker's answer to the last job.
    outcome: Outcome,
    outcome_ready: bool,
    /// The worker is on a job.
    busy: bool,
    stop: bool,
}

#[derive(Clone)]
struct Job {
    tick: u64,
    state: State,
    /// The state of the tick before.
    previous: State,
    /// What was applied in the tick before, if the MPC did not plan it.
    overridden: Option<[f64; MAX_DOF]>,
    reference: Vec<[f64; 6]>,
    rows: usize,
}

#[derive(Clone, Copy)]
struct Outcome {
    tick: u64,
    /// The state the command was planned for.
    state: State,
    command: Command,
    /// The safe substitute for the tick after, for the state the command
    /// leads to.
    substitute: Option<Substitute>,
    /// Time the worker spent in `Mpc::step`.
    solve: Duration,
}

impl<C: Chain + Send + 'static> Pipelined<C> {
    /// Moves `mpc` into a new worker thread.
    pub fn new(mpc: Mpc<C>) -> Result<Self, Error> {
        let settings = mpc.settings().clone();
        let n = mpc.chain().dof();
        let envelope = Envelope::new(mpc.chain().limits(), mpc.chain().dof_names(), settings.dt())?
            .with_legs(mpc.chain().legs());
        let neutral = State::neutral(n)?;
        let idle = Outcome {
            tick: 0,
            state: neutral,
            command: Command::new(&[0.0; MAX_DOF][..n], Status::Solved, 0, 0),
            substitute: None,
            solve: Duration::ZERO,
        };
        let job = Job {
            tick: 0,
            state: neutral,
            previous: neutral,
            overridden: None,
            reference: vec![[0.0; 6]; settings.horizon()],
            rows: 0,
        };
        let shared = Arc::new(Shared {
            slot: Mutex::new(Slot {
                job: job.clone(),
                job_ready: false,
                outcome: idle,
                outcome_ready: false,
                busy: false,
                stop: false,
            }),
            changed: Condvar::new(),
        });
        let worker_shared = Arc::clone(&shared);
        let worker = std::thread::Builder::new()
            .name("cuegen-mpc".into())
            .spawn(move || work(mpc, &worker_shared, job))
            .map_err(|e| Error::Solver(format!("starting the MPC worker thread: {e}")))?;
        Ok(Pipelined {
            shared,
            worker: Some(worker),
            envelope,
            dt: settings.dt(),
            wait: settings.deadline(),
            horizon: settings.horizon(),
            last: idle,
            pending: false,
            tick: 0,
        })
    }

    /// Stops the worker and returns the MPC (with its plan and counters).
    /// The worker plans one tick ahead, so after `k` steps the MPC has
    /// stepped `k + 1` times (its plan starts at the state the last
    /// command leads to).
    pub fn into_inner(mut self) -> Mpc<C> {
        self.stop().expect("the worker thread is running")
    }

    /// Time the worker spent on the command the last step applied.
    pub fn last_solve_time(&self) -> Duration {
        self.last.solve
    }

    /// One control step from the measured `state` (see the type docs).
    pub fn step(&mut self, state: &State, reference: &[[f64; 6]]) -> Command {
        let start = Instant::now();
        let n = self.envelope.dof();
        if state.dof() != n {
            // The worker cannot plan from this; the MPC's own check answers.
            return self.solve_now(state, reference);
        }
        if !self.pending {
            // First tick (or after a wrong-sized state): plan for this state now.
            return self.solve_now(state, reference);
        }
        let deadline = self.wait.map(|wait| start + wait);
        let mut slot = lock(&self.shared);
        while !(slot.outcome_ready && slot.outcome.tick == self.tick) {
            slot = match deadline {
                None => wait_change(&self.shared, slot),
                Some(at) => {
                    let now = Instant::now();
                    if now >= at {
                        break;
                    }
                    self.shared
                        .changed
                        .wait_timeout(slot, at - now)
                        .expect("the MPC worker does not panic")
                        .0
                }
            };
        }
        let ready = slot.outcome_ready && slot.outcome.tick == self.tick;
        let planned = ready.then(|| {
            slot.outcome_ready = false;
            slot.outcome
        });
        drop(slot);
        let command = match planned {
            // Planned and checked by the MPC for this very state.
            Some(outcome) if self.matches(&outcome.state, state) => {
                self.last = outcome;
                outcome.command
            }
            // The motion system did not follow the last command: plan anew.
            Some(_) => return self.solve_now(state, reference),
            None => self.late(state),
        };
        let overridden = planned.is_none().then(|| pad(command.qdd()));
        self.hand_over(state, &command, overridden, reference);
        command
    }

    /// The command of a tick the worker missed: the substitute it checked
    /// (legs included) for this state, else braking.
    fn late(&self, state: &State) -> Command {
        let n = self.envelope.dof();
        let reason = FallbackReason::DeadlineMiss;
        if let Some(s) = self
            .last
            .substitute
            .filter(|s| self.matches(&s.state, state))
        {
            let status = Status::Fallback {
                reason,
                action: s.action,
            };
            return Command::new(&s.qdd[..n], status, 0, 0);
        }
        // Only when the motion system left the predicted path: braking is
        // within the box limits; its legs were not checked.
        let mut u = [0.0; MAX_DOF];
        self.envelope.brake(state, &mut u[..n]);
        let status = Status::Fallback {
            reason,
            action: FallbackAction::Brake,
        };
        Command::new(&u[..n], status, 0, 0)
    }

    /// Plans for `state` on the worker and waits for it (no deadline).
    fn solve_now(&mut self, state: &State, reference: &[[f64; 6]]) -> Command {
        let mut slot = post(
            &self.shared,
            &mut self.tick,
            JobData::new((*state, *state), None, reference, self.horizon),
        );
        while !(slot.outcome_ready && slot.outcome.tick == self.tick) {
            slot = wait_change(&self.shared, slot);
        }
        slot.outcome_ready = false;
        self.last = slot.outcome;
        drop(slot);
        let command = self.last.command;
        if state.dof() == self.envelope.dof() {
            self.hand_over(state, &command, None, reference);
        } else {
            self.pending = false;
        }
        command
    }

    /// Gives the worker the job of the next tick: the state `command`
    /// leads to from `state`, and the window from its second row.
    fn hand_over(
        &mut self,
        state: &State,
        command: &Command,
        overridden: Option<[f64; MAX_DOF]>,
        reference: &[[f64; 6]],
    ) {
        let Ok(next) = state.advanced(command.qdd(), self.dt) else {
            self.pending = false;
            return;
        };
        let window = reference
            .get(1..)
            .filter(|w| !w.is_empty())
            .unwrap_or(reference);
        drop(post(
            &self.shared,
            &mut self.tick,
            JobData::new((next, *state), overridden, window, self.horizon),
        ));
        self.pending = true;
    }

    fn matches(&self, planned: &State, measured: &State) -> bool {
        (0..self.envelope.dof()).all(|i| {
            let (sq, sqd, _) = self.envelope.half_ranges(i);
            (planned.q()[i] - measured.q()[i]).abs() <= STATE_MATCH * sq
                && (planned.qd()[i] - measured.qd()[i]).abs() <= STATE_MATCH * sqd
        })
    }

    /// Lets the worker finish the jobs it has, then stops it.
    fn stop(&mut self) -> Option<Mpc<C>> {
        let worker = self.worker.take()?;
        let mut slot = lock(&self.shared);
        while slot.job_ready || slot.busy {
            slot = wait_change(&self.shared, slot);
        }
        slot.stop = true;
        drop(slot);
        self.shared.changed.notify_all();
        worker.join().ok()
    }
}

impl<C: Chain + Send + 'static> Drop for Pipelined<C> {
    fn drop(&mut self) {
        self.stop();
    }
}

impl<C: Chain + Send + 'static> MotionCueing for Pipelined<C> {
    fn dt(&self) -> f64 {
        self.dt
    }

    fn step(&mut self, state: &State, reference: &[[f64; 6]]) -> Command {
        Pipelined::step(self, state, reference)
    }
}

fn lock(shared: &Shared) -> MutexGuard<'_, Slot> {
    shared.slot.lock().expect("the MPC worker does not panic")
}

fn wait_change<'a>(shared: &Shared, slot: MutexGuard<'a, Slot>) -> MutexGuard<'a, Slot> {
    shared
        .changed
        .wait(slot)
        .expect("the MPC worker does not panic")
}

/// A command for the tick after a planned one, checked for the state the
/// planned command leads to.
#[derive(Clone, Copy)]
struct Substitute {
    state: State,
    qdd: [f64; MAX_DOF],
    action: FallbackAction,
}

/// The MPC's substitute (its plan's next input if safe, else braking) for
/// the state `command` leads to from `state`.
fn substitute<C: Chain>(mpc: &Mpc<C>, state: &State, command: &Command) -> Option<Substitute> {
    let n = mpc.chain().dof();
    if state.dof() != n {
        return None;
    }
    let dt = mpc.settings().dt();
    let next = state.advanced(command.qdd(), dt).ok()?;
    let planned = mpc.plan().sample(dt);
    let (qdd, action) = mpc.substitute(&next, planned.as_ref().map(|p| p.qdd()));
    Some(Substitute {
        state: next,
        qdd,
        action,
    })
}

fn pad(qdd: &[f64]) -> [f64; MAX_DOF] {
    let mut u = [0.0; MAX_DOF];
    u[..qdd.len()].copy_from_slice(qdd);
    u
}

/// What the caller posts for the worker, borrowed until it is copied into
/// the slot's buffer (allocated once for `horizon` rows).
struct JobData<'r> {
    states: (State, State),
    overridden: Option<[f64; MAX_DOF]>,
    reference: &'r [[f64; 6]],
}

impl<'r> JobData<'r> {
    fn new(
        states: (State, State),
        overridden: Option<[f64; MAX_DOF]>,
        reference: &'r [[f64; 6]],
        horizon: usize,
    ) -> Self {
        JobData {
            states,
            overridden,
            reference: &reference[..reference.len().min(horizon)],
        }
    }
}

/// Posts the job of the next tick once the worker has taken the one before
/// (it may still be solving it), and returns the locked slot.
fn post<'a>(shared: &'a Shared, tick: &mut u64, data: JobData<'_>) -> MutexGuard<'a, Slot> {
    let mut slot = lock(shared);
    while slot.job_ready {
        slot = wait_change(shared, slot);
    }
    *tick += 1;
    let job = &mut slot.job;
    let rows = data.reference.len();
    job.tick = *tick;
    (job.state, job.previous) = data.states;
    job.overridden = data.overridden;
    job.reference[..rows].copy_from_slice(data.reference);
    job.rows = rows;
    slot.job_ready = true;
    shared.changed.notify_all();
    slot
}

/// The worker: takes a job, steps the MPC, posts the outcome.
fn work<C: Chain>(mut mpc: Mpc<C>, shared: &Shared, mut job: Job) -> Mpc<C> {
    loop {
        {
            let mut slot = shared.slot.lock().expect("the caller does not panic");
            while !slot.job_ready && !slot.stop {
                slot = shared
                    .changed
                    .wait(slot)
                    .expect("the caller does not panic");
            }
            if slot.stop {
                return mpc;
            }
            std::mem::swap(&mut job, &mut slot.job);
            slot.job_ready = false;
            slot.busy = true;
            shared.changed.notify_all();
        }
        if let Some(u) = job.overridden {
            mpc.applied(&job.previous, &u[..job.previous.dof()], true);
        }
        let start = Instant::now();
        let command = mpc.step(&job.state, &job.reference[..job.rows]);
        let solve = start.elapsed();
        let substitute = substitute(&mpc, &job.state, &command);
        let mut slot = shared.slot.lock().expect("the caller does not panic");
        slot.outcome = Outcome {
            tick: job.tick,
            state: job.state,
            command,
            substitute,
            solve,
        };
        slot.outcome_ready = true;
        slot.busy = false;
        shared.changed.notify_all();
    }
}
