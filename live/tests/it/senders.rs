//! Who may move the cabin, on 127.0.0.1 and bounded in time: a foreign
//! sender is ignored and counted, a foreign high sequence number locks
//! nobody out, a restarted sender is followed within one packet, forged,
//! truncated and replayed authenticated packets are dropped, a flood is
//! drained within budget, Forza packets cue as `CUE1` does.

use crate::common;

use std::net::{SocketAddr, UdpSocket};
use std::sync::atomic::AtomicBool;
use std::time::{Duration, Instant};

use common::{run, G, REST};
use live::{replay, Format, ForzaMotion, Key, ReplaySettings, Sample, ServeSettings, SourcePolicy};
use studies::Scenario;

const DT: f64 = 0.05;
/// Packets go out two ticks apart, so that every used one is the
/// reference of at least one tick.
const GAP: Duration = Duration::from_millis(100);

/// The `CUE1` sample `k` with marker `f_x`.
fn sample(k: u32, f_x: f64) -> Sample {
    Sample {
        sequence: Some(k),
        time: f64::from(k) * 0.01,
        y: [f_x, 0.0, G, 0.0, 0.0, 0.0],
    }
}

/// The markers of the packets that were the reference of some tick, in
/// order, each once, out of the markers `sent` (which leaves out rest and
/// the fade of a silence).
fn used(run: &common::Run, sent: &[f64]) -> Vec<f64> {
    run.distinct_references()
        .iter()
        .filter(|y| y[1..] == sample(0, 0.0).y[1..] && sent.contains(&y[0]))
        .map(|y| y[0])
        .collect()
}

fn socket() -> UdpSocket {
    UdpSocket::bind("127.0.0.1:0").unwrap()
}

fn settings(listen: SocketAddr, commands: SocketAddr, seconds: f64) -> ServeSettings {
    ServeSettings::new(listen, commands)
        .with_duration(Some(Duration::from_secs_f64(seconds)))
        .with_silence(Duration::from_millis(300))
}

/// Another sender (another port) sending +4 m/s² with higher sequence
/// numbers while the latched one sends its own samples: every foreign
/// packet is counted and none is ever the reference.
#[test]
fn foreign_sender_is_ignored_and_counted() {
    let markers: Vec<f64> = (0..10).map(|k| -1.0 - 0.1 * f64::from(k)).collect();
    let run = run(
        DT,
        |l, c| settings(l, c, 1.6),
        |to| {
            let (real, foreign) = (socket(), socket());
            for (k, m) in markers.iter().enumerate() {
                real.send_to(&sample(k as u32, *m).encode(), to).unwrap();
                foreign
                    .send_to(&sample(1000 + k as u32, 4.0).encode(), to)
                    .unwrap();
                std::thread::sleep(GAP);
            }
        },
    );
    let r = &run.report;
    assert_eq!(
        (r.received, r.used, r.foreign, r.senders),
        (20, 10, 10, 1),
        "{r:?}"
    );
    assert_eq!((r.late, r.restarts, r.malformed), (0, 0, 0));
    let mut sent = markers.clone();
    sent.push(4.0);
    assert_eq!(used(&run, &sent), markers);
}

/// One packet with sequence number 4,000,000,000 from another socket: a
/// foreign packet, so every later packet of the real sender is used.
/// Under `--allow any` (no latch) it is used, and the real sender's next
/// packet, far behind it, is a restart: followed at once.
#[test]
fn foreign_high_sequence_locks_nobody_out() {
    let send = |to| {
        let (real, foreign) = (socket(), socket());
        for k in 0..8u32 {
            if k == 4 {
                foreign
                    .send_to(&sample(4_000_000_000, 4.0).encode(), to)
                    .unwrap();
                std::thread::sleep(GAP);
            }
            real.send_to(&sample(k, -1.0 - 0.1 * f64::from(k)).encode(), to)
                .unwrap();
            std::thread::sleep(GAP);
        }
    };
    let real: Vec<f64> = (0..8).map(|k| -1.0 - 0.1 * f64::from(k)).collect();
    let mut sent = real.clone();
    sent.push(4.0);

    let latched = run(DT, |l, c| settings(l, c, 1.4), send);
    let r = &latched.report;
    assert_eq!(
        (r.used, r.foreign, r.late, r.restarts),
        (8, 1, 0, 0),
        "{r:?}"
    );
    assert_eq!(used(&latched, &sent), real);

    let any = run(
        DT,
        |l, c| settings(l, c, 1.4).with_sources(SourcePolicy::Any),
        send,
    );
    let r = &any.report;
    assert_eq!(
        (r.used, r.foreign, r.late, r.restarts),
        (9, 0, 0, 1),
        "{r:?}"
    );
    let mut expected = real.clone();
    expected.insert(4, 4.0);
    assert_eq!(used(&any, &sent), expected);
}

