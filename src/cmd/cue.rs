//! `cuegen cue`: closed-loop motion cueing with CSV, plots and a summary.

use std::fmt::Write;
use std::path::Path;

use cuegen::cue::{self, ReferenceSource, ServoSample};
use cuegen::summary::{CueSummary, RunInfo};
use kinematics_gen::Variant;
use mpc::Chain;
use plot::{Figure, LineStyle, Series};
use studies::{Metrics, Simulation};

use crate::cli::CueArgs;
use crate::cli_error::CliError;
use crate::output::{self, micros, progress_bar, Csv, CHANNELS, RATE_AXES, UNITS};

/// The CSV file: one row per sample of the run at `rate` Hz.
fn write_csv(path: &Path, plant: &dyn Chain, sim: &Simulation, rate: f64) -> Result<(), CliError> {
    let names = plant.dof_names();
    let mut header = vec!["t".to_owned()];
    for prefix in ["q", "qd", "qdd"] {
        header.extend(names.iter().map(|n| format!("{prefix}_{n}")));
    }
    for c in CHANNELS {
        header.extend([format!("{c}_ref"), c.to_owned()]);
    }
    let legs = plant.legs();
    if legs.is_some() {
        header.extend((1..=6).map(|i| format!("l_{i}")));
    }
    header.push("status".to_owned());
    let mut csv = Csv::create(path, &header)?;
    let mut lengths = [0.0; 6];
    let mut result = Ok(());
    cue::servo_samples(sim, plant, rate, |s: &ServoSample| {
        if result.is_ok() {
            let mut row: Vec<String> = vec![s.t.to_string()];
            row.extend(s.q.iter().chain(&s.qd).chain(&s.qdd).map(f64::to_string));
            for c in 0..6 {
                row.extend([s.y_ref[c].to_string(), s.y[c].to_string()]);
            }
            if let Some(legs) = legs {
                legs.leg_lengths(&s.q, &mut lengths);
                row.extend(lengths.iter().map(f64::to_string));
            }
            let status = if s.status.is_fallback() {
                "fallback"
            } else {
                "solved"
            };
            row.push(status.to_owned());
            result = csv.row(row);
        }
    });
    result?;
    csv.finish()
}

/// Six panels (`f` left, `ω` right) of `reference` against `simulator`
/// at times `t`, saved as `out/file`.
fn cue_figure(
    out: &Path,
    file: &str,
    title: String,
    t: &[f64],
    reference: &[[f64; 6]],
    simulator: &[[f64; 6]],
) -> Result<(), CliError> {
    let mut fig = Figure::new(title);
    fig.size(1400, 1000).grid(3, 2);
    let channel = |y: &[[f64; 6]], c: usize| y.iter().map(|y| y[c]).collect();
    for row in 0..3 {
        for col in 0..2 {
            let c = col * 3 + row;
            fig.panel()
                .title(CHANNELS[c])
                .x_label("t", "s")
                .y_label(CHANNELS[c], UNITS[c])
                .series(
                    Series::new("reference (vehicle)", t.to_vec(), channel(reference, c))
                        .color(0)
                        .style(LineStyle::Dashed),
                )
                .series(Series::new("simulator", t.to_vec(), channel(simulator, c)).color(1));
        }
    }
    Ok(fig.save(out, file)?)
}

fn plots(
    out: &Path,
    stem: &str,
    title: &str,
    chain: &dyn Chain,
    sim: &Simulation,
    perception: &mpc::Perception,
) -> Result<(), CliError> {
    let t: Vec<f64> = (0..sim.records().len())
        .map(|k| k as f64 * sim.dt())
        .collect();
    let y_ref: Vec<[f64; 6]> = sim.records().iter().map(|r| r.y_ref).collect();
    let y: Vec<[f64; 6]> = sim.records().iter().map(|r| r.y).collect();
    let cues = format!("{title}: cues at the CRP");
    cue_figure(out, &format!("{stem}_cues"), cues, &t, &y_ref, &y)?;
    cue_figure(
        out,
        &format!("{stem}_perceived"),
        format!("{title}: perceived cues (otoliths on f − g e_z, canals on ω)"),
        &t,
        &perception.perceive(&y_ref, sim.dt()),
        &perception.perceive(&y, sim.dt()),
    )?;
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
    if let (Some(limits), Some(steps)) = (sim.leg_limits(), sim.legs()) {
        let legs = fig.panel();
        legs.x_label("t", "s")
            .y_label("|l − l_mid| / half stroke", "-")
            .hline(1.0, "end of stroke");
        for (leg, name) in studies::LEG_NAMES.iter().enumerate() {
            let y = steps.iter().map(|s| s.stroke_use(limits)[leg]).collect();
            legs.series(Series::new(*name, t.clone(), y).color(leg));
        }
        fig.grid(2, 1).size(1200, 1200);
    }
    Ok(fig.save(out, &format!("{stem}_workspace"))?)
}

