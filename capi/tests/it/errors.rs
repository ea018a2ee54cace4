//! Every error path of the C functions returns its code and a message,
//! never a crash: NULL pointers, unknown presets, missing and invalid
//! configuration files, invalid `[mpc]` tables, NaN inputs.

use std::ffi::{c_char, CStr, CString};
use std::ptr::{null, null_mut};

use cuegen_capi::*;

const NONE: i32 = ErrorCode::None as i32;

fn last_error() -> String {
    unsafe { CStr::from_ptr(cuegen_last_error()) }
        .to_str()
        .unwrap()
        .to_owned()
}

fn open(name: &str) -> (i32, *mut OpenChain) {
    let name = CString::new(name).unwrap();
    let mut chain = null_mut();
    let rc = unsafe { cuegen_chain_open(name.as_ptr(), &mut chain) };
    (rc, chain)
}

fn hexapod() -> *mut OpenChain {
    let (rc, chain) = open("hexapod");
    assert_eq!(rc, NONE, "{}", last_error());
    chain
}

fn new_mpc(chain: *const OpenChain, toml: Option<&str>) -> (i32, *mut OpenMpc) {
    let toml = toml.map(|t| CString::new(t).unwrap());
    let mut mpc = null_mut();
    let ptr = toml.as_ref().map_or(null(), |t| t.as_ptr());
    let rc = unsafe { cuegen_mpc_new(chain, ptr, &mut mpc) };
    (rc, mpc)
}

