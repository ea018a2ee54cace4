//! `cuegen bench`: ns per call of the generated chains and the tape
//! interpreter, and MPC step times in closed loop, as tables or JSON.

use std::fmt::Write;

use cuegen::bench::{median_p99, time_chain, time_mpc, EvalTiming, MpcCase, BATCH, STATES};
use cuegen::chain_source::ResolvedChain;
use kinematics_gen::{Preset, Variant};
use serde::Serialize;

use crate::cli::{BenchArgs, BenchProfile};
use crate::cli_error::CliError;
use crate::output::{self, micros, progress_bar, rms3, QualityJson};

/// One row of the `eval` table (the JSON contract; fields only added).
#[derive(Serialize)]
struct EvalRow {
    chain: String,
    variant: &'static str,
    backend: &'static str,
    y_ns: f64,
    y_jac_ns: f64,
    y_ns_p99: f64,
    y_jac_ns_p99: f64,
}

impl From<EvalTiming> for EvalRow {
    fn from(t: EvalTiming) -> Self {
        EvalRow {
            chain: t.chain,
            variant: t.variant.name(),
            backend: t.backend.into(),
            y_ns: t.y_ns.0,
            y_jac_ns: t.y_jac_ns.0,
            y_ns_p99: t.y_ns.1,
            y_jac_ns_p99: t.y_jac_ns.1,
        }
    }
}

/// One row of the `mpc` table (the JSON contract; fields only added).
/// The phase times are `null` when pipelined (they happen in the worker).
#[derive(Serialize)]
struct MpcRow {
    chain: String,
    /// The QP solver: `clarabel` (OSQP was measured and removed,
    /// docs/RESULTS.md "Second solver").
    solver: &'static str,
    /// Controller step, s.
    dt: f64,
    horizon: usize,
    blocking: String,
    /// The QP stages of the grid, under its first name (kept for the
    /// scripts that read it; the same as `stages`).
    intervals: usize,
    /// The QP stages of the grid.
    stages: usize,
    steps: usize,
    step_us_p50: f64,
    step_us_p99: f64,
    step_us_max: f64,
    linearise_us_p50: Option<f64>,
    linearise_us_p99: Option<f64>,
    update_us_p50: Option<f64>,
    update_us_p99: Option<f64>,
    solve_us_p50: Option<f64>,
    solve_us_p99: Option<f64>,
    solve_us_max: Option<f64>,
    iterations_mean: f64,
    /// Median and 99th-percentile solver iterations per step.
    iterations_p50: u32,
    iterations_p99: u32,
    /// RMS over x, y, z of the specific-force RMSE at the CRP, m/s².
    f_rmse: f64,
    /// RMS over x, y, z of the body-rate RMSE, rad/s.
    omega_rmse: f64,
    #[serde(flatten)]
    quality: QualityJson,
    /// The MPC ran one tick ahead in a worker thread.
    pipelined: bool,
    /// The loop was paced at dt in wall-clock time.
    realtime: bool,
    /// The QP had the leg rows (`--leg-rows on` on a chain with a hexapod
    /// geometry; always `false` without one).
    leg_rows: bool,
    /// Steps that fell back to braking ([`studies::Metrics::fallbacks`]).
    fallbacks: usize,
    /// The worker's time per tick, µs (`null` unless pipelined).
    worker_us_p50: Option<f64>,
    worker_us_p99: Option<f64>,
    worker_us_max: Option<f64>,
}

#[derive(Serialize)]
struct BenchJson {
    eval: Vec<EvalRow>,
    mpc: Vec<MpcRow>,
}

/// `(dt, N)` of the MPC rows of `profile`: 20 Hz at N = 20, 40 and 80,
/// 100 Hz at N = 200 (a 2 s preview).
fn mpc_cases(profile: BenchProfile) -> Vec<(f64, usize)> {
    let hz20 = [(0.05, 20), (0.05, 40), (0.05, 80)];
    let hz100 = [(0.01, 200)];
    match profile {
        BenchProfile::Hz20 => hz20.to_vec(),
        BenchProfile::Hz100 => hz100.to_vec(),
        BenchProfile::All => hz20.into_iter().chain(hz100).collect(),
    }
}

/// The leg-row settings to time `preset` with: `requested` (default on),
/// or `false` alone for a chain without a hexapod geometry, which has no
/// leg rows to switch.
fn leg_rows_of(preset: Preset, requested: &[bool]) -> Vec<bool> {
    if ResolvedChain::preset(preset)
        .definition()
        .hexapod_geometry()
        .is_none()
    {
        vec![false]
    } else if requested.is_empty() {
        vec![true]
    } else {
        requested.to_vec()
    }
}