/// A sender that restarts: its sequence jumps back from 500 to 0 without
/// a pause (a restart, used at once), then after a silence longer than
/// `--silence` it goes back a little (a restart too); then it goes quiet
/// and comes back on a new port (a game binds a new port when it
/// restarts), which takes the released latch.
#[test]
fn restarted_sender_is_followed_within_one_packet() {
    let run = run(
        DT,
        |l, c| settings(l, c, 3.0),
        |to| {
            let first = socket();
            let send = |s: &UdpSocket, k: u32, m: f64| {
                s.send_to(&sample(k, m).encode(), to).unwrap();
                std::thread::sleep(GAP);
            };
            for k in 0..4 {
                send(&first, 500 + k, -1.0 - 0.1 * f64::from(k));
            }
            send(&first, 0, 2.0);
            send(&first, 1, 2.1);
            std::thread::sleep(Duration::from_millis(500));
            send(&first, 1, 2.5);
            std::thread::sleep(Duration::from_millis(500));
            let second = socket();
            send(&second, 0, 3.0);
            send(&second, 1, 3.1);
            // The old port, now foreign.
            send(&first, 2, -9.0);
        },
    );
    let r = &run.report;
    assert_eq!(
        (
            r.used,
            r.restarts,
            r.senders,
            r.foreign,
            r.late,
            r.duplicates
        ),
        (9, 2, 2, 1, 0, 0),
        "{r:?}"
    );
    let expected = [-1.0, -1.1, -1.2, -1.3, 2.0, 2.1, 2.5, 3.0, 3.1];
    let mut sent = expected.to_vec();
    sent.push(-9.0);
    assert_eq!(used(&run, &sent), expected);
}

/// With a key: untagged, forged (a bit flipped), truncated and
/// wrongly-keyed packets are counted as unauthenticated; a replayed packet
/// is a duplicate, and one replayed from far back (beyond the window,
/// which without a key would be a restart) is late; none is ever the
/// reference.
#[test]
fn authenticated_forged_truncated_and_replayed_are_dropped() {
    let key = Key::new(std::array::from_fn(|i| 0xa0 ^ i as u8));
    let run = run(
        DT,
        |l, c| settings(l, c, 1.6).with_key(Some(key.clone())),
        |to| {
            let s = socket();
            let tagged = |k: u32, m: f64| sample(k, m).encode_authenticated(&key);
            let send = |bytes: &[u8]| {
                s.send_to(bytes, to).unwrap();
                std::thread::sleep(GAP);
            };
            let first = tagged(0, -1.0);
            send(&first);
            send(&tagged(1, -1.1));
            send(&sample(2, 5.0).encode());
            let mut forged = tagged(2, 5.0);
            forged[16] ^= 0x40;
            send(&forged);
            send(&tagged(2, 5.0)[..70]);
            send(&sample(2, 5.0).encode_authenticated(&Key::new([0; 32])));
            send(&tagged(500, -1.2));
            send(&tagged(500, -1.2));
            send(&first);
            send(&tagged(501, -1.3));
        },
    );
    let r = &run.report;
    assert_eq!(
        (
            r.used,
            r.unauthenticated,
            r.duplicates,
            r.late,
            r.restarts,
            r.malformed
        ),
        (4, 4, 1, 1, 0, 0),
        "{r:?}"
    );
    assert_eq!(r.dropped, 498);
    assert_eq!(
        used(&run, &[-1.0, -1.1, -1.2, -1.3, 5.0]),
        [-1.0, -1.1, -1.2, -1.3]
    );
}

