//! `serve` and `replay` on 127.0.0.1, bounded in time: a replayed drive
//! gives the commands of the same controller fed the same samples offline,
//! and lost, duplicated, reordered and malformed packets and a silent
//! sender are counted and handled without leaving the limits.

use std::net::UdpSocket;
use std::sync::atomic::AtomicBool;
use std::sync::Mutex;
use std::time::Duration;

use kinematics_gen::{Preset, Variant};
use live::{replay, serve, Format, LiveError, ReplaySettings, Sample, ServeSettings};
use mpc::{integrate, MotionCueing, State};
use studies::Scenario;

use crate::common;

use common::{assert_within_limits, controller, controller_on, free_port, receive, G, REST};

/// The corner drive replayed at its own rate (20 Hz, 7 s): every sample
/// arrives, the server's commands are exactly those of the same
/// controller stepped offline on the samples each tick used, the
/// references are the drive's samples in order, and the platform parks.
#[test]
fn replayed_drive_matches_offline() {
    let dt = 0.05;
    let drive = Scenario::Corner.reference(dt).unwrap();
    let samples = drive.samples().to_vec();
    let (listen, commands) = (free_port(), free_port());
    let receiver = UdpSocket::bind(commands).unwrap();
    let (stop, done) = (AtomicBool::new(false), AtomicBool::new(false));
    let chain =
        presets::chain(Preset::Hexapod.name(), Variant::Exact.name()).expect("a generated preset");
    let log = Mutex::new(Vec::new());
    let (report, sent, received) = std::thread::scope(|s| {
        let rx = s.spawn(|| receive(receiver, &done));
        let server = s.spawn(|| {
            let settings = ServeSettings::new(listen, commands).with_duration(Some(
                Duration::from_secs_f64(samples.len() as f64 * dt + 0.5),
            ));
            let mut c = controller(dt);
            let r = serve(&settings, chain, G, &mut c, &stop, &mut |t| {
                log.lock().unwrap().push((*t.reference, *t.setpoint));
            });
            std::thread::sleep(Duration::from_millis(200));
            done.store(true, std::sync::atomic::Ordering::Relaxed);
            r
        });
        std::thread::sleep(Duration::from_millis(100));
        let to = ReplaySettings::new(listen, Format::Cuegen).with_gravity(G);
        let sent = replay(&samples, dt, &to, &stop).unwrap();
        (server.join().unwrap().unwrap(), sent, rx.join().unwrap())
    });
    assert_eq!(sent.sent, samples.len() as u64);
    assert_eq!(report.received, samples.len() as u64);
    assert_eq!(
        (
            report.dropped,
            report.duplicates,
            report.late,
            report.malformed
        ),
        (0, 0, 0, 0)
    );
    assert!(report.parked);
    let log = log.into_inner().unwrap();
    // The references are the drive's samples in order (or rest before the
    // first arrived).
    let mut at = 0;
    for (reference, _) in &log {
        if *reference != REST || at > 0 {
            let k = samples[at..]
                .iter()
                .position(|s| s == reference)
                .expect("a drive sample")
                + at;
            at = k;
        }
    }
    assert!(
        at + 2 >= samples.len(),
        "used up to sample {at} of {}",
        samples.len()
    );
    // Offline, the same controller on the same rows gives the same commands.
    let mut offline = controller(dt);
    let mut state = State::neutral(6).unwrap();
    for (reference, setpoint) in &log {
        assert_eq!(setpoint.state, state);
        let cmd = offline.step(&state, &[*reference]);
        assert_eq!(cmd.qdd(), &setpoint.qdd[..6], "tick {}", setpoint.sequence);
        let (mut q, mut qd) = ([0.0; 6], [0.0; 6]);
        for i in 0..6 {
            (q[i], qd[i]) = integrate(state.q()[i], state.qd()[i], cmd.qdd()[i], dt);
        }
        state = State::new(&q, &qd).unwrap();
    }
    assert!(
        received.len() as u64 >= report.ticks,
        "{} setpoints received",
        received.len()
    );
    assert_within_limits(chain, &received);
}