/// Median, p99 and max of µs samples, or `None` for none.
fn spread(samples: &mut [f64]) -> Option<(f64, f64, f64)> {
    let max = samples.iter().copied().fold(f64::NAN, f64::max);
    (!samples.is_empty()).then(|| {
        let (p50, p99) = median_p99(samples);
        (p50, p99, max)
    })
}

/// Times the MPC of `case`: one row.
fn mpc_row(case: &MpcCase) -> Result<MpcRow, CliError> {
    let t = time_mpc(case)?;
    let m = &t.metrics;
    let [mut lin, mut upd, mut sol] = t.phases;
    let (lin, upd, sol) = (spread(&mut lin), spread(&mut upd), spread(&mut sol));
    let mut worker = t.worker;
    let worker = spread(&mut worker);
    let chain = ResolvedChain::preset(case.preset);
    let dofs = chain.chain(Variant::Exact)?;
    Ok(MpcRow {
        chain: case.preset.name().to_owned(),
        solver: case.solver.into(),
        dt: case.dt,
        horizon: case.horizon,
        blocking: case.blocking.to_string(),
        intervals: t.stages,
        stages: t.stages,
        steps: t.steps,
        step_us_p50: micros(m.step_time_p50),
        step_us_p99: micros(m.step_time_p99),
        step_us_max: micros(m.step_time_max),
        linearise_us_p50: lin.map(|s| s.0),
        linearise_us_p99: lin.map(|s| s.1),
        update_us_p50: upd.map(|s| s.0),
        update_us_p99: upd.map(|s| s.1),
        solve_us_p50: sol.map(|s| s.0),
        solve_us_p99: sol.map(|s| s.1),
        solve_us_max: sol.map(|s| s.2),
        iterations_mean: m.solver_iterations_mean,
        iterations_p50: m.solver_iterations_p50,
        iterations_p99: m.solver_iterations_p99,
        f_rmse: rms3(&m.rmse[..3]),
        omega_rmse: rms3(&m.rmse[3..]),
        quality: QualityJson::new(m, mpc::Chain::dof_names(&dofs)),
        pipelined: case.pipelined,
        realtime: case.realtime,
        leg_rows: case.leg_rows,
        fallbacks: m.fallbacks,
        worker_us_p50: worker.map(|s| s.0),
        worker_us_p99: worker.map(|s| s.1),
        worker_us_max: worker.map(|s| s.2),
    })
}

/// `on` or `off`, as `--leg-rows` takes it.
fn on_off(on: bool) -> &'static str {
    if on {
        "on"
    } else {
        "off"
    }
}

/// `v` to `width` with `precision` decimals, or `-` for none.
fn cell(v: Option<f64>, width: usize, precision: usize) -> String {
    v.map_or(format!("{:>width$}", "-"), |v| {
        format!("{v:>width$.precision$}")
    })
}

