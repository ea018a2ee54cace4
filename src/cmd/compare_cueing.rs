//! `cuegen compare cueing`: every mode on every scenario.

use std::collections::BTreeMap;
use std::fmt::Write;

use cuegen::compare_cueing::{compare_cueing, CueingRun};
use cuegen::controller::CueMode;
use kinematics_gen::Preset;
use mpc::SettingsBuilder;
use plot::{Figure, LineStyle, Series};
use serde::Serialize;
use studies::Scenario;

use crate::cli::CompareCueingArgs;
use crate::cli_error::CliError;
use crate::output::{
    self, micros, progress_bar, rms3, Csv, QualityJson, CHANNELS, RATE_AXES, UNITS,
};

#[derive(Serialize)]
struct FalseCueJson {
    count: usize,
    duration_s: f64,
}

#[derive(Serialize)]
struct RunJson {
    preset: &'static str,
    scenario: &'static str,
    mode: &'static str,
    rmse: BTreeMap<&'static str, f64>,
    correlation: BTreeMap<&'static str, Option<f64>>,
    false_cues: BTreeMap<&'static str, FalseCueJson>,
    max_workspace_use: BTreeMap<String, f64>,
    limit_violations: usize,
    fallbacks: usize,
    solver_failures: usize,
    step_us_p50: f64,
    step_us_p99: f64,
    #[serde(flatten)]
    quality: QualityJson,
    pipelined: bool,
}

/// The `--json` output (a contract: fields are only ever added).
#[derive(Serialize)]
struct CompareJson {
    runs: Vec<RunJson>,
}

/// RMS over the three specific-force channels.
fn f_rmse(r: &CueingRun) -> f64 {
    rms3(&r.metrics.rmse[..3])
}

/// RMS over the three rate channels.
fn omega_rmse(r: &CueingRun) -> f64 {
    rms3(&r.metrics.rmse[3..])
}

/// Six panels of `reference` and each run's signal in `signals` (in the
/// order of `runs`), saved as `out/file`.
fn figure(
    out: &std::path::Path,
    file: &str,
    title: String,
    runs: &[&CueingRun],
    reference: &[[f64; 6]],
    signals: &[Vec<[f64; 6]>],
) -> Result<(), CliError> {
    let t: Vec<f64> = (0..reference.len())
        .map(|k| k as f64 * runs[0].dt)
        .collect();
    let mut fig = Figure::new(title);
    fig.size(1400, 1000).grid(3, 2);
    for row in 0..3 {
        for col in 0..2 {
            let c = col * 3 + row;
            let panel = fig.panel();
            panel
                .title(CHANNELS[c])
                .x_label("t", "s")
                .y_label(CHANNELS[c], UNITS[c]);
            let reference = reference.iter().map(|y| y[c]).collect();
            panel.series(
                Series::new("reference", t.clone(), reference)
                    .color(7)
                    .style(LineStyle::Dashed),
            );
            for (k, (r, y)) in runs.iter().zip(signals).enumerate() {
                let y = y.iter().map(|y| y[c]).collect();
                panel.series(Series::new(r.mode.name(), t.clone(), y).color(k));
            }
        }
    }
    Ok(fig.save(out, file)?)
}

/// The cue and perceived-cue figures of one preset and scenario.
fn figures(
    out: &std::path::Path,
    runs: &[&CueingRun],
    perception: &mpc::Perception,
) -> Result<(), CliError> {
    let first = runs[0];
    let (p, s) = (first.preset, first.scenario);
    let achieved: Vec<Vec<[f64; 6]>> = runs.iter().map(|r| r.y.clone()).collect();
    let which = if runs.len() == CueMode::ALL.len() {
        "every mode".to_owned()
    } else {
        let names: Vec<&str> = runs.iter().map(|r| r.mode.name()).collect();
        names.join(", ")
    };
    let title = format!("{s} on {p}: {which}");
    figure(
        out,
        &format!("cueing_{p}_{s}"),
        title,
        runs,
        &first.y_ref,
        &achieved,
    )?;
    let perceived: Vec<Vec<[f64; 6]>> = runs
        .iter()
        .map(|r| perception.perceive(&r.y, r.dt))
        .collect();
    figure(
        out,
        &format!("perceived_{p}_{s}"),
        format!("{s} on {p}: perceived cues, {which}"),
        runs,
        &perception.perceive(&first.y_ref, first.dt),
        &perceived,
    )
}