/// Injected faults: three samples, a duplicate, an older one, a gap of two,
/// a packet of the wrong size, one of the wrong magic and one with NaN;
/// then the sender goes silent, the reference fades to rest and the
/// platform parks, inside its limits throughout.
#[test]
fn faults_are_counted_and_silence_fades_to_neutral() {
    let dt = 0.05;
    let (listen, commands) = (free_port(), free_port());
    let receiver = UdpSocket::bind(commands).unwrap();
    let (stop, done) = (AtomicBool::new(false), AtomicBool::new(false));
    let chain =
        presets::chain(Preset::Hexapod.name(), Variant::Exact.name()).expect("a generated preset");
    let last_reference = Mutex::new([0.0; 6]);
    let (report, received) = std::thread::scope(|s| {
        let rx = s.spawn(|| receive(receiver, &done));
        let server = s.spawn(|| {
            let settings = ServeSettings::new(listen, commands)
                .with_duration(Some(Duration::from_secs(3)))
                .with_silence(Duration::from_millis(300))
                .with_fade(0.2);
            let mut c = controller(dt);
            let r = serve(&settings, chain, G, &mut c, &stop, &mut |t| {
                *last_reference.lock().unwrap() = *t.reference;
            });
            std::thread::sleep(Duration::from_millis(200));
            done.store(true, std::sync::atomic::Ordering::Relaxed);
            r
        });
        std::thread::sleep(Duration::from_millis(100));
        let sender = UdpSocket::bind("127.0.0.1:0").unwrap();
        let packet = |k: u32, fx: f64| {
            Sample {
                sequence: Some(k),
                time: k as f64 * dt,
                y: [fx, 0.0, G, 0.0, 0.0, 0.0],
            }
            .encode()
        };
        let mut nan = packet(6, 1.0);
        nan[16..24].copy_from_slice(&f64::NAN.to_le_bytes());
        let mut magic = packet(7, 1.0);
        magic[..4].copy_from_slice(b"XUE1");
        let faults: Vec<Vec<u8>> = vec![
            packet(0, 1.0).to_vec(),
            packet(1, 1.5).to_vec(),
            packet(2, 2.0).to_vec(),
            packet(2, 2.0).to_vec(),
            packet(1, 1.5).to_vec(),
            packet(5, 2.5).to_vec(),
            packet(8, 3.0)[..40].to_vec(),
            magic.to_vec(),
            nan.to_vec(),
        ];
        for p in &faults {
            sender.send_to(p, listen).unwrap();
            std::thread::sleep(Duration::from_millis(20));
        }
        (server.join().unwrap().unwrap(), rx.join().unwrap())
    });
    assert_eq!(report.received, 9);
    assert_eq!(report.used, 4);
    assert_eq!(report.duplicates, 1);
    assert_eq!(report.late, 1);
    assert_eq!(report.dropped, 2);
    assert_eq!(report.malformed, 3);
    // 3 s of ticks, then the fade: the last reference is rest to 1e-3.
    assert!(report.ticks >= 55, "{}", report.ticks);
    let last = *last_reference.lock().unwrap();
    assert!((last[0]).abs() < 1e-3, "{last:?}");
    assert!(report.parked);
    assert_within_limits(chain, &received);
}

/// Nobody listening for the setpoints does not block or stop the loop.
#[test]
fn absent_receiver_does_not_block() {
    let dt = 0.05;
    let chain =
        presets::chain(Preset::Hexapod.name(), Variant::Exact.name()).expect("a generated preset");
    let settings =
        ServeSettings::new(free_port(), free_port()).with_duration(Some(Duration::from_secs(1)));
    let mut c = controller(dt);
    let start = std::time::Instant::now();
    let report = serve(
        &settings,
        chain,
        G,
        &mut c,
        &AtomicBool::new(false),
        &mut |_| {},
    )
    .unwrap();
    assert_eq!(report.ticks, 20);
    assert!(start.elapsed() < Duration::from_secs(3));
    assert!(report.parked);
}

