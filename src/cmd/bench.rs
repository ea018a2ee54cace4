//! `cuegen bench`: ns per call of the generated chains and the tape
//! interpreter (median and p99 over batches of calls).

use std::time::Instant;

use indicatif::{ProgressBar, ProgressStyle};
use kinematics_gen::{Preset, Variant};
use std::fmt::Write;

use serde::Serialize;

use crate::chain_arg::LoadedChain;
use crate::cli::BenchArgs;
use crate::error::CliError;

/// Calls per timed batch: long enough that the clock's own cost (~20 ns)
/// is negligible, short enough to see outliers.
const BATCH: usize = 256;
/// Distinct input states, cycled so no call sees its predecessor's input.
const STATES: usize = 64;

/// One row of the `eval` table (the JSON contract; fields only added).
#[derive(Serialize)]
struct EvalRow {
    chain: String,
    variant: String,
    backend: String,
    y_ns: f64,
    y_jac_ns: f64,
    y_ns_p99: f64,
    y_jac_ns_p99: f64,
}

/// One row of the `mpc` table (the JSON contract; fields only added).
#[derive(Serialize)]
struct MpcRow {
    chain: String,
    horizon: usize,
    blocking: String,
    intervals: usize,
    steps: usize,
    step_us_p50: f64,
    step_us_p99: f64,
    step_us_max: f64,
    linearise_us_p50: f64,
    linearise_us_p99: f64,
    update_us_p50: f64,
    update_us_p99: f64,
    solve_us_p50: f64,
    solve_us_p99: f64,
    solve_us_max: f64,
    iterations_mean: f64,
    /// RMS over x, y, z of the specific-force RMSE at the CRP, m/s².
    f_rmse: f64,
    /// RMS over x, y, z of the body-rate RMSE, rad/s.
    omega_rmse: f64,
}

#[derive(Serialize)]
struct BenchJson {
    eval: Vec<EvalRow>,
    mpc: Vec<MpcRow>,
}

/// Horizons the MPC is timed at.
const HORIZONS: [usize; 3] = [20, 40, 80];

/// An [`mpc::Mpc`] that records where the time of each step went.
struct PhaseTimed<'a> {
    mpc: mpc::Mpc<&'a dyn mpc::Chain>,
    /// µs per step: linearise, QP update, Clarabel solve.
    phases: [Vec<f64>; 3],
}

impl mpc::MotionCueing for PhaseTimed<'_> {
    fn dt(&self) -> f64 {
        self.mpc.settings().dt()
    }

    fn step(&mut self, state: &mpc::State, reference: &[[f64; 6]]) -> mpc::Command {
        let command = self.mpc.step(state, reference);
        let t = self.mpc.last_step_times();
        for (v, d) in self
            .phases
            .iter_mut()
            .zip([t.linearise, t.qp_update, t.solve])
        {
            v.push(d.as_secs_f64() * 1e6);
        }
        command
    }
}

