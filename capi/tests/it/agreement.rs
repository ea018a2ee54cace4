//! The C functions give what the Rust API gives, bit for bit: chain
//! outputs and the dense Jacobian for every preset, and the MPC's
//! commands over a closed loop.

use std::ffi::CString;
use std::ptr::null_mut;

use cuegen_capi::*;
use kinematics_gen::{Preset, Variant};
use mpc::{Mpc, Settings, State};

fn open(name: &str) -> *mut OpenChain {
    let name = CString::new(name).unwrap();
    let mut chain = null_mut();
    assert_eq!(unsafe { cuegen_chain_open(name.as_ptr(), &mut chain) }, 0);
    chain
}

#[test]
fn eval_matches_the_generated_chain() {
    for &preset in Preset::ALL {
        let chain = open(preset.name());
        let direct =
            presets::chain(preset.name(), Variant::Exact.name()).expect("a generated preset");
        let n = direct.dof();
        assert_eq!(unsafe { cuegen_chain_dof(chain) }, n);
        let q: Vec<f64> = (0..n).map(|i| 0.01 * (i as f64 + 1.0)).collect();
        let qd: Vec<f64> = (0..n).map(|i| -0.02 * i as f64).collect();
        let qdd: Vec<f64> = (0..n).map(|i| 0.3 - 0.05 * i as f64).collect();
        let (mut y, mut jac) = ([0.0; 6], vec![f64::NAN; 18 * n]);
        let rc = unsafe {
            cuegen_chain_eval(
                chain,
                q.as_ptr(),
                qd.as_ptr(),
                qdd.as_ptr(),
                y.as_mut_ptr(),
                jac.as_mut_ptr(),
            )
        };
        assert_eq!(rc, 0);
        let (mut y_direct, mut values) = ([0.0; 6], vec![0.0; direct.jacobian_rows().len()]);
        direct.eval_with_jacobian(&q, &qd, &qdd, &mut y_direct, &mut values);
        assert_eq!(y, y_direct, "{preset}");
        let mut dense = vec![0.0; 18 * n];
        for ((&r, &c), &v) in direct
            .jacobian_rows()
            .iter()
            .zip(direct.jacobian_cols())
            .zip(&values)
        {
            dense[r * 3 * n + c] = v;
        }
        assert_eq!(jac, dense, "{preset}");
        for (i, name) in direct.dof_names().iter().enumerate() {
            let c = unsafe { std::ffi::CStr::from_ptr(cuegen_chain_dof_name(chain, i)) };
            assert_eq!(c.to_str().unwrap(), *name);
        }
        let mut q_max = vec![0.0; n];
        let nul = null_mut();
        assert_eq!(
            unsafe { cuegen_chain_limits(chain, nul, q_max.as_mut_ptr(), nul, nul, nul, nul) },
            0
        );
        assert_eq!(q_max, direct.limits().q_max);
        unsafe { cuegen_chain_free(chain) };
    }
}

#[test]
fn mpc_steps_match_the_rust_mpc() {
    let preset = Preset::SapphireSpace;
    let chain = open(preset.name());
    let toml = CString::new("[mpc]\nhorizon = 20\n").unwrap();
    let mut c_mpc = null_mut();
    assert_eq!(
        unsafe { cuegen_mpc_new(chain, toml.as_ptr(), &mut c_mpc) },
        0
    );
    // The MPC owns a copy: the chain may go first.
    unsafe { cuegen_chain_free(chain) };
    let direct_chain =
        presets::chain(preset.name(), Variant::Exact.name()).expect("a generated preset");
    let n = direct_chain.dof();
    let mut direct = Mpc::new(
        direct_chain,
        Settings::builder().horizon(20).build().unwrap(),
    )
    .unwrap();
    let dt = unsafe { cuegen_mpc_dt(c_mpc) };
    let (mut q, mut qd) = (vec![0.0; n], vec![0.0; n]);
    for k in 0..40 {
        let window: Vec<[f64; 6]> = (0..20)
            .map(|j| {
                let t = (k + j) as f64 * dt;
                [
                    -3.0 * (t > 0.5) as u8 as f64,
                    (2.0 * t).sin(),
                    9.81,
                    0.0,
                    0.0,
                    0.1,
                ]
            })
            .collect();
        let mut cmd = Command::default();
        let rc = unsafe {
            cuegen_mpc_step(
                c_mpc,
                q.as_ptr(),
                qd.as_ptr(),
                window.as_ptr().cast(),
                &mut cmd,
            )
        };
        assert_eq!(rc, 0);
        let state = State::new(&q, &qd).unwrap();
        let expected = direct.step(&state, &window);
        assert_eq!(&cmd.qdd[..n], expected.qdd(), "step {k}");
        assert!(cmd.qdd[n..].iter().all(|&u| u == 0.0));
        // The next state is the one rule's, State::advanced.
        let next = state.advanced(expected.qdd(), dt).unwrap();
        (q, qd) = (next.q().to_vec(), next.qd().to_vec());
        assert_eq!(&cmd.q_next[..n], &q[..]);
        assert_eq!(&cmd.qd_next[..n], &qd[..]);
    }
    unsafe { cuegen_mpc_free(c_mpc) };
}

/// The fallback reason codes are defined once (mpc::FallbackReason::code):
/// the C library's `cuegen_fallback` and the live command packets give
/// every reason the same number, and no two reasons share one.
#[test]
fn fallback_codes_agree_with_the_live_packets() {
    use mpc::{FallbackAction, FallbackReason, QpFailure, Status};
    let reasons = [
        FallbackReason::SolverFailed(QpFailure::Numerical),
        FallbackReason::DeadlineMiss,
        FallbackReason::NonFiniteReference { sample: 3 },
        FallbackReason::EmptyReference,
        FallbackReason::StateDimension {
            expected: 6,
            got: 5,
        },
        FallbackReason::UnsafeCommand,
    ];
    let mut seen = Vec::new();
    for reason in reasons {
        let code = FallbackCode::of(&reason);
        assert_ne!(code, FallbackCode::Other, "{reason:?}");
        assert_eq!(code as i32, i32::from(reason.code()), "{reason:?}");
        let status = Status::Fallback {
            reason,
            action: FallbackAction::Brake,
        };
        assert_eq!(live::fallback_code(status), reason.code(), "{reason:?}");
        assert!(!seen.contains(&reason.code()), "{reason:?}");
        seen.push(reason.code());
    }
    assert_eq!(
        live::fallback_code(Status::Solved),
        FallbackCode::None as u16
    );
}
