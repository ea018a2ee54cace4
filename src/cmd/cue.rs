//! `cuegen cue`: closed-loop motion cueing with CSV, plots and a summary.

use std::collections::BTreeMap;
use std::fmt::Write;
use std::path::Path;

use cuegen::cue::{self, ReferenceSource};
use indicatif::{ProgressBar, ProgressStyle};
use mpc::{Chain, Metrics, Settings, SettingsBuilder, Simulation};
use plot::{Figure, LineStyle, Series};
use serde::Serialize;

use crate::cli::{ControllerArgs, CueArgs, ReferenceArgs};
use crate::error::{write_file, CliError};

/// Output channels, in the order of `y`.
pub const CHANNELS: [&str; 6] = ["f_x", "f_y", "f_z", "omega_x", "omega_y", "omega_z"];

/// The MPC settings of the command line.
pub fn settings(args: &ControllerArgs) -> Result<SettingsBuilder, CliError> {
    let mut b = Settings::builder();
    if let Some(dt) = args.dt {
        b = b.dt(dt);
    }
    if let Some(n) = args.horizon {
        b = b.horizon(n);
    }
    if let Some(blocking) = &args.blocking {
        b = b.blocking(blocking.clone());
    }
    if let Some(tol) = args.solver_tolerance {
        b = b.solver_tolerance(tol);
    }
    b.clone()
        .build()
        .map_err(|e| CliError::Input(e.to_string()))?;
    Ok(b)
}

/// The reference source of the command line.
pub fn reference_source(args: &ReferenceArgs) -> ReferenceSource {
    match (&args.scenario, &args.input) {
        (Some(s), _) => ReferenceSource::Scenario(*s),
        (None, Some(p)) => ReferenceSource::Csv(p.clone()),
        (None, None) => unreachable!("clap requires one of --scenario and --input"),
    }
}

#[derive(Serialize)]
struct SolverJson {
    iterations_mean: f64,
    step_us_p50: f64,
    step_us_p99: f64,
    step_us_max: f64,
    failures: usize,
}

/// The `--json` output (a contract: fields are only ever added).
#[derive(Serialize)]
struct CueJson {
    mode: &'static str,
    preset: String,
    scenario: String,
    steps: usize,
    dt: f64,
    horizon: usize,
    rmse: BTreeMap<&'static str, f64>,
    correlation: BTreeMap<&'static str, Option<f64>>,
    max_workspace_use: BTreeMap<String, f64>,
    limit_violations: usize,
    fallbacks: usize,
    solver: SolverJson,
}

fn us(d: std::time::Duration) -> f64 {
    d.as_secs_f64() * 1e6
}

fn write_csv(path: &Path, chain: &dyn Chain, sim: &Simulation) -> Result<(), CliError> {
    let names = chain.dof_names();
    let mut text = String::from("t");
    for prefix in ["q", "qd", "qdd"] {
        for n in names {
            let _ = write!(text, ",{prefix}_{n}");
        }
    }
    for c in CHANNELS {
        let _ = write!(text, ",{c}_ref,{c}");
    }
    text.push_str(",status\n");
    for (k, r) in sim.records().iter().enumerate() {
        let _ = write!(text, "{}", k as f64 * sim.dt());
        for v in r.q.iter().chain(&r.qd).chain(&r.qdd) {
            let _ = write!(text, ",{v}");
        }
        for c in 0..6 {
            let _ = write!(text, ",{},{}", r.y_ref[c], r.y[c]);
        }
        let status = if r.status.is_fallback() {
            "fallback"
        } else {
            "solved"
        };
        let _ = writeln!(text, ",{status}");
    }
    write_file(path, &text)
}

fn plots(
    out: &Path,
    stem: &str,
    title: &str,
    chain: &dyn Chain,
    sim: &Simulation,
) -> Result<(), CliError> {
    let t: Vec<f64> = (0..sim.records().len())
        .map(|k| k as f64 * sim.dt())
        .collect();
    let mut fig = Figure::new(format!("{title}: cues at the CRP"));
    fig.size(1400, 1000).grid(3, 2);
    let units = ["m/s²", "m/s²", "m/s²", "rad/s", "rad/s", "rad/s"];
    for row in 0..3 {
        for col in 0..2 {
            let c = col * 3 + row;
            let reference = sim.records().iter().map(|r| r.y_ref[c]).collect();
            let achieved = sim.records().iter().map(|r| r.y[c]).collect();
            fig.panel()
                .title(CHANNELS[c])
                .x_label("t", "s")
                .y_label(CHANNELS[c], units[c])
                .series(
                    Series::new("reference (vehicle)", t.clone(), reference)
                        .color(0)
                        .style(LineStyle::Dashed),
                )
                .series(Series::new("simulator", t.clone(), achieved).color(1));
        }
    }
    fig.save(out, &format!("{stem}_cues"))
        .map_err(|e| CliError::Runtime(e.to_string()))?;
    let mut fig = Figure::new(format!("{title}: workspace use |q| / limit"));
    fig.size(1200, 800);
    let limits = chain.limits();
    let panel = fig.panel();
    panel
        .x_label("t", "s")
        .y_label("|q| / limit", "-")
        .hline(1.0, "workspace limit");
    for (i, name) in chain.dof_names().iter().enumerate() {
        let y = sim
            .records()
            .iter()
            .map(|r| {
                let q = r.q[i];
                if q >= 0.0 {
                    q / limits.q_max[i]
                } else {
                    q / limits.q_min[i]
                }
            })
            .collect();
        panel.series(Series::new(*name, t.clone(), y).color(i));
    }
    fig.save(out, &format!("{stem}_workspace"))
        .map_err(|e| CliError::Runtime(e.to_string()))
}

