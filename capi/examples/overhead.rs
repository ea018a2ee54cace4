//! Overhead of the C door against the Rust call, in one run: ns per chain
//! evaluation (`cuegen_chain_eval`, dense Jacobian, against the generated
//! chain's sparse `eval_with_jacobian`) and µs per MPC step
//! (`cuegen_mpc_step` against `mpc::Mpc::step`) on the same closed loop.
//! Prints one JSON object; `python/bench/overhead.py` runs it beside the
//! Python door. `cargo run --release -p cuegen-capi --example overhead [PRESET]`.

use std::ffi::CString;
use std::hint::black_box;
use std::ptr::{null, null_mut};
use std::time::Instant;

use cuegen_capi::*;
use kinematics_gen::{Preset, Variant};
use mpc::{Mpc, Settings, State};

/// Median of `rounds` timings of `calls` calls of `f`, ns per call.
fn ns_per_call(rounds: usize, calls: usize, mut f: impl FnMut()) -> f64 {
    let mut t: Vec<f64> = (0..rounds)
        .map(|_| {
            let start = Instant::now();
            for _ in 0..calls {
                f();
            }
            start.elapsed().as_nanos() as f64 / calls as f64
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[rounds / 2]
}

/// The braking window of step `k`: rest plus a 4 m/s² deceleration from
/// 0.5 s on, and a slow yaw (so that every DoF works).
fn window(k: usize, horizon: usize, dt: f64, rest: [f64; 6]) -> Vec<[f64; 6]> {
    (0..horizon)
        .map(|j| {
            let t = (k + j) as f64 * dt;
            let mut r = rest;
            r[0] -= 4.0 * ((t - 0.5) / 0.5).clamp(0.0, 1.0);
            r[5] += 0.1 * (0.5 * t).sin();
            r
        })
        .collect()
}

fn main() {
    // The preset: the first argument, `hexapod` by default.
    let preset: Preset = std::env::args()
        .nth(1)
        .map_or(Ok(Preset::Hexapod), |p| p.parse())
        .expect("a preset name");
    let direct = presets::chain(preset.name(), Variant::Exact.name()).expect("a generated preset");
    let n = direct.dof();
    let name = CString::new(preset.name()).unwrap();
    let mut chain = null_mut();
    assert_eq!(unsafe { cuegen_chain_open(name.as_ptr(), &mut chain) }, 0);
    let q: Vec<f64> = (0..n).map(|i| 0.01 * (i as f64 + 1.0)).collect();
    let qd = vec![0.02; n];
    let qdd = vec![0.1; n];
    let (mut y, mut sparse, mut dense) = (
        [0.0; 6],
        vec![0.0; direct.jacobian_rows().len()],
        vec![0.0; 18 * n],
    );
    let (rounds, calls) = (21, 200_000);
    let rust_eval = ns_per_call(rounds, calls, || {
        direct.eval_with_jacobian(
            black_box(&q),
            black_box(&qd),
            black_box(&qdd),
            &mut y,
            &mut sparse,
        );
        black_box((&y, &sparse));
    });
    let c_eval = ns_per_call(rounds, calls, || {
        let rc = unsafe {
            cuegen_chain_eval(
                chain,
                black_box(q.as_ptr()),
                qd.as_ptr(),
                qdd.as_ptr(),
                y.as_mut_ptr(),
                dense.as_mut_ptr(),
            )
        };
        black_box((rc, &y, &dense));
    });
    let c_eval_y = ns_per_call(rounds, calls, || {
        let rc = unsafe {
            cuegen_chain_eval(
                chain,
                black_box(q.as_ptr()),
                qd.as_ptr(),
                qdd.as_ptr(),
                y.as_mut_ptr(),
                null_mut(),
            )
        };
        black_box((rc, &y));
    });
    let rust_eval_y = ns_per_call(rounds, calls, || {
        direct.eval(black_box(&q), black_box(&qd), black_box(&qdd), &mut y);
        black_box(&y);
    });

    // The same closed loop through both doors: identical commands, so
    // identical QPs; the median step time of each.
    let mut c_mpc = null_mut();
    assert_eq!(unsafe { cuegen_mpc_new(chain, null(), &mut c_mpc) }, 0);
    let mut rust_mpc = Mpc::new(direct, Settings::default()).unwrap();
    let (dt, horizon) = (unsafe { cuegen_mpc_dt(c_mpc) }, unsafe {
        cuegen_mpc_horizon(c_mpc)
    });
    let mut rest = [0.0; 6];
    direct.eval(&vec![0.0; n], &vec![0.0; n], &vec![0.0; n], &mut rest);
    let steps = 200;
    let windows: Vec<Vec<[f64; 6]>> = (0..steps).map(|k| window(k, horizon, dt, rest)).collect();
    let (mut rust_times, mut c_times) = (Vec::new(), Vec::new());
    let (mut q, mut qd) = (vec![0.0; n], vec![0.0; n]);
    for w in &windows {
        let state = State::new(&q, &qd).unwrap();
        let start = Instant::now();
        let expected = rust_mpc.step(&state, w);
        rust_times.push(start.elapsed().as_secs_f64() * 1e6);
        let mut cmd = Command::default();
        let start = Instant::now();
        let rc =
            unsafe { cuegen_mpc_step(c_mpc, q.as_ptr(), qd.as_ptr(), w.as_ptr().cast(), &mut cmd) };
        c_times.push(start.elapsed().as_secs_f64() * 1e6);
        assert_eq!(rc, 0);
        assert_eq!(&cmd.qdd[..n], expected.qdd(), "the doors agree");
        q.copy_from_slice(&cmd.q_next[..n]);
        qd.copy_from_slice(&cmd.qd_next[..n]);
    }
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    println!(
        "{{\"preset\":\"{}\",\"dof\":{n},\"nonzeros\":{},\"rust_eval_jacobian_ns\":{rust_eval:.1},\"c_eval_jacobian_ns\":{c_eval:.1},\
\"rust_eval_ns\":{rust_eval_y:.1},\"c_eval_ns\":{c_eval_y:.1},\"steps\":{steps},\"horizon\":{horizon},\
\"rust_step_us_p50\":{:.1},\"c_step_us_p50\":{:.1}}}",
        preset.name(),
        sparse.len(),
        median(&mut rust_times),
        median(&mut c_times)
    );
    unsafe {
        cuegen_mpc_free(c_mpc);
        cuegen_chain_free(chain);
    }
}
