//! What the loopback tests share: the controller, free ports, the motion
//! computer that collects setpoints, the limits check, and a harness that
//! runs `serve` while a client sends.
// Each test file uses a part of this module.
#![allow(dead_code)]

use std::net::{SocketAddr, UdpSocket};
use std::sync::atomic::AtomicBool;
use std::sync::Mutex;
use std::time::Duration;

use kinematics_gen::{Preset, Variant};
use live::{serve, ServeReport, ServeSettings, Setpoint};
use mpc::{Chain, Mpc, Preview, Previewed, Settings};

pub const G: f64 = 9.81;
pub const REST: [f64; 6] = [0.0, 0.0, G, 0.0, 0.0, 0.0];

pub fn controller(dt: f64) -> Previewed<Mpc<&'static (dyn Chain + Sync)>> {
    controller_on(Preset::Hexapod, dt)
}

pub fn controller_on(preset: Preset, dt: f64) -> Previewed<Mpc<&'static (dyn Chain + Sync)>> {
    let chain = presets::chain(preset.name(), Variant::Exact.name()).expect("a generated preset");
    let settings = Settings::builder().dt(dt).horizon(20).build().unwrap();
    Previewed::new(Mpc::new(chain, settings).unwrap(), Preview::Hold, REST, 20).unwrap()
}

/// A free local UDP port (bound and released; the OS does not hand it out
/// again at once).
pub fn free_port() -> SocketAddr {
    UdpSocket::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
}

/// Collects the setpoints sent to `socket` until `done`.
pub fn receive(socket: UdpSocket, done: &AtomicBool) -> Vec<Setpoint> {
    socket
        .set_read_timeout(Some(Duration::from_millis(50)))
        .unwrap();
    let mut buf = [0u8; 1024];
    let mut got = Vec::new();
    while !done.load(std::sync::atomic::Ordering::Relaxed) {
        if let Ok((len, _)) = socket.recv_from(&mut buf) {
            got.push(Setpoint::decode(&buf[..len]).unwrap());
        }
    }
    got
}

pub fn assert_within_limits(chain: &dyn Chain, setpoints: &[Setpoint]) {
    let l = chain.limits();
    for p in setpoints {
        for i in 0..chain.dof() {
            let (q, qd) = (p.state.q()[i], p.state.qd()[i]);
            assert!(
                q >= l.q_min[i] && q <= l.q_max[i],
                "tick {} dof {i}",
                p.sequence
            );
            assert!(qd >= l.qd_min[i] && qd <= l.qd_max[i]);
            assert!(p.qdd[i] >= l.qdd_min[i] && p.qdd[i] <= l.qdd_max[i]);
        }
    }
}

/// What a harnessed run gave: the report, the reference and setpoint of
/// every cueing tick, and every setpoint the motion computer received.
pub struct Run {
    /// The server's report.
    pub report: ServeReport,
    /// Reference and setpoint of each cueing tick, in order.
    pub ticks: Vec<([f64; 6], Setpoint)>,
    /// Setpoints received on the wire.
    pub received: Vec<Setpoint>,
}

impl Run {
    /// The references in tick order with repeats removed (rest before the
    /// first sample dropped): with packets at least two ticks apart, each
    /// used packet once.
    pub fn distinct_references(&self) -> Vec<[f64; 6]> {
        let mut out: Vec<[f64; 6]> = Vec::new();
        for (r, _) in &self.ticks {
            if *r != REST && out.last() != Some(r) {
                out.push(*r);
            }
        }
        out
    }
}

/// Runs `serve` on the hexapod at `dt` with `settings(listen, commands)`
/// while `client(listen)` sends (it starts 125 ms in, mid-tick at 20 Hz);
/// the run's duration comes from the settings.
pub fn run(
    dt: f64,
    settings: impl FnOnce(SocketAddr, SocketAddr) -> ServeSettings,
    client: impl FnOnce(SocketAddr) + Send,
) -> Run {
    let (listen, commands) = (free_port(), free_port());
    let receiver = UdpSocket::bind(commands).unwrap();
    let (stop, done) = (AtomicBool::new(false), AtomicBool::new(false));
    let chain =
        presets::chain(Preset::Hexapod.name(), Variant::Exact.name()).expect("a generated preset");
    let settings = settings(listen, commands);
    let log = Mutex::new(Vec::new());
    let (report, received) = std::thread::scope(|s| {
        let rx = s.spawn(|| receive(receiver, &done));
        let server = s.spawn(|| {
            let mut c = controller(dt);
            let r = serve(&settings, chain, G, &mut c, &stop, &mut |t| {
                log.lock().unwrap().push((*t.reference, *t.setpoint));
            });
            std::thread::sleep(Duration::from_millis(200));
            done.store(true, std::sync::atomic::Ordering::Relaxed);
            r
        });
        std::thread::sleep(Duration::from_millis(125));
        client(listen);
        (server.join().unwrap().unwrap(), rx.join().unwrap())
    });
    assert_within_limits(chain, &received);
    Run {
        report,
        ticks: log.into_inner().unwrap(),
        received,
    }
}
