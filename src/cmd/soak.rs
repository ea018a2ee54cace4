//! `cuegen soak`: hours of closed loop, checked.

use std::fmt::Write;

use cuegen::soak::{soak, SoakReport};
use indicatif::{ProgressBar, ProgressStyle};
use kinematics_gen::Preset;
use serde::Serialize;

use crate::cli::SoakArgs;
use crate::cmd::cue::settings;
use crate::error::CliError;

#[derive(Serialize)]
struct SoakJson {
    preset: &'static str,
    mode: &'static str,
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
}

fn us(d: std::time::Duration) -> f64 {
    d.as_secs_f64() * 1e6
}

fn summarize(preset: Preset, mode: &'static str, r: &SoakReport) -> SoakJson {
    let p99: Vec<f64> = r.minutes.iter().map(|m| us(m.p99)).collect();
    SoakJson {
        preset: preset.name(),
        mode,
        dt: r.dt,
        steps: r.steps,
        failures: r.minutes.iter().map(|m| m.failures).sum(),
        fallbacks: r.minutes.iter().map(|m| m.fallbacks).sum(),
        limit_violations: r.minutes.iter().map(|m| m.violations).sum(),
        step_us_p99_first_minute: p99.first().copied().unwrap_or(0.0),
        step_us_p99_last_minute: p99.last().copied().unwrap_or(0.0),
        step_us_max: r.minutes.iter().map(|m| us(m.max)).fold(0.0, f64::max),
        step_us_p99_per_minute: p99,
        peak_rss_kib_10_min: r.peak_rss_kib.get(9).copied(),
        peak_rss_kib_end: r.peak_rss_kib.last().copied(),
    }
}

/// Runs the soak for each preset.
pub fn run(args: &SoakArgs) -> Result<String, CliError> {
    if args.minutes == 0 {
        return Err(CliError::Input("--minutes must be at least 1".into()));
    }
    let mut controller = args.controller.clone();
    controller.dt = controller.dt.or(Some(0.01));
    let builder = settings(&controller)?;
    let presets: Vec<Preset> = args.preset.map_or(Preset::ALL.to_vec(), |p| vec![p]);
    let bar = ProgressBar::new((presets.len() * args.minutes) as u64).with_style(
        ProgressStyle::with_template("{msg} [{bar:30}] {pos}/{len} simulated minutes {eta}")
            .expect("valid template")
            .progress_chars("=> "),
    );
    let mut rows = Vec::new();
    for p in presets {
        bar.set_message(p.name());
        let chain = cuegen::cue::load_chain(Some(p), None).map_err(CliError::Input)?;
        let report = soak(
            chain.as_ref(),
            args.mode,
            &builder,
            args.minutes,
            &mut |_| bar.inc(1),
        )
        .map_err(CliError::Runtime)?;
        rows.push(summarize(p, args.mode.name(), &report));
    }
    bar.finish_and_clear();
    if args.json {
        return serde_json::to_string(&rows)
            .map(|s| s + "\n")
            .map_err(|e| CliError::Runtime(e.to_string()));
    }
    let mut t = String::new();
    let _ = writeln!(
        t,
        "{:<15} {:>9} {:>8} {:>9} {:>10} {:>14} {:>14} {:>10} {:>12} {:>12}",
        "preset",
        "steps",
        "failures",
        "fallbacks",
        "violations",
        "p99 min 1 µs",
        "p99 last µs",
        "max µs",
        "RSS 10' KiB",
        "RSS end KiB"
    );
    for r in &rows {
        let _ = writeln!(
            t,
            "{:<15} {:>9} {:>8} {:>9} {:>10} {:>14.0} {:>14.0} {:>10.0} {:>12} {:>12}",
            r.preset,
            r.steps,
            r.failures,
            r.fallbacks,
            r.limit_violations,
            r.step_us_p99_first_minute,
            r.step_us_p99_last_minute,
            r.step_us_max,
            r.peak_rss_kib_10_min.map_or("-".into(), |v| v.to_string()),
            r.peak_rss_kib_end.map_or("-".into(), |v| v.to_string()),
        );
    }
    Ok(t)
}