/// A one-line-per-channel summary of metrics, then smoothness and false
/// rotation.
fn summary(m: &Metrics, names: &[&str]) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "{:<10} {:>10} {:>12}", "channel", "rmse", "correlation");
    for (c, name) in CHANNELS.iter().enumerate() {
        let _ = writeln!(
            s,
            "{name:<10} {:>10.4} {:>12.3}",
            m.rmse[c], m.correlation[c]
        );
    }
    let _ = writeln!(
        s,
        "\n{:<10} {:>14} {:>10}",
        "dof", "max |q|/limit", "jerk rms"
    );
    for (i, n) in names.iter().enumerate() {
        let _ = writeln!(
            s,
            "{n:<10} {:>14.3} {:>10.3}",
            m.workspace_use[i], m.smoothness.jerk_rms[i]
        );
    }
    let h = &m.smoothness;
    let _ = writeln!(
        s,
        "\nabove 3 Hz (simulator / vehicle): f {:.4} / {:.4} m/s², ω {:.5} / {:.5} rad/s",
        h.f_hf, h.f_hf_reference, h.omega_hf, h.omega_hf_reference
    );
    let fr = &m.false_rotation_s;
    let _ = writeln!(
        s,
        "false rotation: {} {:.2} s, {} {:.2} s, {} {:.2} s",
        RATE_AXES[0], fr[0], RATE_AXES[1], fr[1], RATE_AXES[2], fr[2]
    );
    let p = &m.perceived;
    let _ = writeln!(
        s,
        "\nperceived  {:>10} {:>12} {:>9} {:>9} {:>9}",
        "rmse", "correlation", "false s", "missing s", "scaled s"
    );
    for (c, name) in CHANNELS.iter().enumerate() {
        let _ = writeln!(
            s,
            "{name:<10} {:>10.4} {:>12.3} {:>9.2} {:>9.2} {:>9.2}",
            p.rmse[c], p.correlation[c], p.false_cue_s[c], p.missing_cue_s[c], p.scaled_cue_s[c]
        );
    }
    s
}

/// Runs the closed loop.
pub fn run(args: &CueArgs) -> Result<String, CliError> {
    let source = args.reference.source();
    let mut chain = args.chain.resolve()?;
    if let Some(file) = &args.washout {
        chain = chain.with_washout_file(file)?;
    }
    if let ReferenceSource::Scenario(s) = source {
        chain = chain.with_oracle(s);
    }
    let base = args.metrics.apply(chain.settings())?;
    let mut run = args.controller.run(args.mode, &base)?;
    run.preview = args.preview;
    let measure = cue::metrics_settings(&run.settings)?;
    let s = &run.settings;
    let rate = match args.output_rate {
        None => 1.0 / s.dt(),
        Some(hz) => CliError::positive("output-rate", hz, " Hz")?,
    };
    let reference = source.load(s.dt())?;
    let bar = progress_bar(reference.len(), "closed loop (steps)");
    let sim = cue::run(&chain, &reference, &run, &mut || bar.inc(1))?;
    bar.finish_and_clear();
    let plant = chain.chain(Variant::Exact)?;
    let m = sim.metrics_with(&measure);
    let chain_name = chain.name();
    // A run with the perceived objective does not overwrite the physical
    // one's files.
    let objective = match args.mode.objective(s) {
        mpc::CueObjective::Perceived => "-perceived",
        _ => "",
    };
    let stem = format!(
        "{chain_name}_{}_{}{objective}",
        source.name().replace(['/', '\\', '.'], "_"),
        args.mode
    );
    write_csv(&args.out.join(format!("{stem}.csv")), &plant, &sim, rate)?;
    let title = format!("{chain_name}, {}, {}{objective}", source.name(), args.mode);
    plots(&args.out, &stem, &title, &plant, &sim, measure.perception())?;
    let names = plant.dof_names();
    if args.json {
        let scenario = source.name();
        let info = RunInfo::new(&run, chain_name, &scenario, names, rate);
        return output::json(&CueSummary::new(&info, &sim, &m));
    }
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{title}: {} steps of {} s (horizon {}), {} limit violations, {} fallbacks, {} solver failures, {} deadline misses",
        sim.records().len(),
        s.dt(),
        s.horizon(),
        m.limit_violations,
        m.fallbacks,
        m.solver_failures,
        m.deadline_misses
    );
    let _ = writeln!(
        out,
        "step time p50 {:.0} µs, p99 {:.0} µs, max {:.0} µs; {:.1} solver iterations per step\n",
        micros(m.step_time_p50),
        micros(m.step_time_p99),
        micros(m.step_time_max),
        m.solver_iterations_mean
    );
    out.push_str(&summary(&m, names));
    let _ = writeln!(
        out,
        "\nwrote {stem}.csv ({rate} rows/s), {stem}_cues, {stem}_perceived and {stem}_workspace (.svg, .png) to {}",
        args.out.display()
    );
    Ok(out)
}
