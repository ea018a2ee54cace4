//! Closed-loop motion cueing runs: a chain, a reference, a controller
//! (an MPC mode or the washout baseline), simulated with the exact chain as
//! the plant, and the run sampled at a servo rate.

use std::path::PathBuf;

use kinematics_gen::Variant;
use mpc::{Chain, Preview, Previewed, Settings, State, Status};
use studies::{simulate_with, MetricsSettings, Recorder, Reference, Scenario, Simulation, Step};

use crate::chain_source::ResolvedChain;
use crate::controller::{Controller, CueMode};
use crate::error::Error;

/// Where the vehicle motion comes from.
#[derive(Clone, Debug, PartialEq)]
pub enum ReferenceSource {
    /// A built-in scenario.
    Scenario(Scenario),
    /// A CSV file (`t, f_x, f_y, f_z, omega_x, omega_y, omega_z`).
    Csv(PathBuf),
}

impl ReferenceSource {
    /// Name for reports: the scenario name or the file name.
    pub fn name(&self) -> String {
        match self {
            ReferenceSource::Scenario(s) => s.name().to_owned(),
            ReferenceSource::Csv(p) => p.display().to_string(),
        }
    }

    /// The reference sampled at `dt`.
    pub fn load(&self, dt: f64) -> Result<Reference, Error> {
        Ok(match self {
            ReferenceSource::Scenario(s) => s.reference(dt)?,
            ReferenceSource::Csv(p) => studies::read_reference_csv(p, dt)?,
        })
    }
}

/// How a closed-loop run is set up.
#[derive(Clone, Debug)]
pub struct RunSettings {
    /// The cueing algorithm.
    pub mode: CueMode,
    /// The MPC settings, validated (their step also sets the washout
    /// filter's); an MPC mode's run uses them in its [`Self::mode`].
    pub settings: Settings,
    /// Run an MPC mode pipelined over a worker thread.
    pub pipelined: bool,
    /// The reference the controller sees ahead of the present sample.
    pub preview: Preview,
}

impl RunSettings {
    /// `mode` with `settings`, on the loop's thread, with the recorded
    /// preview.
    pub fn new(mode: CueMode, settings: Settings) -> Self {
        RunSettings {
            mode,
            settings,
            pipelined: false,
            preview: Preview::Recorded,
        }
    }
}

/// The controller of `run` on the exact variant of `chain`, fed the
/// reference through `run.preview`.
pub fn controller(
    chain: &ResolvedChain,
    run: &RunSettings,
) -> Result<Previewed<Controller>, Error> {
    let controller = Controller::new(chain, run.mode, &run.settings, run.pipelined)?;
    Ok(Previewed::new(
        controller,
        run.preview,
        chain.chain(Variant::Exact)?.rest(),
        run.settings.horizon(),
    )?)
}

/// How a run with `settings` is measured: false rotation against the
/// MPC's limit (3 °/s, [`mpc::perception::ROTATION_RATE`], without one)
/// and deadline misses against its deadline.
pub fn metrics_settings(settings: &Settings) -> Result<MetricsSettings, mpc::Error> {
    MetricsSettings::builder()
        .false_rotation_threshold(
            settings
                .false_rotation_limit()
                .unwrap_or(mpc::perception::ROTATION_RATE),
        )
        .deadline(settings.deadline())
        .build()
}

/// Runs `run.mode` on the exact variant of `chain` over `reference` from
/// the neutral state, recording every step; `progress()` is called after
/// each step. The reference must be sampled at the controller's step
/// ([`ReferenceSource::load`] at `run.settings.dt()`), else
/// [`studies::ReferenceError::StepMismatch`].
pub fn run(
    chain: &ResolvedChain,
    reference: &Reference,
    run: &RunSettings,
    progress: &mut dyn FnMut(),
) -> Result<Simulation, Error> {
    reference.check_step(run.settings.dt())?;
    let plant = chain.chain(Variant::Exact)?;
    let mut controller = controller(chain, run)?;
    let initial = State::neutral(plant.dof())?;
    let recorder = Recorder::new(&plant, mpc::MotionCueing::dt(&controller), reference.len());
    let mut observer = (recorder, |_: &Step<'_>| progress());
    let last = simulate_with(
        &plant,
        &mut controller,
        reference.samples(),
        &initial,
        &mut observer,
    );
    Ok(observer.0.finish(last))
}

/// The motion of a recorded run at one time between (or on) its ticks.
#[derive(Clone, Debug, PartialEq)]
pub struct ServoSample {
    /// Time, s.
    pub t: f64,
    /// Positions.
    pub q: Vec<f64>,
    /// Velocities.
    pub qd: Vec<f64>,
    /// Accelerations: the command of the tick.
    pub qdd: Vec<f64>,
    /// The plant's outputs `[f_crp, ω]` at this state.
    pub y: [f64; 6],
    /// The reference sample of the tick (held between ticks).
    pub y_ref: [f64; 6],
    /// The status of the tick's command.
    pub status: Status,
}

/// Calls `emit` with the run `sim` on `plant` sampled at `rate` Hz from
/// `t = 0` to the end of its last tick: between ticks the motion is
/// exact, `q + q̇τ + q̈τ²/2` and `q̇ + q̈τ` under the tick's command (the
/// piecewise-constant acceleration the motion system executes), with the
/// outputs evaluated on the plant; on a tick the sample is its record.
/// At `rate = 1/dt` the samples are the records.
pub fn servo_samples(
    sim: &Simulation,
    plant: &dyn Chain,
    rate: f64,
    mut emit: impl FnMut(&ServoSample),
) {
    let dt = sim.dt();
    let records = sim.records();
    // Samples per tick; a whole multiple of the tick rate keeps the ticks'
    // times exact.
    let whole = mpc::samples_per_tick(rate, dt);
    let total = match whole {
        Some(m) => records.len() * m as usize,
        None => (records.len() as f64 * (rate * dt) - 1e-9).ceil() as usize,
    };
    let n = plant.dof();
    let mut s = ServoSample {
        t: 0.0,
        q: vec![0.0; n],
        qd: vec![0.0; n],
        qdd: vec![0.0; n],
        y: [0.0; 6],
        y_ref: [0.0; 6],
        status: Status::Solved,
    };
    for j in 0..total {
        let (k, tau) = if let Some(m) = whole {
            let m = m as usize;
            (j / m, (j % m) as f64 * (dt / m as f64))
        } else {
            let t = j as f64 / rate;
            let k = ((t / dt + 1e-9).floor() as usize).min(records.len() - 1);
            (k, (t - k as f64 * dt).max(0.0))
        };
        let r = &records[k];
        s.t = k as f64 * dt + tau;
        s.qdd.copy_from_slice(&r.qdd);
        s.y_ref = r.y_ref;
        s.status = r.status;
        if tau == 0.0 {
            s.q.copy_from_slice(&r.q);
            s.qd.copy_from_slice(&r.qd);
            s.y = r.y;
        } else {
            for i in 0..n {
                (s.q[i], s.qd[i]) = mpc::integrate(r.q[i], r.qd[i], r.qdd[i], tau);
            }
            plant.eval(&s.q, &s.qd, &s.qdd, &mut s.y);
        }
        emit(&s);
    }
}