/// A foreign flood for 2 s while the real sender sends a sample every
/// 50 ms: the packets are read as they come between ticks, so the real
/// sender keeps the latch and its samples are used; every step starts on
/// time (within the drain's 5 ms budget), no deadline is missed, and the
/// setpoints stay inside the limits (checked by the harness).
#[test]
fn flood_keeps_the_latch_and_the_ticks() {
    let mut flooded = 0u64;
    let run = run(
        DT,
        |l, c| settings(l, c, 2.5),
        |to| {
            let (real, flood) = (socket(), socket());
            real.send_to(&sample(0, -1.0).encode(), to).unwrap();
            let packet = sample(4_000_000_000, 4.0).encode();
            let start = Instant::now();
            let mut k = 1;
            while start.elapsed() < Duration::from_secs(2) {
                if start.elapsed() > Duration::from_millis(50) * k {
                    real.send_to(&sample(k, -1.0 - 0.01 * f64::from(k)).encode(), to)
                        .unwrap();
                    k += 1;
                }
                for _ in 0..50 {
                    if flood.send_to(&packet, to).is_ok() {
                        flooded += 1;
                    }
                }
            }
        },
    );
    let r = &run.report;
    eprintln!("{flooded} flood packets sent: {r:?}");
    assert!(flooded > 20_000, "{flooded} packets sent");
    assert_eq!(r.deadline_misses, 0, "{r:?}");
    assert_eq!(r.senders, 1, "the real sender kept the latch: {r:?}");
    assert!(r.foreign > 10_000, "{r:?}");
    assert!(r.used >= 20, "{r:?}");
    assert!(
        run.ticks.iter().all(|(y, _)| y[0] <= 0.0),
        "never the flood's +4"
    );
    // The drain's time budget is 5 ms (10 % of the tick), checked between
    // packets; the rest of the bound is slack for the scheduler of a
    // shared machine.
    assert!(r.start_late_max < Duration::from_millis(25), "{r:?}");
    assert_eq!(r.ticks, 50);
}

/// Forza packets with `IsRaceOn = 0` (menus, pause): counted as idle,
/// never the reference, the latch kept (another sender meanwhile is
/// foreign) and the reference fades to rest as in a silence.
#[test]
fn forza_idle_fades_and_keeps_the_latch() {
    let driving = ForzaMotion {
        is_race_on: true,
        timestamp_ms: 1000,
        acceleration: [0.0, 0.0, -4.0],
        ..Default::default()
    };
    let run = run(
        DT,
        |l, c| {
            settings(l, c, 2.5)
                .with_format(Format::Forza)
                .with_fade(0.1)
        },
        |to| {
            let (game, other) = (socket(), socket());
            game.send_to(&driving.encode(), to).unwrap();
            std::thread::sleep(GAP);
            for k in 0..20u32 {
                let paused = ForzaMotion {
                    is_race_on: false,
                    timestamp_ms: 1016 + 16 * k,
                    ..driving
                };
                game.send_to(&paused.encode(), to).unwrap();
                if k == 10 {
                    other.send_to(&driving.encode(), to).unwrap();
                }
                std::thread::sleep(GAP);
            }
        },
    );
    let r = &run.report;
    assert_eq!(
        (r.used, r.idle, r.foreign, r.senders),
        (1, 20, 1, 1),
        "{r:?}"
    );
    let braking = run.ticks.iter().any(|(y, _)| (y[0] + 4.0).abs() < 1e-6);
    assert!(braking, "the driving packet was the reference");
    let last = run.ticks.last().unwrap().0;
    assert!(
        last[0].abs() < 1e-3 && (last[2] - G).abs() < 1e-3,
        "{last:?}"
    );
}

