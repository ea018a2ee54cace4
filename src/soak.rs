//! Long closed-loop runs: the urban scenario on repeat, every step
//! counted for limits, failures, fallbacks and deadline misses, with the
//! step times per simulated minute and the process's memory read along
//! the way. The loop is [`studies::simulate_with`]; the [`SoakObserver`]
//! keeps one minute of step times at a time, so memory stays bounded.

use std::time::Duration;

use kinematics_gen::Variant;
use mpc::{Chain, State};
use studies::{simulate_with, Observer, Pacer, Repeated, Scenario, Step, Tally};

use crate::chain_source::ResolvedChain;
use crate::controller::Controller;
use crate::cue::RunSettings;
use crate::error::Error;

/// Steps per minute of simulated time at step `dt`.
fn steps_per_minute(dt: f64) -> usize {
    (60.0 / dt).round() as usize
}

/// Statistics of one simulated minute.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Minute {
    /// Median step time (nearest rank, [`studies::percentile`]).
    pub p50: Duration,
    /// 99th-percentile step time (nearest rank).
    pub p99: Duration,
    /// Longest step time.
    pub max: Duration,
    /// Steps that fell back.
    pub fallbacks: usize,
    /// Steps whose QP failed.
    pub failures: usize,
    /// Limit violations (position between samples, velocity, acceleration).
    pub violations: usize,
    /// Steps that missed the deadline (by wall time or by their fallback).
    pub deadline_misses: usize,
    /// 99th percentile of the pipelined worker's time per tick, if the MPC
    /// was pipelined.
    pub worker_p99: Option<Duration>,
}

/// A finished soak run.
#[derive(Clone, Debug, PartialEq)]
pub struct SoakReport {
    /// Controller step, s.
    pub dt: f64,
    /// The QP solver of the settings.
    pub solver: mpc::Solver,
    /// Steps simulated.
    pub steps: usize,
    /// Per simulated minute.
    pub minutes: Vec<Minute>,
    /// Peak resident memory (VmHWM), KiB, after each minute.
    pub peak_rss_kib: Vec<u64>,
}

/// Peak resident set size of this process (Linux `VmHWM`), KiB; 0 where
/// unavailable.
pub fn peak_rss_kib() -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmHWM:"))
                .and_then(|l| l.split_whitespace().nth(1))
                .and_then(|v| v.parse().ok())
        })
        .unwrap_or(0)
}

/// The observer of a soak: a [`Tally`] closed and reset every simulated
/// minute, the worker times of a pipelined MPC, and the memory read after
/// each minute.
struct SoakObserver<'p> {
    per_minute: usize,
    tally: Tally,
    worker: Vec<Duration>,
    report: SoakReport,
    progress: &'p mut dyn FnMut(usize),
}

impl Observer<Controller> for SoakObserver<'_> {
    fn observe(&mut self, step: &Step<'_>, controller: &Controller) {
        self.tally.observe(step, controller);
        if let Some(t) = controller.worker_time() {
            self.worker.push(t);
        }
        if self.tally.steps() < self.per_minute {
            return;
        }
        let worker_p99 = (!self.worker.is_empty()).then(|| {
            self.worker.sort_unstable();
            studies::percentile(&self.worker, 0.99).unwrap_or_default()
        });
        let t = &mut self.tally;
        self.report.minutes.push(Minute {
            p50: t.step_time(0.5),
            p99: t.step_time(0.99),
            max: t.step_time(1.0),
            fallbacks: t.fallbacks(),
            failures: t.solver_failures(),
            violations: t.limit_violations(),
            deadline_misses: t.deadline_misses(),
            worker_p99,
        });
        self.report.steps += t.steps();
        t.reset();
        self.worker.clear();
        self.report.peak_rss_kib.push(peak_rss_kib());
        (self.progress)(self.report.minutes.len() - 1);
    }
}

/// Runs `minutes` of simulated time of the urban scenario on repeat with
/// `run` on the exact variant of `chain`, paced at `dt` in wall-clock
/// time if `realtime`; `progress(minute)` is called after each minute.
/// A step counts as a deadline miss past the MPC's deadline (or `dt`).
/// `washout-oracle` uses the oracle tuning on the urban scenario.
pub fn soak(
    chain: &ResolvedChain,
    run: &RunSettings,
    minutes: usize,
    realtime: bool,
    progress: &mut dyn FnMut(usize),
) -> Result<SoakReport, Error> {
    let s = &run.settings;
    let dt = s.dt();
    let cycle = Scenario::Urban.reference(dt)?;
    let per_minute = steps_per_minute(dt);
    let drive = Repeated::new(cycle.samples(), s.horizon(), minutes * per_minute);
    let plant = chain.chain(Variant::Exact)?;
    let chain = chain.clone().with_oracle(Scenario::Urban);
    let mut controller = Controller::new(&chain, run.mode, &run.settings, run.pipelined)?;
    let mut observer = (
        SoakObserver {
            per_minute,
            tally: Tally::new(&plant, dt, s.deadline(), per_minute),
            worker: Vec::with_capacity(if run.pipelined { per_minute } else { 0 }),
            report: SoakReport {
                dt,
                solver: s.solver(),
                steps: 0,
                minutes: Vec::with_capacity(minutes),
                peak_rss_kib: Vec::with_capacity(minutes),
            },
            progress,
        },
        realtime.then(Pacer::new),
    );
    let initial = State::neutral(plant.dof())?;
    simulate_with(&plant, &mut controller, &drive, &initial, &mut observer);
    Ok(observer.0.report)
}