/// A file in a fresh temporary directory.
fn temp_file(name: &str, text: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("cuegen-capi-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn null_pointers_give_null_pointer_and_name_the_argument() {
    let code = ErrorCode::NullPointer as i32;
    let chain = hexapod();
    let mut out = null_mut();
    assert_eq!(unsafe { cuegen_chain_open(null(), &mut out) }, code);
    assert!(last_error().contains("preset_or_config_path"));
    let name = CString::new("hexapod").unwrap();
    assert_eq!(
        unsafe { cuegen_chain_open(name.as_ptr(), null_mut()) },
        code
    );
    assert!(last_error().contains("`out`"));
    let z = [0.0; 6];
    let mut y = [0.0; 6];
    let eval = |c, q: *const f64, y: *mut f64| unsafe {
        cuegen_chain_eval(c, q, z.as_ptr(), z.as_ptr(), y, null_mut())
    };
    assert_eq!(eval(null(), z.as_ptr(), y.as_mut_ptr()), code);
    assert!(last_error().contains("`chain`"));
    assert_eq!(eval(chain, null(), y.as_mut_ptr()), code);
    assert!(last_error().contains("`q`"));
    assert_eq!(eval(chain, z.as_ptr(), null_mut()), code);
    assert!(last_error().contains("`y`"));
    assert_eq!(unsafe { cuegen_chain_dof(null()) }, 0);
    assert!(unsafe { cuegen_chain_dof_name(null(), 0) }.is_null());
    assert!(unsafe { cuegen_chain_dof_name(chain, 6) }.is_null());
    assert_eq!(
        unsafe {
            cuegen_chain_limits(
                null(),
                null_mut(),
                null_mut(),
                null_mut(),
                null_mut(),
                null_mut(),
                null_mut(),
            )
        },
        code
    );
    assert_eq!(new_mpc(null(), None).0, code);
    assert_eq!(unsafe { cuegen_mpc_new(chain, null(), null_mut()) }, code);
    assert_eq!(unsafe { cuegen_mpc_horizon(null()) }, 0);
    assert!(unsafe { cuegen_mpc_dt(null()) }.is_nan());
    let (rc, mpc) = new_mpc(chain, Some("[mpc]\nhorizon = 10\n"));
    assert_eq!(rc, NONE, "{}", last_error());
    let reference = [[0.0, 0.0, 9.81, 0.0, 0.0, 0.0]; 10];
    let r = reference.as_ptr().cast::<f64>();
    let mut cmd = Command::default();
    let step = |m, q, r, out| unsafe { cuegen_mpc_step(m, q, z.as_ptr(), r, out) };
    assert_eq!(step(null_mut(), z.as_ptr(), r, &mut cmd), code);
    assert_eq!(step(mpc, null(), r, &mut cmd), code);
    assert_eq!(step(mpc, z.as_ptr(), null(), &mut cmd), code);
    assert!(last_error().contains("`reference`"));
    assert_eq!(step(mpc, z.as_ptr(), r, null_mut()), code);
    assert_eq!(step(mpc, z.as_ptr(), r, &mut cmd), NONE);
    unsafe {
        cuegen_mpc_free(null_mut());
        cuegen_chain_free(null_mut());
        cuegen_mpc_free(mpc);
        cuegen_chain_free(chain);
    }
}

#[test]
fn unknown_presets_and_missing_files_give_unknown_chain() {
    let code = ErrorCode::UnknownChain as i32;
    let (rc, chain) = open("sapphire");
    assert_eq!(rc, code);
    assert!(chain.is_null());
    let e = last_error();
    assert!(e.starts_with("unknown preset `sapphire`"), "{e}");
    assert!(
        e.contains("sapphire-space") && e.contains("configuration file"),
        "{e}"
    );
    assert_eq!(open("no/such/sim.toml").0, code);
    assert!(
        last_error().starts_with("no/such/sim.toml: "),
        "{}",
        last_error()
    );
    assert_eq!(open("").0, code);
    let bytes = [0xffu8, 0];
    let mut out = null_mut();
    let rc = unsafe { cuegen_chain_open(bytes.as_ptr().cast::<c_char>(), &mut out) };
    assert_eq!(rc, ErrorCode::InvalidUtf8 as i32);
}

#[test]
fn invalid_configuration_files_give_config_with_file_line_and_field() {
    let code = ErrorCode::Config as i32;
    let text = include_str!("../../../kinematics-gen/configs/hexapod.toml");
    // A limit of the wrong sign, at line 17 of the file.
    let original = "phi = { position = 20.0,";
    assert_eq!(
        text.lines().nth(16).map(|l| l.starts_with(original)),
        Some(true)
    );
    let bad = text.replace(original, "phi = { position = -20.0,");
    let path = temp_file("bad-limits.toml", &bad);
    let (rc, chain) = open(path.to_str().unwrap());
    assert_eq!(rc, code, "{}", last_error());
    assert!(chain.is_null());
    let e = last_error();
    assert!(e.starts_with(&format!("{}:17:", path.display())), "{e}");
    assert!(e.contains("phi"), "{e}");
    let path = temp_file("syntax.toml", "name = \"x\"\nstages = [\n");
    assert_eq!(open(path.to_str().unwrap()).0, code);
    assert!(last_error().contains("syntax.toml:"), "{}", last_error());
    // The file's own [mpc] table is checked at open.
    let path = temp_file("bad-mpc.toml", &format!("{text}\n[mpc]\ndt = -1.0\n"));
    assert_eq!(open(path.to_str().unwrap()).0, code);
    assert!(last_error().contains("mpc.dt"), "{}", last_error());
    // A good file opens through the tape interpreter.
    let path = temp_file("good.toml", text);
    let (rc, chain) = open(path.to_str().unwrap());
    assert_eq!(rc, NONE, "{}", last_error());
    assert_eq!(unsafe { cuegen_chain_dof(chain) }, 6);
    unsafe { cuegen_chain_free(chain) };
}

#[test]
fn invalid_mpc_tables_give_config_with_line_and_field() {
    let chain = hexapod();
    let code = ErrorCode::Config as i32;
    for (toml, expected) in [
        ("[mpc]\nhorizon = 0\n", "mpc_toml:2:11: mpc.horizon:"),
        ("[mpc]\n\ndt = \"fast\"\n", "mpc_toml:3:"),
        ("[mpc]\nhorizn = 20\n", "mpc_toml:2:"),
        ("[mpc\nhorizon = 20\n", "mpc_toml:1:"),
        (
            "[mpc]\n[mpc.weights]\ninput = -1\n",
            "mpc_toml:3:9: mpc.weights.input",
        ),
        ("horizon = 20\n", "no [mpc] table"),
    ] {
        let (rc, mpc) = new_mpc(chain, Some(toml));
        assert_eq!(rc, code, "{toml}");
        assert!(mpc.is_null());
        assert!(last_error().contains(expected), "{toml}: {}", last_error());
    }
    // An empty text is the defaults; the chain's settings for NULL.
    for toml in [Some(""), None] {
        let (rc, mpc) = new_mpc(chain, toml);
        assert_eq!(rc, NONE, "{}", last_error());
        assert_eq!(unsafe { cuegen_mpc_horizon(mpc) }, 40);
        assert_eq!(unsafe { cuegen_mpc_dt(mpc) }, 0.05);
        unsafe { cuegen_mpc_free(mpc) };
    }
    unsafe { cuegen_chain_free(chain) };
}

#[test]
fn non_finite_inputs_give_non_finite() {
    let code = ErrorCode::NonFinite as i32;
    let chain = hexapod();
    let (z, mut q) = ([0.0; 6], [0.0; 6]);
    q[4] = f64::NAN;
    let mut y = [0.0; 6];
    let mut jac = [0.0; 6 * 18];
    let rc = unsafe {
        cuegen_chain_eval(
            chain,
            q.as_ptr(),
            z.as_ptr(),
            z.as_ptr(),
            y.as_mut_ptr(),
            jac.as_mut_ptr(),
        )
    };
    assert_eq!(rc, code);
    assert_eq!(last_error(), "`q[4]` = NaN is not finite");
    let mut qdd = [0.0; 6];
    qdd[0] = f64::INFINITY;
    let rc = unsafe {
        cuegen_chain_eval(
            chain,
            z.as_ptr(),
            z.as_ptr(),
            qdd.as_ptr(),
            y.as_mut_ptr(),
            null_mut(),
        )
    };
    assert_eq!(rc, code);
    assert!(
        last_error().starts_with("`qdd[0]` = inf"),
        "{}",
        last_error()
    );

    let (_, mpc) = new_mpc(chain, Some("[mpc]\nhorizon = 10\n"));
    let mut reference = [[0.0, 0.0, 9.81, 0.0, 0.0, 0.0]; 10];
    let mut cmd = Command {
        status: -1,
        ..Command::default()
    };
    let step = |q: &[f64; 6], r: &[[f64; 6]; 10], out: &mut Command| unsafe {
        cuegen_mpc_step(mpc, q.as_ptr(), z.as_ptr(), r.as_ptr().cast(), out)
    };
    assert_eq!(step(&q, &reference, &mut cmd), code);
    assert_eq!(cmd.status, -1, "out untouched on a bad state");
    reference[7][3] = f64::NAN;
    assert_eq!(step(&z, &reference, &mut cmd), code);
    let e = last_error();
    assert!(
        e.starts_with("`reference[7][3]` = NaN is not finite"),
        "{e}"
    );
    // The safe fallback command was written: braking from rest is zero.
    assert_eq!(cmd.status, StatusCode::Fallback as i32);
    assert_eq!(cmd.fallback, FallbackCode::NonFiniteReference as i32);
    assert!(cmd.qdd.iter().all(|u| u.is_finite()));
    reference[7][3] = 0.0;
    reference[0][0] = 1.0;
    assert_eq!(step(&z, &reference, &mut cmd), NONE, "{}", last_error());
    assert_eq!(cmd.status, StatusCode::Solved as i32);
    assert_eq!(cmd.fallback, FallbackCode::None as i32);
    unsafe {
        cuegen_mpc_free(mpc);
        cuegen_chain_free(chain);
    }
}

/// The last error is per thread: a failure on another thread leaves
/// this thread's message alone.
#[test]
fn last_error_is_thread_local() {
    assert_eq!(open("nope-1").0, ErrorCode::UnknownChain as i32);
    std::thread::spawn(|| {
        assert_eq!(last_error(), "", "a new thread has no error");
        assert_eq!(open("nope-2").0, ErrorCode::UnknownChain as i32);
    })
    .join()
    .unwrap();
    assert!(last_error().contains("nope-1"), "{}", last_error());
}

/// The safe layer checks every length (the Python package relies on it).
#[test]
fn safe_layer_rejects_wrong_lengths() {
    let chain = OpenChain::open("hexapod").unwrap();
    let mut y = [0.0; 6];
    let e = chain
        .eval(&[0.0; 5], &[0.0; 6], &[0.0; 6], &mut y, None)
        .unwrap_err();
    assert_eq!(e.code(), ErrorCode::Dimension);
    assert_eq!(e.to_string(), "`q` has 5 entries, expected 6");
    let mut jac = [0.0; 10];
    let e = chain
        .eval(&[0.0; 6], &[0.0; 6], &[0.0; 6], &mut y, Some(&mut jac))
        .unwrap_err();
    assert_eq!(e.to_string(), "`jacobian` has 10 entries, expected 108");
    let mut mpc = OpenMpc::new(&chain, None, mpc::Mode::Rti).unwrap();
    let mut cmd = Command::default();
    let e = mpc
        .step(&[0.0; 6], &[0.0; 7], &[[0.0; 6]], &mut cmd)
        .unwrap_err();
    assert_eq!(e.code(), ErrorCode::Dimension);
    let e = mpc.step(&[0.0; 6], &[0.0; 6], &[], &mut cmd).unwrap_err();
    assert_eq!(e.to_string(), "`reference` has 0 entries, expected 40");
}