/// A one-line-per-channel summary of metrics.
pub fn summary(m: &Metrics, names: &[&str]) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "{:<10} {:>10} {:>12}", "channel", "rmse", "correlation");
    for (c, name) in CHANNELS.iter().enumerate() {
        let _ = writeln!(
            s,
            "{name:<10} {:>10.4} {:>12.3}",
            m.rmse[c], m.correlation[c]
        );
    }
    let _ = writeln!(s, "\n{:<10} {:>14}", "dof", "max |q|/limit");
    for (i, n) in names.iter().enumerate() {
        let _ = writeln!(s, "{n:<10} {:>14.3}", m.workspace_use[i]);
    }
    s
}

/// Runs the closed loop.
pub fn run(args: &CueArgs) -> Result<String, CliError> {
    let chain = cue::load_chain(args.chain.preset, args.chain.config.as_deref())
        .map_err(CliError::Input)?;
    let builder = settings(&args.controller)?;
    let s = builder
        .clone()
        .build()
        .map_err(|e| CliError::Input(e.to_string()))?;
    let source = reference_source(&args.reference);
    let reference = source.load(s.dt()).map_err(CliError::Input)?;
    let bar = ProgressBar::new(reference.len() as u64).with_style(
        ProgressStyle::with_template("closed loop [{bar:30}] {pos}/{len} steps {eta}")
            .expect("valid template")
            .progress_chars("=> "),
    );
    let sim = cue::run(chain.as_ref(), &reference, args.mode, &builder, &mut |_| {
        bar.inc(1)
    })
    .map_err(|e| CliError::Runtime(e.to_string()))?;
    bar.finish_and_clear();
    let m = sim.metrics();
    let chain_name = match (&args.chain.preset, &args.chain.config) {
        (Some(p), _) => p.name().to_owned(),
        (None, Some(path)) => kinematics_gen::load_config(path)
            .map(|c| c.name().to_owned())
            .unwrap_or_default(),
        _ => String::new(),
    };
    let stem = format!(
        "{chain_name}_{}_{}",
        source.name().replace(['/', '\\', '.'], "_"),
        args.mode
    );
    write_csv(&args.out.join(format!("{stem}.csv")), chain.as_ref(), &sim)?;
    let title = format!("{chain_name}, {}, {}", source.name(), args.mode);
    plots(&args.out, &stem, &title, chain.as_ref(), &sim)?;
    let names = chain.dof_names();
    if args.json {
        let json = CueJson {
            mode: args.mode.name(),
            preset: chain_name,
            scenario: source.name(),
            steps: sim.records().len(),
            dt: s.dt(),
            horizon: s.horizon(),
            rmse: CHANNELS.iter().copied().zip(m.rmse).collect(),
            correlation: CHANNELS
                .iter()
                .copied()
                .zip(m.correlation.map(|c| c.is_finite().then_some(c)))
                .collect(),
            max_workspace_use: names
                .iter()
                .map(|n| (*n).to_owned())
                .zip(m.workspace_use.iter().copied())
                .collect(),
            limit_violations: m.limit_violations,
            fallbacks: m.fallbacks,
            solver: SolverJson {
                iterations_mean: m.solver_iterations_mean,
                step_us_p50: us(m.step_time_p50),
                step_us_p99: us(m.step_time_p99),
                step_us_max: us(m.step_time_max),
                failures: cue::solver_failures(&sim),
            },
        };
        return serde_json::to_string(&json)
            .map(|s| s + "\n")
            .map_err(|e| CliError::Runtime(e.to_string()));
    }
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{title}: {} steps of {} s (horizon {}), {} limit violations, {} fallbacks, {} solver failures",
        sim.records().len(),
        s.dt(),
        s.horizon(),
        m.limit_violations,
        m.fallbacks,
        cue::solver_failures(&sim)
    );
    let _ = writeln!(
        out,
        "step time p50 {:.0} µs, p99 {:.0} µs, max {:.0} µs; {:.1} solver iterations per step\n",
        us(m.step_time_p50),
        us(m.step_time_p99),
        us(m.step_time_max),
        m.solver_iterations_mean
    );
    out.push_str(&summary(&m, names));
    let _ = writeln!(
        out,
        "\nwrote {stem}.csv, {stem}_cues and {stem}_workspace (.svg, .png) to {}",
        args.out.display()
    );
    Ok(out)
}