/// The corner drive replayed as Forza packets and as `CUE1` packets, each
/// into its own server (the two runs at once, on their own ports: each
/// takes the drive's length in real time): every packet used, each tick's
/// reference the same drive sample in both runs (to `f32` rounding), so
/// the platform moves the same to within what that rounding makes of it.
#[test]
fn forza_replay_cues_as_cue1() {
    let drive = Scenario::Corner.reference(DT).unwrap();
    let samples = drive.samples().to_vec();
    let seconds = samples.len() as f64 * DT + 0.4;
    let replayed = |format| {
        run(
            DT,
            |l, c| settings(l, c, seconds).with_format(format),
            |to| {
                let to = ReplaySettings::new(to, format).with_gravity(G);
                let sent = replay(&samples, DT, &to, &AtomicBool::new(false)).unwrap();
                assert_eq!(sent.sent, samples.len() as u64);
            },
        )
    };
    let (cue1, forza) = std::thread::scope(|s| {
        let cue1 = s.spawn(|| replayed(Format::Cuegen));
        let forza = replayed(Format::Forza);
        (cue1.join().unwrap(), forza)
    });
    for r in [&cue1.report, &forza.report] {
        assert_eq!(r.used, samples.len() as u64, "{r:?}");
        assert_eq!((r.malformed, r.late, r.foreign), (0, 0, 0));
    }
    let nearest = |y: &[f64; 6]| {
        let distance = |s: &[f64; 6]| (0..6).map(|c| (s[c] - y[c]).abs()).fold(0.0, f64::max);
        let (k, d) = samples
            .iter()
            .map(distance)
            .enumerate()
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap();
        (k, d)
    };
    let mut compared = 0;
    for ((a, _), (b, _)) in cue1.ticks.iter().zip(&forza.ticks) {
        if *a == REST || *b == REST {
            continue;
        }
        let ((ka, da), (kb, db)) = (nearest(a), nearest(b));
        assert_eq!(da, 0.0, "CUE1 carries the samples exactly");
        // f32 rounding of the Forza fields, and of the attitude integrated
        // in f64 and sent as f32 (as in the encoder's round-trip test).
        assert!(db < 2e-5, "Forza reference {db} from sample {kb}");
        assert_eq!(ka, kb, "the same sample at the same tick");
        compared += 1;
    }
    let moving = samples.iter().filter(|y| **y != REST).count();
    assert!(
        compared + 2 >= moving,
        "{compared} ticks compared of {moving}"
    );
    let q = |r: &common::Run| -> Vec<f64> {
        r.ticks
            .iter()
            .flat_map(|(_, s)| s.state.q()[..6].to_vec())
            .collect()
    };
    let deviation = q(&cue1)
        .iter()
        .zip(q(&forza))
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    let moved = q(&cue1).iter().map(|v| v.abs()).fold(0.0, f64::max);
    assert!(moved > 0.01, "the corner moved the platform: {moved}");
    assert!(deviation < 1e-3 * moved, "{deviation} of {moved}");
}

/// A key with a format that has no tags is refused by `serve` and
/// `replay` before anything is bound or sent.
#[test]
fn key_needs_cuegen_packets() {
    let chain = presets::chain(
        kinematics_gen::Preset::Hexapod.name(),
        kinematics_gen::Variant::Exact.name(),
    )
    .expect("a generated preset");
    let key = Some(Key::new([1; 32]));
    for format in [Format::BeamNg, Format::Forza] {
        let settings = ServeSettings::new(common::free_port(), common::free_port())
            .with_format(format)
            .with_key(key.clone());
        let err = live::serve(
            &settings,
            chain,
            G,
            &mut common::controller(DT),
            &AtomicBool::new(false),
            &mut |_| {},
        )
        .unwrap_err();
        assert!(matches!(err, live::LiveError::KeyFormat { .. }), "{err}");
        let to = ReplaySettings::new(common::free_port(), format).with_key(key.clone());
        let err = replay(&[REST], DT, &to, &AtomicBool::new(false)).unwrap_err();
        assert!(err.to_string().contains("(CUE1) packets only"), "{err}");
    }
}