/// The CSV file: one row per run.
fn write_csv(path: &std::path::Path, runs: &[CueingRun]) -> Result<(), CliError> {
    let mut header: Vec<String> = ["preset", "scenario", "mode"].map(String::from).to_vec();
    for c in CHANNELS {
        header.extend([
            format!("rmse_{c}"),
            format!("corr_{c}"),
            format!("false_cues_{c}"),
            format!("false_cue_s_{c}"),
        ]);
    }
    header.extend(
        [
            "limit_violations",
            "fallbacks",
            "solver_failures",
            "step_us_p50",
            "step_us_p99",
            "f_hf",
            "omega_hf",
            "f_hf_reference",
            "omega_hf_reference",
            "deadline_misses",
        ]
        .map(String::from),
    );
    header.extend(RATE_AXES.map(|a| format!("false_rotation_s_{a}")));
    for c in CHANNELS {
        header.extend(
            ["rmse", "false_cue_s", "missing_cue_s", "scaled_cue_s"]
                .map(|m| format!("perceived_{m}_{c}")),
        );
    }
    let mut csv = Csv::create(path, &header)?;
    for r in runs {
        let m = &r.metrics;
        let h = &m.smoothness;
        let mut row: Vec<String> = [r.preset.name(), r.scenario.name(), r.mode.name()]
            .map(String::from)
            .to_vec();
        for c in 0..6 {
            let fc = r.false_cues[c];
            row.extend([
                m.rmse[c].to_string(),
                m.correlation[c].to_string(),
                fc.count.to_string(),
                fc.duration.to_string(),
            ]);
        }
        row.extend([m.limit_violations, m.fallbacks, m.solver_failures].map(|n| n.to_string()));
        row.extend(
            [
                micros(m.step_time_p50),
                micros(m.step_time_p99),
                h.f_hf,
                h.omega_hf,
                h.f_hf_reference,
                h.omega_hf_reference,
            ]
            .map(|v| v.to_string()),
        );
        row.push(m.deadline_misses.to_string());
        row.extend(m.false_rotation_s.map(|v| v.to_string()));
        let p = &m.perceived;
        for c in 0..6 {
            row.extend(
                [
                    p.rmse[c],
                    p.false_cue_s[c],
                    p.missing_cue_s[c],
                    p.scaled_cue_s[c],
                ]
                .map(|v| v.to_string()),
            );
        }
        csv.row(row)?;
    }
    csv.finish()
}

