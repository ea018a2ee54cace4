//! `cuegen paper`: the paper's simulations with CSV files, plots, a table
//! next to the published values, and the variant comparison.

use std::fmt::Write;
use std::path::Path;

use cuegen::paper::{
    compare_variants, run_conditions, sweep, times, ConditionRun, VariantComparison, CONDITIONS,
    THRESHOLD_NORM,
};
use mpc::perception::SPECIFIC_FORCE;
use plot::{Figure, LineStyle, Series};
use serde::Serialize;

use crate::cli::PaperArgs;
use crate::cli_error::CliError;
use crate::output::{self, progress_bar, Csv};

/// Sample step of the conditions and the variant comparison, s (the maxima
/// change by less than 1e-6 m/s² from a refined search; see
/// kinematics-gen/tests/it/paper_values.rs).
const DT: f64 = 0.001;
/// Sample step of the sweep, s (maxima within 1e-4 m/s² of refined).
const SWEEP_DT: f64 = 0.01;
/// Every how many samples a CSV row and plot point is written (0.01 s).
const DECIMATE: usize = 10;

#[derive(Serialize)]
struct ConditionJson {
    name: &'static str,
    yaw_drive: &'static str,
    yaw_amplitude_deg: f64,
    max_norm: f64,
    max_abs: [f64; 3],
    min: [f64; 3],
    max: [f64; 3],
    paper_value: f64,
    paper_value_as_printed: f64,
}

#[derive(Serialize)]
struct SweepJson {
    amplitude_deg: Vec<f64>,
    below: Vec<f64>,
    above: Vec<f64>,
}

#[derive(Serialize)]
struct VariantJson {
    condition: &'static str,
    variant: &'static str,
    max_f_mrp: f64,
    max_f_crp: f64,
    max_omega: f64,
}

/// The `--json` output (a contract: fields are only ever added).
#[derive(Serialize)]
struct PaperJson {
    conditions: Vec<ConditionJson>,
    sweep: SweepJson,
    variants: Vec<VariantJson>,
}

fn csv(
    path: &Path,
    header: &[String],
    rows: impl Iterator<Item = Vec<f64>>,
) -> Result<(), CliError> {
    let mut csv = Csv::create(path, header)?;
    for row in rows {
        csv.row(row)?;
    }
    csv.finish()
}

fn decimated<T: Copy>(v: &[T]) -> Vec<T> {
    v.iter().step_by(DECIMATE).copied().collect()
}

fn forcing_figure(out: &Path, t: &[f64]) -> Result<(), CliError> {
    let names = [
        "x_d", "y_d", "psi_d", "x_h", "y_h", "z_h", "phi", "theta", "psi",
    ];
    let order = [3, 4, 5, 6, 7, 8, 0, 1, 2]; // the paper's panel order
    let mut fig = Figure::new("Forcing functions (Fig. 4), ω̃ = 0.5 rad/s");
    fig.size(1500, 1000).grid(3, 3);
    let conditions = [&CONDITIONS[0], &CONDITIONS[1], &CONDITIONS[2]];
    for &i in &order {
        let rotational = matches!(i, 2 | 6 | 7 | 8);
        let panel = fig.panel();
        panel.title(names[i]).x_label("t", "s");
        if rotational {
            panel.y_label("angle", "deg");
        } else {
            panel.y_label("position", "m");
        }
        let sets: &[&cuegen::paper::Condition] = if i == 2 {
            &conditions
        } else {
            &conditions[..1]
        };
        for (k, c) in sets.iter().enumerate() {
            let f = c.forcing();
            let y: Vec<f64> = t
                .iter()
                .map(|&t| {
                    let p = f.state(t)[0][i];
                    if rotational {
                        p.to_degrees()
                    } else {
                        p
                    }
                })
                .collect();
            let name = if i == 2 {
                format!("A = {}°", c.yaw_amplitude_deg)
            } else {
                String::new() // one series: no legend
            };
            panel.series(Series::new(name, t.to_vec(), y).color(k));
        }
    }
    Ok(fig.save(out, "fig4_forcing")?)
}

