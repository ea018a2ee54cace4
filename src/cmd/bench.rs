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

#[derive(Serialize)]
struct BenchJson {
    eval: Vec<EvalRow>,
}

/// Median and 99th percentile of `samples` (sorted in place).
pub fn median_p99(samples: &mut [f64]) -> (f64, f64) {
    samples.sort_by(f64::total_cmp);
    let at = |p: f64| samples[((samples.len() - 1) as f64 * p).round() as usize];
    (at(0.5), at(0.99))
}

/// Seeded states within the chain's limits: (q, qd, qdd) per state.
fn states(chain: &kinematics_gen::Chain) -> Vec<[Vec<f64>; 3]> {
    let mut s: u64 = 0x5eed;
    let mut unit = move || {
        s = s.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = s;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    };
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
        let text = serde_json::to_string(&BenchJson { eval: rows })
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
    Ok(out)
}