/// Times the RTI MPC in closed loop on the urban scenario: whole step and
/// its phases, µs, per step, and the tracking it reaches.
fn bench_mpc(preset: Preset, horizon: usize, blocking: &mpc::Blocking) -> Result<MpcRow, CliError> {
    use mpc::{Chain, Mpc, Scenario, Settings, State};
    let chain = mpc::GeneratedChain::new(preset, Variant::Exact);
    let settings = Settings::builder()
        .horizon(horizon)
        .blocking(blocking.clone())
        .build()
        .map_err(|e| CliError::Input(e.to_string()))?;
    let intervals = settings.blocks().len();
    let reference = Scenario::Urban
        .reference(settings.dt())
        .map_err(|e| CliError::Runtime(e.to_string()))?;
    let mut timed = PhaseTimed {
        mpc: Mpc::new(&chain as &dyn Chain, settings)
            .map_err(|e| CliError::Runtime(e.to_string()))?,
        phases: Default::default(),
    };
    let initial = State::neutral(chain.dof()).map_err(|e| CliError::Runtime(e.to_string()))?;
    let metrics = mpc::simulate(&chain, &mut timed, reference.samples(), &initial).metrics();
    let [mut lin, mut upd, mut sol] = timed.phases;
    let solve_max = sol.iter().copied().fold(0.0, f64::max);
    let (l50, l99) = median_p99(&mut lin);
    let (u50, u99) = median_p99(&mut upd);
    let (q50, q99) = median_p99(&mut sol);
    let us = |d: std::time::Duration| d.as_secs_f64() * 1e6;
    let rms = |c: std::ops::Range<usize>| {
        (metrics.rmse[c].iter().map(|e| e * e).sum::<f64>() / 3.0).sqrt()
    };
    Ok(MpcRow {
        chain: preset.name().to_owned(),
        horizon,
        blocking: blocking.to_string(),
        intervals,
        steps: reference.samples().len(),
        step_us_p50: us(metrics.step_time_p50),
        step_us_p99: us(metrics.step_time_p99),
        step_us_max: us(metrics.step_time_max),
        linearise_us_p50: l50,
        linearise_us_p99: l99,
        update_us_p50: u50,
        update_us_p99: u99,
        solve_us_p50: q50,
        solve_us_p99: q99,
        solve_us_max: solve_max,
        iterations_mean: metrics.solver_iterations_mean,
        f_rmse: rms(0..3),
        omega_rmse: rms(3..6),
    })
}

/// Median and 99th percentile of `samples` (sorted in place).
pub fn median_p99(samples: &mut [f64]) -> (f64, f64) {
    samples.sort_by(f64::total_cmp);
    let at = |p: f64| samples[((samples.len() - 1) as f64 * p).round() as usize];
    (at(0.5), at(0.99))
}

/// Seeded states within the chain's limits: (q, qd, qdd) per state.
fn states(chain: &kinematics_gen::Chain) -> Vec<[Vec<f64>; 3]> {
    let mut rng = cuegen::rng::SplitMix64::new(0x5eed);
    let mut unit = move || rng.unit();
    let mut pick = |r: kinematics_gen::Range| r.min + (r.max - r.min) * unit();
    (0..STATES)
        .map(|_| {
            let d = chain.dofs();
            let q = d.iter().map(|d| pick(d.limits.position)).collect();
            let qd = d.iter().map(|d| pick(d.limits.velocity)).collect();
            let qdd = d.iter().map(|d| pick(d.limits.acceleration)).collect();
            [q, qd, qdd]
        })
        .collect()
}

/// Times `f(state index)` in batches for about `seconds`; ns per call.
fn time_calls(seconds: f64, mut f: impl FnMut(usize) -> f64) -> (f64, f64) {
    let mut sink = 0.0;
    for i in 0..BATCH * 8 {
        sink += f(i % STATES);
    }
    let mut samples = Vec::new();
    let start = Instant::now();
    let mut k = 0;
    while start.elapsed().as_secs_f64() < seconds || samples.len() < 20 {
        let t = Instant::now();
        for _ in 0..BATCH {
            sink += f(k % STATES);
            k += 1;
        }
        samples.push(t.elapsed().as_nanos() as f64 / BATCH as f64);
    }
    std::hint::black_box(sink);
    median_p99(&mut samples)
}

fn bench_chain(
    chain: &mut LoadedChain,
    def: &kinematics_gen::Chain,
    variant: Variant,
    seconds: f64,
) -> EvalRow {
    let xs = states(def);
    let nnz = chain.pattern().0.len();
    let mut y = [0.0; 6];
    let mut jac = vec![0.0; nnz];
    let (y_ns, y_ns_p99) = time_calls(seconds, |i| {
        let [q, qd, qdd] = &xs[i];
        chain.eval_y(q, qd, qdd, &mut y);
        y[i % 6]
    });
    let (y_jac_ns, y_jac_ns_p99) = time_calls(seconds, |i| {
        let [q, qd, qdd] = &xs[i];
        chain.eval_with_jacobian(q, qd, qdd, &mut y, &mut jac);
        jac[i % nnz] + y[0]
    });
    EvalRow {
        chain: def.name().to_owned(),
        variant: variant.name().to_owned(),
        backend: chain.backend().to_owned(),
        y_ns,
        y_jac_ns,
        y_ns_p99,
        y_jac_ns_p99,
    }
}

