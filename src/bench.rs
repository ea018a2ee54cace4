//! Timings: ns per call of the generated chains and the tape interpreter
//! (median and p99 over batches of calls), and the MPC in closed loop on
//! the urban scenario with where its step time goes and the cueing it
//! reaches.

use std::time::{Duration, Instant};

use kinematics_gen::{Preset, Range, Variant};
use mpc::{Blocking, Chain, Settings, State};
use studies::{simulate_with, Metrics, Observer, Pacer, Recorder, Scenario, Step};

use crate::chain_source::{Backend, LoadedChain, ResolvedChain};
use crate::controller::{Controller, CueMode};
use crate::error::Error;
use rand_xoshiro::rand_core::{RngCore, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

/// Calls per timed batch: long enough that the clock's own cost (~20 ns)
/// is negligible, short enough to see outliers.
pub const BATCH: usize = 256;
/// Distinct input states, cycled so no call sees its predecessor's input.
pub const STATES: usize = 64;

/// Median and 99th percentile (nearest rank, [`studies::percentile`]) of
/// `samples` (sorted in place; at least one).
pub fn median_p99(samples: &mut [f64]) -> (f64, f64) {
    samples.sort_by(f64::total_cmp);
    let at = |p: f64| studies::percentile(samples, p).expect("at least one sample");
    (at(0.5), at(0.99))
}

/// Seeded states within the chain's limits: (q, qd, qdd) per state.
fn states(chain: &kinematics_gen::ChainDef) -> Vec<[Vec<f64>; 3]> {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(0x5eed);
    // Uniform in [0, 1) from 53 random bits.
    let mut unit = || (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
    let mut pick = |r: Range| r.min + (r.max - r.min) * unit();
    (0..STATES)
        .map(|_| {
            let d = chain.dofs();
            let q = d.iter().map(|d| pick(d.limits.position)).collect();
            let qd = d.iter().map(|d| pick(d.limits.velocity)).collect();
            let qdd = d.iter().map(|d| pick(d.limits.acceleration)).collect();
            [q, qd, qdd]
        })
        .collect()
}

/// Times `f(state index)` in batches for about `seconds`; ns per call.
fn time_calls(seconds: f64, mut f: impl FnMut(usize) -> f64) -> (f64, f64) {
    let mut sink = 0.0;
    for i in 0..BATCH * 8 {
        sink += f(i % STATES);
    }
    let mut samples = Vec::new();
    let start = Instant::now();
    let mut k = 0;
    while start.elapsed().as_secs_f64() < seconds || samples.len() < 20 {
        let t = Instant::now();
        for _ in 0..BATCH {
            sink += f(k % STATES);
            k += 1;
        }
        samples.push(t.elapsed().as_nanos() as f64 / BATCH as f64);
    }
    std::hint::black_box(sink);
    median_p99(&mut samples)
}

/// ns per call of one chain in one variant on one backend.
#[derive(Clone, Debug, PartialEq)]
pub struct EvalTiming {
    /// Chain name.
    pub chain: String,
    /// The variant.
    pub variant: Variant,
    /// The backend.
    pub backend: Backend,
    /// `y` only: median, p99.
    pub y_ns: (f64, f64),
    /// `y` and the Jacobian: median, p99.
    pub y_jac_ns: (f64, f64),
}

/// Times `chain` (of `def`, in `variant`) for about `seconds` per function.
pub fn time_chain(
    chain: &LoadedChain,
    def: &kinematics_gen::ChainDef,
    variant: Variant,
    seconds: f64,
) -> EvalTiming {
    let xs = states(def);
    let nnz = chain.jacobian_rows().len();
    let mut y = [0.0; 6];
    let mut jac = vec![0.0; nnz];
    let y_ns = time_calls(seconds, |i| {
        let [q, qd, qdd] = &xs[i];
        chain.eval(q, qd, qdd, &mut y);
        y[i % 6]
    });
    let y_jac_ns = time_calls(seconds, |i| {
        let [q, qd, qdd] = &xs[i];
        chain.eval_with_jacobian(q, qd, qdd, &mut y, &mut jac);
        jac[i % nnz] + y[0]
    });
    EvalTiming {
        chain: def.name().to_owned(),
        variant,
        backend: chain.backend(),
        y_ns,
        y_jac_ns,
    }
}

/// How one MPC timing runs.
#[derive(Clone, Debug, PartialEq)]
pub struct MpcCase {
    /// The chain.
    pub preset: Preset,
    /// Controller step, s.
    pub dt: f64,
    /// Horizon in steps.
    pub horizon: usize,
    /// The QP grid.
    pub blocking: Blocking,
    /// The MPC one tick ahead in a worker thread.
    pub pipelined: bool,
    /// The loop paced at `dt` in wall-clock time.
    pub realtime: bool,
    /// Leg rows in the QP ([`mpc::SettingsBuilder::leg_rows`]; no effect
    /// on a chain without a hexapod geometry).
    pub leg_rows: bool,
    /// The QP solver.
    pub solver: mpc::Solver,
}

/// One MPC timing: µs per step, of its phases on the loop's thread (none
/// when pipelined) and of the pipelined worker, and the run's metrics.
#[derive(Clone, Debug)]
pub struct MpcTiming {
    /// QP stages of the grid.
    pub stages: usize,
    /// Steps timed.
    pub steps: usize,
    /// µs per step: linearise, QP update, Clarabel solve (empty when
    /// pipelined: they happen in the worker).
    pub phases: [Vec<f64>; 3],
    /// µs of the worker per tick (empty unless pipelined).
    pub worker: Vec<f64>,
    /// Tracking, smoothness and step times of the run.
    pub metrics: Metrics,
}

/// Records where the time of each step went.
#[derive(Default)]
struct PhaseTimes {
    phases: [Vec<f64>; 3],
    worker: Vec<f64>,
}

impl Observer<Controller> for PhaseTimes {
    fn observe(&mut self, _: &Step<'_>, controller: &Controller) {
        let us = |d: Duration| d.as_secs_f64() * 1e6;
        if let Some(t) = controller.phase_times() {
            for (v, d) in self
                .phases
                .iter_mut()
                .zip([t.linearise, t.qp_update, t.solve])
            {
                v.push(us(d));
            }
        }
        if let Some(t) = controller.worker_time() {
            self.worker.push(us(t));
        }
    }
}

/// Times the RTI MPC of `case` in closed loop on the urban scenario.
pub fn time_mpc(case: &MpcCase) -> Result<MpcTiming, Error> {
    let settings = Settings::builder()
        .dt(case.dt)
        .horizon(case.horizon)
        .blocking(case.blocking.clone())
        .leg_rows(case.leg_rows)
        .solver(case.solver)
        .build()?;
    let stages = settings.blocks().len();
    let reference = Scenario::Urban.reference(case.dt)?;
    let chain = ResolvedChain::preset(case.preset);
    let plant = chain.chain(Variant::Exact)?;
    let mut controller = Controller::new(&chain, CueMode::Rti, &settings, case.pipelined)?;
    let steps = reference.len();
    let mut observer = (
        (Recorder::new(&plant, case.dt, steps), PhaseTimes::default()),
        case.realtime.then(Pacer::new),
    );
    let initial = State::neutral(plant.dof())?;
    let last = simulate_with(
        &plant,
        &mut controller,
        reference.samples(),
        &initial,
        &mut observer,
    );
    let ((recorder, times), _) = observer;
    Ok(MpcTiming {
        stages,
        steps,
        phases: times.phases,
        worker: times.worker,
        metrics: recorder.finish(last).metrics(),
    })
}
