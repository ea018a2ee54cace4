//! `cuegen soak`: hours of closed loop, checked.

use std::fmt::Write;
use std::time::Duration;

use cuegen::chain_source::ResolvedChain;
use cuegen::soak::{soak, SoakReport};
use kinematics_gen::Preset;
use serde::Serialize;

use crate::cli::SoakArgs;
use crate::cli_error::CliError;
use crate::output::{self, micros, progress_bar};

/// One row of the `--json` output (a contract: fields are only ever added).
#[derive(Serialize)]
struct SoakJson {
    preset: &'static str,
    mode: &'static str,
    /// The QP solver (`riccati` or `clarabel`).
    solver: &'static str,
    dt: f64,
    steps: usize,
    failures: usize,
    fallbacks: usize,
    limit_violations: usize,
    step_us_p99_first_minute: f64,
    step_us_p99_last_minute: f64,
    step_us_p99_per_minute: Vec<f64>,
    step_us_max: f64,
    peak_rss_kib_10_min: Option<u64>,
    peak_rss_kib_end: Option<u64>,
    /// The step deadline, ms (`null`: none).
    deadline_ms: Option<f64>,
    deadline_misses: usize,
    deadline_misses_per_minute: Vec<usize>,
    pipelined: bool,
    realtime: bool,
    /// p99 of the pipelined worker's time per tick, per minute (empty
    /// unless pipelined).
    worker_us_p99_per_minute: Vec<f64>,
}

fn summarize(
    preset: Preset,
    args: &SoakArgs,
    deadline: Option<Duration>,
    r: &SoakReport,
) -> SoakJson {
    let p99: Vec<f64> = r.minutes.iter().map(|m| micros(m.p99)).collect();
    let misses: Vec<usize> = r.minutes.iter().map(|m| m.deadline_misses).collect();
    SoakJson {
        preset: preset.name(),
        mode: args.mode.name(),
        solver: r.solver.into(),
        dt: r.dt,
        steps: r.steps,
        failures: r.minutes.iter().map(|m| m.failures).sum(),
        fallbacks: r.minutes.iter().map(|m| m.fallbacks).sum(),
        limit_violations: r.minutes.iter().map(|m| m.violations).sum(),
        step_us_p99_first_minute: p99.first().copied().unwrap_or(0.0),
        step_us_p99_last_minute: p99.last().copied().unwrap_or(0.0),
        step_us_max: r.minutes.iter().map(|m| micros(m.max)).fold(0.0, f64::max),
        step_us_p99_per_minute: p99,
        peak_rss_kib_10_min: r.peak_rss_kib.get(9).copied(),
        peak_rss_kib_end: r.peak_rss_kib.last().copied(),
        deadline_ms: deadline.map(|d| d.as_secs_f64() * 1e3),
        deadline_misses: misses.iter().sum(),
        deadline_misses_per_minute: misses,
        pipelined: args.controller.pipelined,
        realtime: args.realtime,
        worker_us_p99_per_minute: r
            .minutes
            .iter()
            .filter_map(|m| m.worker_p99.map(micros))
            .collect(),
    }
}

/// Runs the soak for each preset.
pub fn run(args: &SoakArgs) -> Result<String, CliError> {
    if args.minutes == 0 {
        return Err(CliError::FlagRange {
            flag: "minutes",
            expected: "at least 1",
            value: 0.0,
        });
    }
    // 100 Hz unless given, and a live loop's deadline (80 % of the step
    // unless given).
    let mut controller = args.controller.clone();
    controller.dt = controller.dt.or(Some(0.01));
    let presets = args.preset.map_or(Preset::ALL.to_vec(), |p| vec![p]);
    let bar = progress_bar(presets.len() * args.minutes, "simulated minutes");
    let mut rows = Vec::new();
    for p in presets {
        bar.set_message(format!("{p} (simulated minutes)"));
        let chain = ResolvedChain::preset(p);
        let run = cuegen::serve::live_run(&controller.run(args.mode, chain.settings())?)?;
        let deadline = run.settings.deadline();
        let report = soak(&chain, &run, args.minutes, args.realtime, &mut |_| {
            bar.inc(1)
        })?;
        rows.push(summarize(p, args, deadline, &report));
    }
    bar.finish_and_clear();
    if args.json {
        return output::json(&rows);
    }
    let mut t = String::new();
    let _ = writeln!(
        t,
        "{:<15} {:>9} {:>8} {:>9} {:>10} {:>7} {:>14} {:>14} {:>10} {:>12} {:>12}",
        "preset",
        "steps",
        "failures",
        "fallbacks",
        "violations",
        "misses",
        "p99 min 1 µs",
        "p99 last µs",
        "max µs",
        "RSS 10' KiB",
        "RSS end KiB"
    );
    for r in &rows {
        let _ = writeln!(
            t,
            "{:<15} {:>9} {:>8} {:>9} {:>10} {:>7} {:>14.0} {:>14.0} {:>10.0} {:>12} {:>12}",
            r.preset,
            r.steps,
            r.failures,
            r.fallbacks,
            r.limit_violations,
            r.deadline_misses,
            r.step_us_p99_first_minute,
            r.step_us_p99_last_minute,
            r.step_us_max,
            r.peak_rss_kib_10_min.map_or("-".into(), |v| v.to_string()),
            r.peak_rss_kib_end.map_or("-".into(), |v| v.to_string()),
        );
    }
    for r in &rows {
        let minutes: Vec<String> = r
            .step_us_p99_per_minute
            .iter()
            .zip(&r.deadline_misses_per_minute)
            .map(|(p99, misses)| format!("{p99:.0}/{misses}"))
            .collect();
        let _ = writeln!(
            t,
            "{}: p99 µs / deadline misses per minute (deadline {}): {}",
            r.preset,
            r.deadline_ms.map_or("none".into(), |d| format!("{d} ms")),
            minutes.join(" ")
        );
        if !r.worker_us_p99_per_minute.is_empty() {
            let w: Vec<String> = r
                .worker_us_p99_per_minute
                .iter()
                .map(|v| format!("{v:.0}"))
                .collect();
            let _ = writeln!(t, "{}: worker p99 µs per minute: {}", r.preset, w.join(" "));
        }
    }
    Ok(t)
}
