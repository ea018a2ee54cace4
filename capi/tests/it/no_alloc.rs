//! `cuegen_chain_eval` allocates nothing; `cuegen_mpc_step` allocates
//! nothing after `cuegen_mpc_new`, on success and on every error path,
//! with the default (Riccati) solver; with `solver = "clarabel"` a solved
//! step makes exactly the one allocation Clarabel's `solve` makes (its
//! timer map, `mpc/tests/it/no_alloc.rs`), a step that solves nothing
//! makes none.

use std::ffi::CString;
use std::ptr::{null, null_mut};

use cuegen_capi::*;
use testkit::allocations;

#[global_allocator]
static ALLOCATOR: testkit::CountingAllocator = testkit::CountingAllocator;

#[test]
fn eval_and_step_allocate_nothing() {
    assert_eq!(
        allocations(|| std::hint::black_box(vec![1u8; 8])).0,
        1,
        "the counter counts"
    );
    // The default solver: nothing from the first step on.
    eval_and_step(None, 0);
    // Clarabel's one allocation per solve (after the first, which also
    // grows its root timer map).
    eval_and_step(Some("[mpc]\nsolver = \"clarabel\"\n"), 1);
}

/// Evaluates the chain and steps the MPC of settings `mpc_toml` in closed
/// loop: `per_solve` allocations in every solved step after the first,
/// none on the error paths.
fn eval_and_step(mpc_toml: Option<&str>, per_solve: usize) {
    let name = CString::new("sapphire-space").unwrap();
    let text = mpc_toml.map(|t| CString::new(t).unwrap());
    let (mut chain, mut mpc) = (null_mut(), null_mut());
    unsafe {
        assert_eq!(cuegen_chain_open(name.as_ptr(), &mut chain), 0);
        let text = text.as_ref().map_or(null(), |t| t.as_ptr());
        assert_eq!(cuegen_mpc_new(chain, text, &mut mpc), 0);
    }
    let n = unsafe { cuegen_chain_dof(chain) };
    let horizon = unsafe { cuegen_mpc_horizon(mpc) };
    let (q, qd, qdd) = (vec![0.01; n], vec![0.02; n], vec![0.1; n]);
    let (mut y, mut jac) = ([0.0; 6], vec![0.0; 18 * n]);
    let (count, rc) = allocations(|| unsafe {
        cuegen_chain_eval(
            chain,
            q.as_ptr(),
            qd.as_ptr(),
            qdd.as_ptr(),
            y.as_mut_ptr(),
            jac.as_mut_ptr(),
        )
    });
    assert_eq!((count, rc), (0, 0));
    let mut window: Vec<[f64; 6]> = (0..horizon)
        .map(|k| [-2.0, 0.5 * (0.2 * k as f64).sin(), 9.81, 0.0, 0.0, 0.05])
        .collect();
    let (mut q, mut qd) = (vec![0.0; n], vec![0.0; n]);
    let mut cmd = Command::default();
    let step = |q: &[f64], qd: &[f64], window: &[[f64; 6]], cmd: &mut Command| {
        allocations(|| unsafe {
            cuegen_mpc_step(mpc, q.as_ptr(), qd.as_ptr(), window.as_ptr().cast(), cmd)
        })
    };
    for k in 0..10 {
        let (count, rc) = step(&q, &qd, &window, &mut cmd);
        assert_eq!(rc, 0);
        assert_eq!(cmd.status, StatusCode::Solved as i32);
        if k > 0 || per_solve == 0 {
            assert_eq!(count, per_solve, "{mpc_toml:?} step {k}");
        }
        q.copy_from_slice(&cmd.q_next[..n]);
        qd.copy_from_slice(&cmd.qd_next[..n]);
    }
    // Error paths: a NaN state, a NULL argument, a NaN reference (which
    // falls back without a solve): nothing allocated, messages included.
    let mut bad = q.clone();
    bad[0] = f64::NAN;
    assert_eq!(
        step(&bad, &qd, &window, &mut cmd),
        (0, ErrorCode::NonFinite as i32)
    );
    assert_eq!(
        allocations(|| unsafe {
            cuegen_mpc_step(mpc, null(), qd.as_ptr(), window.as_ptr().cast(), &mut cmd)
        }),
        (0, ErrorCode::NullPointer as i32)
    );
    window[3][1] = f64::NAN;
    assert_eq!(
        step(&q, &qd, &window, &mut cmd),
        (0, ErrorCode::NonFinite as i32)
    );
    assert_eq!(cmd.status, StatusCode::Fallback as i32);
    unsafe {
        cuegen_mpc_free(mpc);
        cuegen_chain_free(chain);
    }
}