/// Runs the benchmark and prints the table or JSON.
pub fn run(args: &BenchArgs) -> Result<String, CliError> {
    let mut out = String::new();
    CliError::positive("seconds", args.seconds, " s")?;
    let mut mpc_rows = Vec::new();
    if !args.skip_mpc {
        let presets = args.preset.map_or(Preset::ALL.to_vec(), |p| vec![p]);
        let blockings = if args.blocking.is_empty() {
            vec![mpc::Blocking::default()]
        } else {
            args.blocking.clone()
        };
        let cases = mpc_cases(args.profile);
        let leg_rows: Vec<Vec<bool>> = presets
            .iter()
            .map(|&p| leg_rows_of(p, &args.leg_rows))
            .collect();
        let solvers = if args.solver.is_empty() {
            vec![mpc::Solver::default()]
        } else {
            args.solver.clone()
        };
        let runs = leg_rows.iter().map(Vec::len).sum::<usize>()
            * cases.len()
            * blockings.len()
            * solvers.len();
        let bar = progress_bar(runs, "MPC");
        for (&preset, leg_rows) in presets.iter().zip(&leg_rows) {
            for &(dt, horizon) in &cases {
                for blocking in &blockings {
                    for &leg_rows in leg_rows {
                        for &solver in &solvers {
                            bar.set_message(format!(
                                "MPC {preset} dt={dt} N={horizon} {blocking} legs {} {solver}",
                                on_off(leg_rows)
                            ));
                            mpc_rows.push(mpc_row(&MpcCase {
                                preset,
                                dt,
                                horizon,
                                blocking: blocking.clone(),
                                pipelined: args.pipelined,
                                realtime: args.realtime,
                                leg_rows,
                                solver,
                            })?);
                            bar.inc(1);
                        }
                    }
                }
            }
        }
        bar.finish_and_clear();
    }
    let jobs: Vec<(Preset, Variant, bool)> = Preset::ALL
        .iter()
        .flat_map(|&p| {
            Variant::ALL
                .iter()
                .flat_map(move |&v| [(p, v, true), (p, v, false)])
        })
        .collect();
    let bar = progress_bar(jobs.len(), "chains");
    let mut rows = Vec::new();
    for (preset, variant, generated) in jobs {
        bar.set_message(format!("{preset} {variant}"));
        let chain = ResolvedChain::preset(preset);
        let loaded = if generated {
            chain.chain(variant)?
        } else {
            chain.tape(variant)?
        };
        rows.push(time_chain(&loaded, chain.definition(), variant, args.seconds).into());
        bar.inc(1);
    }
    bar.finish_and_clear();
    if args.json {
        return output::json(&BenchJson {
            eval: rows,
            mpc: mpc_rows,
        });
    }
    let _ = writeln!(out, "ns per call (median / p99 over batches of {BATCH} calls, {STATES} states within the limits)");
    let _ = writeln!(
        out,
        "{:<16} {:<12} {:<10} {:>16} {:>16}",
        "chain", "variant", "backend", "y", "y + jacobian"
    );
    for r in &rows {
        let _ = writeln!(
            out,
            "{:<16} {:<12} {:<10} {:>7.1} / {:>6.1} {:>7.1} / {:>6.1}",
            r.chain, r.variant, r.backend, r.y_ns, r.y_ns_p99, r.y_jac_ns, r.y_jac_ns_p99
        );
    }
    if !mpc_rows.is_empty() {
        let _ = writeln!(
            out,
            "\nRTI MPC in closed loop on the urban scenario{}{}, µs per step (median / p99); \
             legs: leg rows in the QP; fb: fallbacks; \
             f hf, ω hf: content above 3 Hz; miss: deadline misses; false rot: s above 3 °/s",
            if args.pipelined { ", pipelined" } else { "" },
            if args.realtime { ", paced at dt" } else { "" },
        );
        let _ = writeln!(
            out,
            "{:<16} {:<8} {:>5} {:>4} {:<9} {:>3} {:>4} {:>18} {:>9} {:>16} {:>16} {:>18} {:>6} {:>7} {:>4} {:>7} {:>7} {:>7} {:>8} {:>5} {:>9}",
            "chain",
            "solver",
            "dt",
            "N",
            "grid",
            "M",
            "legs",
            "step",
            "max",
            "linearise",
            "QP update",
            "solve",
            "iters",
            "p50/p99",
            "fb",
            "f rmse",
            "ω rmse",
            "f hf",
            "ω hf",
            "miss",
            "false rot"
        );
        for r in &mpc_rows {
            let q = &r.quality;
            let _ = writeln!(
                out,
                "{:<16} {:<8} {:>5} {:>4} {:<9} {:>3} {:>4} {:>8.0} / {:>7.0} {:>9.0} {} / {} {} / {} {} / {} {:>6.1} {:>7} {:>4} {:>7.3} {:>7.4} {:>7.4} {:>8.5} {:>5} {:>8.1}s",
                r.chain, r.solver, r.dt, r.horizon, r.blocking, r.intervals, on_off(r.leg_rows), r.step_us_p50, r.step_us_p99,
                r.step_us_max, cell(r.linearise_us_p50, 7, 0), cell(r.linearise_us_p99, 6, 0),
                cell(r.update_us_p50, 7, 0), cell(r.update_us_p99, 6, 0),
                cell(r.solve_us_p50, 8, 0), cell(r.solve_us_p99, 7, 0), r.iterations_mean,
                format!("{}/{}", r.iterations_p50, r.iterations_p99), r.fallbacks,
                r.f_rmse, r.omega_rmse, q.smoothness.f_hf, q.smoothness.omega_hf,
                q.deadline_misses, q.false_rotation_s.values().sum::<f64>()
            );
        }
    }
    Ok(out)
}