/// Runs the comparison.
pub fn run(args: &CompareCueingArgs) -> Result<String, CliError> {
    let presets: Vec<Preset> = args.preset.map_or(Preset::ALL.to_vec(), |p| vec![p]);
    let scenarios: Vec<Scenario> = args.scenario.map_or(Scenario::ALL.to_vec(), |s| vec![s]);
    let base = args.metrics.apply(&SettingsBuilder::default())?;
    let run = args.controller.run(CueMode::Rti, &base)?;
    let measure = cuegen::cue::metrics_settings(&run.settings)?;
    // The modes asked for, in the order of `CueMode::ALL` (MPC first).
    let modes: Vec<CueMode> = CueMode::ALL
        .iter()
        .copied()
        .filter(|m| args.modes.is_empty() || args.modes.contains(m))
        .collect();
    let total = presets.len() * scenarios.len() * modes.len();
    let bar = progress_bar(total, "closed-loop runs");
    let runs = compare_cueing(&presets, &scenarios, &modes, &run, &measure, || bar.inc(1))?;
    bar.finish_and_clear();
    write_csv(&args.out.join("cueing.csv"), &runs)?;
    for &p in &presets {
        for &s in &scenarios {
            let group: Vec<&CueingRun> = runs
                .iter()
                .filter(|r| r.preset == p && r.scenario == s)
                .collect();
            figures(&args.out, &group, measure.perception())?;
        }
    }
    if args.json {
        return output::json(&CompareJson {
            runs: runs
                .iter()
                .map(|r| RunJson {
                    preset: r.preset.name(),
                    scenario: r.scenario.name(),
                    mode: r.mode.name(),
                    rmse: CHANNELS.iter().copied().zip(r.metrics.rmse).collect(),
                    correlation: CHANNELS
                        .iter()
                        .copied()
                        .zip(r.metrics.correlation.map(|c| c.is_finite().then_some(c)))
                        .collect(),
                    false_cues: CHANNELS
                        .iter()
                        .copied()
                        .zip(r.false_cues.map(|f| FalseCueJson {
                            count: f.count,
                            duration_s: f.duration,
                        }))
                        .collect(),
                    max_workspace_use: r
                        .dof_names
                        .iter()
                        .cloned()
                        .zip(r.metrics.workspace_use.iter().copied())
                        .collect(),
                    limit_violations: r.metrics.limit_violations,
                    fallbacks: r.metrics.fallbacks,
                    solver_failures: r.metrics.solver_failures,
                    step_us_p50: micros(r.metrics.step_time_p50),
                    step_us_p99: micros(r.metrics.step_time_p99),
                    quality: QualityJson::new(&r.metrics, &r.dof_names),
                    pipelined: run.pipelined,
                })
                .collect(),
        });
    }
    let mut t = String::new();
    let _ = writeln!(
        t,
        "{:<15} {:<12} {:<8} {:>8} {:>8} {:>6} {:>6} {:>9} {:>9} {:>8} {:>8} {:>9} {:>6} {:>6} {:>9} {:>9}",
        "preset",
        "scenario",
        "mode",
        "f rmse",
        "ω rmse",
        "r f_x",
        "r f_y",
        "false f",
        "false ω",
        "f hf",
        "ω hf",
        "false rot",
        "viol",
        "miss",
        "p50 µs",
        "p99 µs"
    );
    for r in &runs {
        let fc_f: f64 = r.false_cues[..3].iter().map(|f| f.duration).sum();
        let fc_w: f64 = r.false_cues[3..].iter().map(|f| f.duration).sum();
        let m = &r.metrics;
        let _ = writeln!(
            t,
            "{:<15} {:<12} {:<8} {:>8.4} {:>8.4} {:>6.3} {:>6.3} {:>8.1}s {:>8.1}s {:>8.4} {:>8.5} {:>8.1}s {:>6} {:>6} {:>9.0} {:>9.0}",
            r.preset.name(),
            r.scenario.name(),
            r.mode.name(),
            f_rmse(r),
            omega_rmse(r),
            m.correlation[0],
            m.correlation[1],
            fc_f,
            fc_w,
            m.smoothness.f_hf,
            m.smoothness.omega_hf,
            m.false_rotation_s.iter().sum::<f64>(),
            m.limit_violations,
            m.deadline_misses,
            micros(m.step_time_p50),
            micros(m.step_time_p99)
        );
    }
    let _ = writeln!(
        t,
        "\nf rmse, ω rmse: RMS over the three axes; false f/ω: total false-cue time over the axes;\n\
         f hf, ω hf: content above 3 Hz (m/s², rad/s); false rot: time with |ω − ω_ref| above\n\
         {} °/s, summed over the axes; miss: deadline misses.",
        measure.false_rotation_threshold().to_degrees()
    );
    let mean = |p: Preset, m: CueMode, f: fn(&CueingRun) -> f64| {
        let v: Vec<f64> = runs
            .iter()
            .filter(|r| r.preset == p && r.mode == m)
            .map(f)
            .collect();
        v.iter().sum::<f64>() / v.len().max(1) as f64
    };
    for p in &presets {
        let rti = mean(*p, CueMode::Rti, f_rmse);
        let means: Vec<String> = modes
            .iter()
            .map(|&m| {
                let v = mean(*p, m, f_rmse);
                match m {
                    CueMode::Lti | CueMode::Mrp if modes.contains(&CueMode::Rti) => {
                        format!("{m} {v:.4} ({:+.0}% vs rti)", 100.0 * (v / rti - 1.0))
                    }
                    _ => format!("{m} {v:.4}"),
                }
            })
            .collect();
        let _ = writeln!(t, "{p}: mean f rmse {}", means.join(", "));
    }
    let _ = writeln!(
        t,
        "\nwrote cueing.csv, cueing_<preset>_<scenario> and perceived_<preset>_<scenario> (.svg, .png) to {}",
        args.out.display()
    );
    Ok(t)
}