fn delta_figure(out: &Path, t: &[f64], runs: &[ConditionRun]) -> Result<(), CliError> {
    let mut fig = Figure::new("Δf = f_CRP − f_MRP (Fig. 5)");
    fig.size(1200, 1000).grid(3, 1).share_x();
    for (axis, name) in ["Δf_x", "Δf_y", "Δf_z"].iter().enumerate() {
        let panel = fig.panel();
        panel
            .y_label(name, "m/s²")
            .x_label("t", "s")
            .threshold(SPECIFIC_FORCE, "perception threshold ±0.05 m/s²");
        for (k, run) in runs.iter().enumerate() {
            let y = decimated(&run.delta).iter().map(|d| d[axis]).collect();
            let label = format!(
                "{} (yaw-drive {}, ±{}°)",
                run.condition.name,
                run.condition.yaw_drive.name(),
                run.condition.yaw_amplitude_deg
            );
            panel.series(Series::new(label, t.to_vec(), y).color(k));
        }
    }
    Ok(fig.save(out, "fig5_delta_f")?)
}

fn sweep_figure(out: &Path, amps: &[f64], below: &[f64], above: &[f64]) -> Result<(), CliError> {
    let mut fig = Figure::new("Maximum ‖Δf‖ against yaw-drive amplitude (Fig. 6)");
    fig.size(1200, 800);
    fig.panel()
        .x_label("yaw-drive amplitude A_ψd", "deg")
        .y_label("max ‖Δf‖", "m/s²")
        .series(
            Series::new(
                "yaw-drive below (Ruby Space chain)",
                amps.to_vec(),
                below.to_vec(),
            )
            .color(0),
        )
        .series(
            Series::new(
                "yaw-drive above (Sapphire Space chain)",
                amps.to_vec(),
                above.to_vec(),
            )
            .color(1),
        )
        .hline(THRESHOLD_NORM, "threshold 0.087 m/s² (norm)");
    Ok(fig.save(out, "fig6_sweep")?)
}

fn variants_figure(out: &Path, t: &[f64], cmp: &[VariantComparison]) -> Result<(), CliError> {
    let mut fig = Figure::new("Simplified variants against the exact chain");
    fig.size(1200, 1000).grid(3, 1).share_x();
    let panels: [(&str, kinematics_gen::Variant, bool); 3] = [
        (
            "paper variant: ‖f_M − f_M,exact‖",
            kinematics_gen::Variant::Paper,
            true,
        ),
        (
            "small-angle: ‖f_M − f_M,exact‖",
            kinematics_gen::Variant::SmallAngle,
            true,
        ),
        (
            "small-angle: ‖ω − ω_exact‖",
            kinematics_gen::Variant::SmallAngle,
            false,
        ),
    ];
    for (title, variant, force) in panels {
        let panel = fig.panel();
        panel.title(title).x_label("t", "s");
        if force {
            panel
                .y_label("error", "m/s²")
                .hline(THRESHOLD_NORM, "threshold 0.087 m/s²");
        } else {
            panel.y_label("error", "rad/s");
        }
        for (k, c) in cmp.iter().filter(|c| c.variant == variant).enumerate() {
            let e = if force {
                &c.f_mrp_error
            } else {
                &c.omega_error
            };
            panel.series(
                Series::new(c.condition, t.to_vec(), decimated(e))
                    .color(k)
                    .style(LineStyle::Solid),
            );
        }
    }
    Ok(fig.save(out, "variants")?)
}

