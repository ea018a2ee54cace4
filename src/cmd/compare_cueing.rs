//! `cuegen compare cueing`: every mode on every scenario.

use std::collections::BTreeMap;
use std::fmt::Write;

use cuegen::cue::CueMode;
use cuegen::cueing_comparison::{compare_cueing, CueingRun};
use indicatif::{ProgressBar, ProgressStyle};
use kinematics_gen::Preset;
use mpc::Scenario;
use plot::{Figure, LineStyle, Series};
use serde::Serialize;

use crate::cli::CompareCueingArgs;
use crate::cmd::cue::{settings, CHANNELS};
use crate::error::{write_file, CliError};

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
}

/// The `--json` output (a contract: fields are only ever added).
#[derive(Serialize)]
struct CompareJson {
    runs: Vec<RunJson>,
}

fn us(d: std::time::Duration) -> f64 {
    d.as_secs_f64() * 1e6
}

/// RMS over the three specific-force channels.
fn f_rmse(r: &CueingRun) -> f64 {
    let m = &r.metrics.rmse;
    ((m[0] * m[0] + m[1] * m[1] + m[2] * m[2]) / 3.0).sqrt()
}

/// RMS over the three rate channels.
fn omega_rmse(r: &CueingRun) -> f64 {
    let m = &r.metrics.rmse;
    ((m[3] * m[3] + m[4] * m[4] + m[5] * m[5]) / 3.0).sqrt()
}

fn figure(out: &std::path::Path, runs: &[&CueingRun]) -> Result<(), CliError> {
    let first = runs[0];
    let t: Vec<f64> = (0..first.y.len()).map(|k| k as f64 * first.dt).collect();
    let mut fig = Figure::new(format!(
        "{} on {}: every mode",
        first.scenario, first.preset
    ));
    fig.size(1400, 1000).grid(3, 2);
    let units = ["m/s²", "m/s²", "m/s²", "rad/s", "rad/s", "rad/s"];
    for row in 0..3 {
        for col in 0..2 {
            let c = col * 3 + row;
            let panel = fig.panel();
            panel
                .title(CHANNELS[c])
                .x_label("t", "s")
                .y_label(CHANNELS[c], units[c]);
            let reference = first.y_ref.iter().map(|y| y[c]).collect();
            panel.series(
                Series::new("reference", t.clone(), reference)
                    .color(7)
                    .style(LineStyle::Dashed),
            );
            for (k, r) in runs.iter().enumerate() {
                let y = r.y.iter().map(|y| y[c]).collect();
                panel.series(Series::new(r.mode.name(), t.clone(), y).color(k));
            }
        }
    }
    fig.save(out, &format!("cueing_{}_{}", first.preset, first.scenario))
        .map_err(|e| CliError::Runtime(e.to_string()))
}

/// Runs the comparison.
pub fn run(args: &CompareCueingArgs) -> Result<String, CliError> {
    let presets: Vec<Preset> = args.preset.map_or(Preset::ALL.to_vec(), |p| vec![p]);
    let scenarios: Vec<Scenario> = args.scenario.map_or(Scenario::ALL.to_vec(), |s| vec![s]);
    let builder = settings(&args.controller)?;
    let total = presets.len() * scenarios.len() * CueMode::ALL.len();
    let bar = ProgressBar::new(total as u64).with_style(
        ProgressStyle::with_template("closed-loop runs [{bar:30}] {pos}/{len} {eta}")
            .expect("valid template")
            .progress_chars("=> "),
    );
    let runs = compare_cueing(&presets, &scenarios, &CueMode::ALL, &builder, || bar.inc(1))
        .map_err(CliError::Runtime)?;
    bar.finish_and_clear();

    let mut csv = String::from("preset,scenario,mode");
    for c in CHANNELS {
        let _ = write!(csv, ",rmse_{c},corr_{c},false_cues_{c},false_cue_s_{c}");
    }
    csv.push_str(",limit_violations,fallbacks,solver_failures,step_us_p50,step_us_p99\n");
    for r in &runs {
        let _ = write!(csv, "{},{},{}", r.preset, r.scenario, r.mode);
        for c in 0..6 {
            let fc = r.false_cues[c];
            let _ = write!(
                csv,
                ",{},{},{},{}",
                r.metrics.rmse[c], r.metrics.correlation[c], fc.count, fc.duration
            );
        }
        let m = &r.metrics;
        let _ = writeln!(
            csv,
            ",{},{},{},{},{}",
            m.limit_violations,
            m.fallbacks,
            r.solver_failures,
            us(m.step_time_p50),
            us(m.step_time_p99)
        );
    }
    write_file(&args.out.join("cueing.csv"), &csv)?;
    for &p in &presets {
        for &s in &scenarios {
            let group: Vec<&CueingRun> = runs
                .iter()
                .filter(|r| r.preset == p && r.scenario == s)
                .collect();
            figure(&args.out, &group)?;
        }
    }
    if args.json {
        let json = CompareJson {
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
                    solver_failures: r.solver_failures,
                    step_us_p50: us(r.metrics.step_time_p50),
                    step_us_p99: us(r.metrics.step_time_p99),
                })
                .collect(),
        };
        return serde_json::to_string(&json)
            .map(|s| s + "\n")
            .map_err(|e| CliError::Runtime(e.to_string()));
    }
    let mut t = String::new();
    let _ = writeln!(
        t,
        "{:<15} {:<12} {:<8} {:>8} {:>8} {:>6} {:>6} {:>9} {:>9} {:>6} {:>9} {:>9}",
        "preset",
        "scenario",
        "mode",
        "f rmse",
        "ω rmse",
        "r f_x",
        "r f_y",
        "false f",
        "false ω",
        "viol",
        "p50 µs",
        "p99 µs"
    );
    for r in &runs {
        let fc_f: f64 = r.false_cues[..3].iter().map(|f| f.duration).sum();
        let fc_w: f64 = r.false_cues[3..].iter().map(|f| f.duration).sum();
        let m = &r.metrics;
        let _ = writeln!(
            t,
            "{:<15} {:<12} {:<8} {:>8.4} {:>8.4} {:>6.3} {:>6.3} {:>8.1}s {:>8.1}s {:>6} {:>9.0} {:>9.0}",
            r.preset.name(),
            r.scenario.name(),
            r.mode.name(),
            f_rmse(r),
            omega_rmse(r),
            m.correlation[0],
            m.correlation[1],
            fc_f,
            fc_w,
            m.limit_violations,
            us(m.step_time_p50),
            us(m.step_time_p99)
        );
    }
    let _ = writeln!(
        t,
        "\nf rmse, ω rmse: RMS over the three axes; false f/ω: total false-cue time over the axes."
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
        let _ = writeln!(
            t,
            "{p}: mean f rmse rti {rti:.4}, sqp {:.4}, lti {:.4} ({:+.0}% vs rti), mrp {:.4} ({:+.0}% vs rti), washout {:.4}",
            mean(*p, CueMode::Sqp, f_rmse),
            mean(*p, CueMode::Lti, f_rmse),
            100.0 * (mean(*p, CueMode::Lti, f_rmse) / rti - 1.0),
            mean(*p, CueMode::Mrp, f_rmse),
            100.0 * (mean(*p, CueMode::Mrp, f_rmse) / rti - 1.0),
            mean(*p, CueMode::Washout, f_rmse),
        );
    }
    let _ = writeln!(
        t,
        "\nwrote cueing.csv and cueing_<preset>_<scenario> (.svg, .png) to {}",
        args.out.display()
    );
    Ok(t)
}
