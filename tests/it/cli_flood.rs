//! `cuegen serve` at its default rate under a flood on 127.0.0.1: a
//! foreign socket sends valid `CUE1` packets with high sequence numbers at
//! least 100,000 a second for 10 s while a drive is replayed; the loop
//! keeps every deadline and every setpoint inside the limits. Its own
//! file, so that no other test shares the two cores with the flood.
use crate::live_support;

use std::net::UdpSocket;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::thread;
use std::time::{Duration, Instant};

use live::Sample;
use live_support::{assert_inside_and_parked, cuegen, free_port, motion_computer};

/// Packets the flood sends per second at most, and at least (else the
/// test says the machine could not flood, rather than passing).
const FLOOD_RATE: f64 = 150_000.0;
const FLOOD_MIN_RATE: f64 = 100_000.0;
const FLOOD_SECONDS: f64 = 10.0;

/// Sends valid `CUE1` packets to `to` (127.0.0.1) from a fresh socket for
/// `FLOOD_SECONDS`, paced to at most `FLOOD_RATE`; returns the packets
/// sent and the seconds taken.
fn flood(to: &str) -> (u64, f64) {
    let socket = UdpSocket::bind("127.0.0.1:0").unwrap();
    assert!(to.starts_with("127.0.0.1:"), "loopback only: {to}");
    // Connected, and encoded beforehand: the loop costs one system call a
    // packet, without a route lookup.
    socket.connect(to).unwrap();
    let mut packets: Vec<[u8; live::SAMPLE_LEN]> = (0..1024u32)
        .map(|k| {
            Sample {
                sequence: Some(4_000_000_000 + k),
                time: 0.0,
                y: [4.0, 0.0, 9.81, 0.0, 0.0, 0.0],
            }
            .encode()
        })
        .collect();
    let start = Instant::now();
    let mut sent = 0u64;
    while start.elapsed().as_secs_f64() < FLOOD_SECONDS {
        if sent as f64 > FLOOD_RATE * start.elapsed().as_secs_f64() {
            thread::sleep(Duration::from_micros(100));
            continue;
        }
        for packet in &packets[..64] {
            if socket.send(packet).is_ok() {
                sent += 1;
            }
        }
        packets.rotate_left(64);
    }
    (sent, start.elapsed().as_secs_f64())
}

/// The flood against `serve --preset hexapod` with its defaults (20 Hz,
/// a drain of at most 1024 packets or 5 ms a tick): 0 deadline misses, 0
/// fallbacks, the flood counted as foreign, the replayed drive still the
/// latched sender, every setpoint inside the limits, parked at the end.
#[test]
fn flood_keeps_every_deadline() {
    let send = UdpSocket::bind("127.0.0.1:0").unwrap();
    let send_addr = send.local_addr().unwrap().to_string();
    let done = Arc::new(AtomicBool::new(false));
    let computer = motion_computer(send, Arc::clone(&done));
    let listen = free_port().to_string();
    let server = cuegen(&[
        "serve",
        "--preset",
        "hexapod",
        "--listen",
        &listen,
        "--send",
        &send_addr,
        "--duration",
        "13",
        "--json",
    ])
    .spawn()
    .unwrap();
    thread::sleep(Duration::from_millis(300));
    // The drive first (it takes the latch), the flood 300 ms later.
    let replay = cuegen(&["replay", "--scenario", "urban", "--to", &listen, "--json"])
        .spawn()
        .unwrap();
    thread::sleep(Duration::from_millis(300));
    let (flooded, seconds) = flood(&listen);
    let out = server.wait_with_output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let served: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let mut replay = replay;
    let _ = replay.kill();
    let _ = replay.wait();
    done.store(true, Ordering::Relaxed);
    let setpoints = computer.join().unwrap();

    let rate = flooded as f64 / seconds;
    eprintln!(
        "flood: {flooded} packets in {seconds:.1} s ({rate:.0}/s); serve read {} ({} foreign, {} used), \
         {} ticks with packets left waiting, longest drain {} µs, steps at most {} µs late, \
         {} deadline misses, step p99 {} µs",
        served["received"], served["foreign"], served["used"], served["overflow"],
        served["drain_us_max"], served["tick_late_us_max"], served["deadline_misses"],
        served["step_us_p99"]
    );
    assert!(
        rate >= FLOOD_MIN_RATE,
        "the flood reached {rate:.0} packets/s only"
    );
    assert_eq!(served["deadline_misses"], 0, "{served}");
    assert_eq!(served["fallbacks"], 0, "{served}");
    assert_eq!(served["senders"], 1, "the drive kept the latch: {served}");
    assert!(served["used"].as_u64().unwrap() > 0, "{served}");
    assert!(served["foreign"].as_u64().unwrap() > 10_000, "{served}");
    // The time budget of the drain (5 ms) is checked between packets.
    assert!(
        served["drain_us_max"].as_f64().unwrap() < 10_000.0,
        "{served}"
    );
    assert_eq!(served["parked"], true);

    assert!(setpoints.len() > 200, "{} setpoints", setpoints.len());
    assert_inside_and_parked(&setpoints, &served);
}