/// Runs the reproduction.
pub fn run(args: &PaperArgs) -> Result<String, CliError> {
    let out = &args.out;
    let t_fine = times(DT);
    let runs = run_conditions(&t_fine);
    let amps: Vec<f64> = (0..=180).map(f64::from).collect();
    let bar = progress_bar(amps.len(), "sweep of yaw-drive amplitude (°)");
    let (below, above) = sweep(&amps, &times(SWEEP_DT), || bar.inc(1));
    bar.finish_and_clear();
    let cmp = compare_variants(&t_fine);
    let t = decimated(&t_fine);

    let mut header = vec!["t".to_owned()];
    for r in &runs {
        header.extend(["x", "y", "z"].map(|a| format!("{}_df{a}", r.condition.name)));
    }
    csv(
        &out.join("fig5_delta_f.csv"),
        &header,
        (0..t.len()).map(|k| {
            let mut row = vec![t[k]];
            for r in &runs {
                row.extend(r.delta[k * DECIMATE]);
            }
            row
        }),
    )?;
    csv(
        &out.join("fig6_sweep.csv"),
        &["amplitude_deg".into(), "below".into(), "above".into()],
        (0..amps.len()).map(|k| vec![amps[k], below[k], above[k]]),
    )?;
    let mut vheader = vec!["t".to_owned()];
    for c in &cmp {
        vheader.push(format!(
            "{}_{}_f_mrp_error",
            c.condition,
            c.variant.module_name()
        ));
        vheader.push(format!(
            "{}_{}_omega_error",
            c.condition,
            c.variant.module_name()
        ));
    }
    csv(
        &out.join("variants.csv"),
        &vheader,
        (0..t.len()).map(|k| {
            let mut row = vec![t[k]];
            for c in &cmp {
                row.push(c.f_mrp_error[k * DECIMATE]);
                row.push(c.omega_error[k * DECIMATE]);
            }
            row
        }),
    )?;
    forcing_figure(out, &t)?;
    delta_figure(out, &t, &runs)?;
    sweep_figure(out, &amps, &below, &above)?;
    variants_figure(out, &t, &cmp)?;

    if args.json {
        return output::json(&PaperJson {
            conditions: runs
                .iter()
                .map(|r| ConditionJson {
                    name: r.condition.name,
                    yaw_drive: r.condition.yaw_drive.name(),
                    yaw_amplitude_deg: r.condition.yaw_amplitude_deg,
                    max_norm: r.stats.max_norm,
                    max_abs: r.stats.max_abs,
                    min: r.stats.min,
                    max: r.stats.max,
                    paper_value: r.condition.paper_value,
                    paper_value_as_printed: r.condition.paper_value_as_printed,
                })
                .collect(),
            sweep: SweepJson {
                amplitude_deg: amps,
                below,
                above,
            },
            variants: cmp
                .iter()
                .map(|c| VariantJson {
                    condition: c.condition,
                    variant: c.variant.name(),
                    max_f_mrp: c.max_f_mrp,
                    max_f_crp: c.max_f_crp,
                    max_omega: c.max_omega,
                })
                .collect(),
        });
    }
    let mut s = String::new();
    let _ = writeln!(
        s,
        "Max ‖f_CRP − f_MRP‖ over 40 s (r = [-0.185, 0.40, 1.4] m), exact chains:"
    );
    let _ = writeln!(
        s,
        "{:<4} {:<7} {:>8} {:>10} {:>7} {:>10}   {:>8} {:>8} {:>8}",
        "", "yaw", "A_ψd", "computed", "paper", "(printed)", "|Δf_x|", "|Δf_y|", "|Δf_z|"
    );
    for r in &runs {
        let c = &r.condition;
        let _ = writeln!(
            s,
            "{:<4} {:<7} {:>7}° {:>10.4} {:>7.2} {:>10.2}   {:>8.4} {:>8.4} {:>8.4}",
            c.name,
            c.yaw_drive.name(),
            c.yaw_amplitude_deg,
            r.stats.max_norm,
            c.paper_value,
            c.paper_value_as_printed,
            r.stats.max_abs[0],
            r.stats.max_abs[1],
            r.stats.max_abs[2]
        );
    }
    let _ = writeln!(
        s,
        "The paper's Results print C3 = 1.05 and C5 = 1.53; the derivation gives the reverse\n(yaw-drive below is larger, as its Discussion and Conclusion say): docs/ERRATA.md."
    );
    let _ = writeln!(
        s,
        "\nSimplified variants against exact (max over 40 s, norms):"
    );
    let _ = writeln!(
        s,
        "{:<4} {:<12} {:>14} {:>14} {:>14}",
        "", "variant", "f_MRP m/s²", "f_CRP m/s²", "ω rad/s"
    );
    for c in &cmp {
        let _ = writeln!(
            s,
            "{:<4} {:<12} {:>14.6} {:>14.6} {:>14.6}",
            c.condition,
            c.variant.name(),
            c.max_f_mrp,
            c.max_f_crp,
            c.max_omega
        );
    }
    let _ = writeln!(
        s,
        "\nwrote fig4_forcing, fig5_delta_f, fig6_sweep, variants (.svg, .png) and CSV files to {}",
        out.display()
    );
    Ok(s)
}
