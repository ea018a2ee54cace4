//! Long closed-loop runs: the urban scenario on repeat, checked every step
//! for limits, failures and step-time drift, with the process's memory
//! read along the way.

use std::time::{Duration, Instant};

use mpc::{Chain, MotionCueing, Scenario, State, Status};

use crate::cue::{self, CueMode};

/// Steps per minute of simulated time at step `dt`.
fn steps_per_minute(dt: f64) -> usize {
    (60.0 / dt).round() as usize
}

/// Statistics of one simulated minute.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Minute {
    /// Median step time.
    pub p50: Duration,
    /// 99th-percentile step time.
    pub p99: Duration,
    /// Longest step time.
    pub max: Duration,
    /// Steps that fell back.
    pub fallbacks: usize,
    /// Steps whose QP failed.
    pub failures: usize,
    /// Limit violations (position between samples, velocity, acceleration).
    pub violations: usize,
}

/// A finished soak run.
#[derive(Clone, Debug, PartialEq)]
pub struct SoakReport {
    /// Controller step, s.
    pub dt: f64,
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

fn nearest_rank(sorted: &[Duration], p: f64) -> Duration {
    sorted
        .get(((p * sorted.len() as f64).ceil() as usize).saturating_sub(1))
        .copied()
        .unwrap_or_default()
}

/// Limit violations of one step from `(q, qd)` under command `qdd`.
fn violations(chain: &dyn Chain, state: &State, qdd: &[f64], dt: f64) -> usize {
    let l = chain.limits();
    (0..chain.dof())
        .map(|i| {
            let (q, qd) = (state.q()[i], state.qd()[i]);
            let (lo, hi) = mpc::position_range(q, qd, qdd[i], dt);
            let (_, qd1) = mpc::integrate(q, qd, qdd[i], dt);
            usize::from(lo < l.q_min[i] || hi > l.q_max[i])
                + usize::from(qd1 < l.qd_min[i] || qd1 > l.qd_max[i])
                + usize::from(!(qdd[i] >= l.qdd_min[i] && qdd[i] <= l.qdd_max[i]))
        })
        .sum()
}

/// Runs `minutes` of simulated time of the urban scenario on repeat with
/// `mode` on `chain`; `progress(minute)` is called after each minute.
/// Memory stays bounded: nothing is kept per step beyond one minute's step
/// times.
pub fn soak(
    chain: &dyn Chain,
    mode: CueMode,
    settings: &mpc::SettingsBuilder,
    minutes: usize,
    progress: &mut dyn FnMut(usize),
) -> Result<SoakReport, String> {
    let s = settings.clone().build().map_err(|e| e.to_string())?;
    let dt = s.dt();
    let drive = Scenario::Urban.reference(dt).map_err(|e| e.to_string())?;
    let cycle = drive.samples();
    // One cycle followed by the start of the next, so every window of N
    // rows is contiguous across the repeat.
    let horizon = s.horizon();
    let extended: Vec<[f64; 6]> = cycle
        .iter()
        .chain(cycle.iter().cycle().take(horizon))
        .copied()
        .collect();
    let mut controller: Box<dyn MotionCueing + '_> =
        cue::controller(chain, mode, settings).map_err(|e| e.to_string())?;
    let n = chain.dof();
    let mut state = State::neutral(n).map_err(|e| e.to_string())?;
    let per_minute = steps_per_minute(dt);
    let mut times = Vec::with_capacity(per_minute);
    let mut report = SoakReport {
        dt,
        steps: 0,
        minutes: Vec::with_capacity(minutes),
        peak_rss_kib: Vec::with_capacity(minutes),
    };
    let (mut q, mut qd) = (vec![0.0; n], vec![0.0; n]);
    for minute in 0..minutes {
        times.clear();
        let mut m = Minute {
            p50: Duration::ZERO,
            p99: Duration::ZERO,
            max: Duration::ZERO,
            fallbacks: 0,
            failures: 0,
            violations: 0,
        };
        for _ in 0..per_minute {
            let k = report.steps % cycle.len();
            let window = &extended[k..k + horizon];
            let start = Instant::now();
            let command = controller.step(&state, window);
            times.push(start.elapsed());
            let status = command.status();
            m.fallbacks += usize::from(status.is_fallback());
            m.failures += usize::from(matches!(
                status,
                Status::Fallback {
                    reason: mpc::FallbackReason::SolverFailed(_),
                    ..
                }
            ));
            m.violations += violations(chain, &state, command.qdd(), dt);
            for i in 0..n {
                (q[i], qd[i]) = mpc::integrate(state.q()[i], state.qd()[i], command.qdd()[i], dt);
            }
            state = State::new(&q, &qd).map_err(|e| e.to_string())?;
            report.steps += 1;
        }
        times.sort_unstable();
        m.p50 = nearest_rank(&times, 0.5);
        m.p99 = nearest_rank(&times, 0.99);
        m.max = times.last().copied().unwrap_or_default();
        report.minutes.push(m);
        report.peak_rss_kib.push(peak_rss_kib());
        progress(minute);
    }
    Ok(report)
}