/// A 20 Hz controller with 100 Hz setpoints: five per tick, numbered and
/// timed every 10 ms, each the exact sample of its tick's constant
/// acceleration (so position and velocity run on continuously from one
/// tick to the next), with the leg lengths of a chain that has legs.
#[test]
fn setpoints_at_a_multiple_of_the_controller_rate() {
    let (dt, rate) = (0.05, 100.0);
    let (listen, commands) = (free_port(), free_port());
    let receiver = UdpSocket::bind(commands).unwrap();
    let (stop, done) = (AtomicBool::new(false), AtomicBool::new(false));
    let chain = presets::chain(Preset::MoogClass.name(), Variant::Exact.name())
        .expect("a generated preset");
    let (report, mut received) = std::thread::scope(|s| {
        let rx = s.spawn(|| receive(receiver, &done));
        let server = s.spawn(|| {
            let settings = ServeSettings::new(listen, commands)
                .with_duration(Some(Duration::from_secs(1)))
                .with_output_rate(Some(rate));
            let mut c = controller_on(Preset::MoogClass, dt);
            let r = serve(&settings, chain, G, &mut c, &stop, &mut |_| {});
            std::thread::sleep(Duration::from_millis(200));
            done.store(true, std::sync::atomic::Ordering::Relaxed);
            r
        });
        // Braking at 2 m/s² for the first half second.
        let sender = UdpSocket::bind("127.0.0.1:0").unwrap();
        for k in 0..10u32 {
            let sample = Sample {
                sequence: Some(k),
                time: k as f64 * dt,
                y: [-2.0, 0.0, G, 0.0, 0.0, 0.0],
            };
            sender.send_to(&sample.encode(), listen).unwrap();
            std::thread::sleep(Duration::from_millis(50));
        }
        (server.join().unwrap().unwrap(), rx.join().unwrap())
    });
    let per_tick = 5;
    assert_eq!(
        report.setpoints,
        per_tick * (report.ticks + report.parking_ticks)
    );
    assert_eq!(
        received.len() as u64,
        report.setpoints,
        "loopback loses nothing"
    );
    received.sort_by_key(|p| p.sequence);
    let legs = chain.legs().expect("moog-class has legs");
    let step = dt / per_tick as f64;
    for (k, p) in received.iter().enumerate() {
        assert_eq!(p.sequence as usize, k);
        assert!(
            (p.time - k as f64 * step).abs() < 1e-12,
            "{} at {}",
            k,
            p.time
        );
        let mut length = [0.0; 6];
        legs.leg_lengths(p.state.q(), &mut length);
        assert_eq!(p.legs, Some(length), "setpoint {k}");
    }
    for (k, pair) in received.windows(2).enumerate() {
        let (p, next) = (&pair[0], &pair[1]);
        if (k + 1) % per_tick as usize != 0 {
            assert_eq!(p.qdd, next.qdd, "one command per tick");
        }
        for i in 0..6 {
            let (q, qd) = integrate(p.state.q()[i], p.state.qd()[i], p.qdd[i], step);
            let scale = 1.0 + q.abs() + qd.abs();
            assert!(
                (q - next.state.q()[i]).abs() < 1e-12 * scale,
                "q {k} dof {i}"
            );
            assert!(
                (qd - next.state.qd()[i]).abs() < 1e-12 * scale,
                "qd {k} dof {i}"
            );
        }
    }
    let moved = received.iter().any(|p| p.qdd.iter().any(|a| a.abs() > 0.1));
    assert!(moved, "the braking moved the platform");
    assert!(report.parked);
    assert_within_limits(chain, &received);
}

/// An output rate that is not a whole multiple of the controller's is
/// refused before anything is sent.
#[test]
fn output_rate_must_be_a_multiple_of_the_controller_rate() {
    let chain =
        presets::chain(Preset::Hexapod.name(), Variant::Exact.name()).expect("a generated preset");
    for rate in [30.0, 0.0, -100.0, f64::NAN] {
        let settings = ServeSettings::new(free_port(), free_port())
            .with_duration(Some(Duration::from_secs(1)))
            .with_output_rate(Some(rate));
        let err = serve(
            &settings,
            chain,
            G,
            &mut controller(0.05),
            &AtomicBool::new(false),
            &mut |_| {},
        )
        .unwrap_err();
        assert!(matches!(err, LiveError::OutputRate { .. }), "{rate}: {err}");
    }
}