/// Runs the benchmark and prints the table or JSON.
pub fn run(args: &BenchArgs) -> Result<String, CliError> {
    let mut out = String::new();
    if !(args.seconds.is_finite() && args.seconds > 0.0) {
        return Err(CliError::Input(format!(
            "--seconds must be positive, got {}",
            args.seconds
        )));
    }
    let mut mpc_rows = Vec::new();
    if !args.skip_mpc {
        let presets = args.preset.map_or(Preset::ALL.to_vec(), |p| vec![p]);
        let blockings = if args.blocking.is_empty() {
            vec![mpc::Blocking::default()]
        } else {
            args.blocking.clone()
        };
        let runs = presets.len() * HORIZONS.len() * blockings.len();
        let bar = ProgressBar::new(runs as u64).with_style(
            ProgressStyle::with_template("MPC {msg:32} [{bar:30}] {pos}/{len} {eta}")
                .expect("valid template")
                .progress_chars("=> "),
        );
        for &p in &presets {
            for n in HORIZONS {
                for blocking in &blockings {
                    bar.set_message(format!("{p} N={n} {blocking}"));
                    mpc_rows.push(bench_mpc(p, n, blocking)?);
                    bar.inc(1);
                }
            }
        }
        bar.finish_and_clear();
    }
    let jobs: Vec<(Preset, Variant, bool)> = Preset::ALL
        .into_iter()
        .flat_map(|p| {
            Variant::ALL
                .into_iter()
                .flat_map(move |v| [(p, v, true), (p, v, false)])
        })
        .collect();
    let bar = ProgressBar::new(jobs.len() as u64).with_style(
        ProgressStyle::with_template("{msg:32} [{bar:30}] {pos}/{len} {eta}")
            .expect("valid template")
            .progress_chars("=> "),
    );
    let mut rows = Vec::new();
    for (preset, variant, generated) in jobs {
        bar.set_message(format!("{preset} {variant}"));
        let def = preset.chain();
        let mut chain = if generated {
            LoadedChain::preset(preset, variant)
        } else {
            LoadedChain::Tape(Box::new(
                kinematics_gen::TapeChain::new(&def, variant).map_err(CliError::from)?,
            ))
        };
        rows.push(bench_chain(&mut chain, &def, variant, args.seconds));
        bar.inc(1);
    }
    bar.finish_and_clear();
    if args.json {
        let text = serde_json::to_string(&BenchJson {
            eval: rows,
            mpc: mpc_rows,
        })
        .map_err(|e| CliError::Runtime(e.to_string()))?;
        return Ok(text + "\n");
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
        let _ = writeln!(out, "\nRTI MPC in closed loop on the urban scenario, µs per step (median / p99), dt = 0.05 s");
        let _ = writeln!(
            out,
            "{:<16} {:>4} {:<9} {:>3} {:>18} {:>9} {:>16} {:>16} {:>18} {:>6} {:>7} {:>7}",
            "chain",
            "N",
            "grid",
            "M",
            "step",
            "max",
            "linearise",
            "QP update",
            "Clarabel solve",
            "iters",
            "f rmse",
            "ω rmse"
        );
        for r in &mpc_rows {
            let _ = writeln!(
                out,
                "{:<16} {:>4} {:<9} {:>3} {:>8.0} / {:>7.0} {:>9.0} {:>7.0} / {:>6.0} {:>7.0} / {:>6.0} {:>8.0} / {:>7.0} {:>6.1} {:>7.3} {:>7.4}",
                r.chain, r.horizon, r.blocking, r.intervals, r.step_us_p50, r.step_us_p99,
                r.step_us_max, r.linearise_us_p50, r.linearise_us_p99, r.update_us_p50,
                r.update_us_p99, r.solve_us_p50, r.solve_us_p99, r.iterations_mean, r.f_rmse,
                r.omega_rmse
            );
        }
    }
    Ok(out)
}
