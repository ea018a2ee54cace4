//! What the tests of `cuegen serve` and `cuegen replay` share: running the
//! binary, free ports, the motion computer that collects setpoints, the
//! summary, and the check of the setpoints against the limits.
// Each test file uses a part of this module.
#![allow(dead_code)]

use std::net::{SocketAddr, UdpSocket};
use std::process::{Child, Command, Stdio};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::thread;
use std::time::Duration;

use kinematics_gen::{Preset, Variant};
use live::Setpoint;

pub fn cuegen(args: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_cuegen"));
    c.args(args).stdout(Stdio::piped()).stderr(Stdio::piped());
    c
}

/// A port that is free now (bound and released).
pub fn free_port() -> SocketAddr {
    UdpSocket::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
}

/// The motion computer: every setpoint received until `done`.
pub fn motion_computer(
    socket: UdpSocket,
    done: Arc<AtomicBool>,
) -> thread::JoinHandle<Vec<Setpoint>> {
    socket
        .set_read_timeout(Some(Duration::from_millis(50)))
        .unwrap();
    thread::spawn(move || {
        let mut buf = [0u8; 2048];
        let mut got = Vec::new();
        while !done.load(Ordering::Relaxed) {
            if let Ok(n) = socket.recv(&mut buf) {
                got.push(Setpoint::decode(&buf[..n]).expect("a well-formed setpoint"));
            }
        }
        got
    })
}

pub fn summary(child: Child) -> serde_json::Value {
    let out = child.wait_with_output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("one JSON object on stdout")
}

/// Every setpoint inside the chain's position, velocity and acceleration
/// limits, the
/// last at neutral (and a parking setpoint, if `served` parked for some
/// ticks).
pub fn assert_inside_and_parked(setpoints: &[Setpoint], served: &serde_json::Value) {
    let chain =
        presets::chain(Preset::Hexapod.name(), Variant::Exact.name()).expect("a generated preset");
    let l = chain.limits();
    assert!(setpoints.len() > 10, "{} setpoints", setpoints.len());
    for s in setpoints {
        for i in 0..chain.dof() {
            let (q, qd) = (s.state.q()[i], s.state.qd()[i]);
            assert!(q >= l.q_min[i] - 1e-9 && q <= l.q_max[i] + 1e-9, "q {q}");
            assert!(
                qd >= l.qd_min[i] - 1e-9 && qd <= l.qd_max[i] + 1e-9,
                "qd {qd}"
            );
            let qdd = s.qdd[i];
            assert!(
                qdd >= l.qdd_min[i] - 1e-9 && qdd <= l.qdd_max[i] + 1e-9,
                "qdd {qdd}"
            );
        }
    }
    let last = setpoints.last().unwrap();
    for i in 0..chain.dof() {
        let span = l.q_max[i] - l.q_min[i];
        assert!(
            last.state.q()[i].abs() < 0.3 * span,
            "not parked: {:?}",
            last.state.q()
        );
    }
    if served["parking_ticks"].as_u64().unwrap() > 0 {
        assert_eq!(last.status, live::STATUS_PARKING);
    }
}
