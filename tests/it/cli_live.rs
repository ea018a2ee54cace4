//! `cuegen serve` and `cuegen replay` on the loopback interface, as a user
//! runs them against a vehicle simulation and a motion computer: the
//! summary's counts, the setpoints inside the limits, the return to
//! neutral at the end and on SIGTERM; `cue --preview` offline.
use crate::live_support;

use std::net::UdpSocket;
use std::process::Command;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::thread;
use std::time::Duration;

use live::Setpoint;
use live_support::{assert_inside_and_parked, cuegen, free_port, motion_computer, summary};

/// A braking drive replayed into `serve`: every packet received and used,
/// none malformed, no fallback, the platform parked at the end, and the
/// setpoints on the wire inside the limits.
#[test]
fn serve_and_replay_on_loopback() {
    let (listen, send) = (free_port(), UdpSocket::bind("127.0.0.1:0").unwrap());
    let send_addr = send.local_addr().unwrap().to_string();
    let done = Arc::new(AtomicBool::new(false));
    let computer = motion_computer(send, Arc::clone(&done));
    let listen = listen.to_string();
    let server = cuegen(&[
        "serve",
        "--preset",
        "hexapod",
        "--listen",
        &listen,
        "--send",
        &send_addr,
        "--duration",
        "6",
        "--json",
    ])
    .spawn()
    .unwrap();
    thread::sleep(Duration::from_millis(300));
    let replay = cuegen(&[
        "replay",
        "--scenario",
        "braking",
        "--to",
        &listen,
        "--speed",
        "2",
        "--json",
    ])
    .spawn()
    .unwrap();
    let sent = summary(replay);
    let served = summary(server);
    done.store(true, Ordering::Relaxed);
    let setpoints = computer.join().unwrap();

    assert_eq!(sent["send_errors"], 0);
    assert!(sent["sent"].as_u64().unwrap() > 600, "{sent}");
    assert_eq!(served["received"], sent["sent"], "{served}");
    assert_eq!(served["used"], sent["sent"], "{served}");
    for key in [
        "malformed",
        "duplicates",
        "late",
        "fallbacks",
        "send_errors",
        "foreign",
        "unauthenticated",
        "restarts",
        "idle",
        "overflow",
    ] {
        assert_eq!(served[key], 0, "{key}: {served}");
    }
    assert_eq!(served["senders"], 1);
    assert_eq!(served["sources"], "first sender");
    assert_eq!(served["authenticated"], false);
    assert_eq!(sent["authenticated"], false);
    assert_eq!(served["parked"], true);
    assert!(
        served["parking_ticks"].as_u64().unwrap() > 0,
        "braked: {served}"
    );
    assert_eq!(served["preview"], "hold");
    let ticks = served["ticks"].as_u64().unwrap();
    assert!((110..=130).contains(&ticks), "6 s at 20 Hz: {ticks} ticks");
    assert!(served["step_us_p99"].as_f64().unwrap() > 0.0);
    assert_eq!(served["output_rate_hz"], 20.0, "one setpoint per tick");
    assert_eq!(
        served["setpoints"].as_u64().unwrap(),
        ticks + served["parking_ticks"].as_u64().unwrap()
    );
    assert_inside_and_parked(&setpoints, &served);
}

/// SIGTERM stops `serve` cleanly: exit 0, a summary, the platform parked.
#[test]
fn sigterm_parks_and_reports() {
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
        "--output-rate",
        "60",
        "--json",
    ])
    .spawn()
    .unwrap();
    thread::sleep(Duration::from_millis(1500));
    let kill = Command::new("kill")
        .args(["-TERM", &server.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let served = summary(server);
    done.store(true, Ordering::Relaxed);
    let setpoints = computer.join().unwrap();
    assert_eq!(served["parked"], true, "{served}");
    assert_eq!(served["received"], 0);
    assert!(served["ticks"].as_u64().unwrap() >= 10, "{served}");
    // `--output-rate 60` at 20 Hz: three setpoints per tick, every one sent.
    assert_eq!(served["output_rate_hz"], 60.0);
    let ticks = served["ticks"].as_u64().unwrap() + served["parking_ticks"].as_u64().unwrap();
    assert_eq!(served["setpoints"].as_u64().unwrap(), 3 * ticks, "{served}");
    assert_eq!(setpoints.len() as u64, 3 * ticks);
    assert_inside_and_parked(&setpoints, &served);
}

/// `cue --preview hold` runs the controller on the present sample held,
/// as a live run does, and says so; a bad predictor is an input error.
#[test]
fn cue_preview_offline() {
    let dir = std::env::temp_dir().join(format!("cuegen-cli-live-{}", std::process::id()));
    let dir = dir.to_str().unwrap();
    let run = |preview: &str| {
        let out = cuegen(&[
            "cue",
            "--preset",
            "hexapod",
            "--scenario",
            "braking",
            "--preview",
            preview,
            "--out",
            dir,
            "--json",
        ])
        .output()
        .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        serde_json::from_slice::<serde_json::Value>(&out.stdout).unwrap()
    };
    let (recorded, hold) = (run("recorded"), run("hold"));
    assert_eq!(recorded["preview"], "recorded");
    assert_eq!(hold["preview"], "hold");
    assert_eq!(hold["limit_violations"], 0);
    // Without the drive's future the braking onset comes late: worse f_x.
    let f_x = |v: &serde_json::Value| v["rmse"]["f_x"].as_f64().unwrap();
    assert!(
        f_x(&hold) > f_x(&recorded),
        "{} vs {}",
        f_x(&hold),
        f_x(&recorded)
    );

    let bad = cuegen(&[
        "cue",
        "--preset",
        "hexapod",
        "--scenario",
        "braking",
        "--preview",
        "decay:-1",
    ])
    .output()
    .unwrap();
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("invalid preview"));
}

/// `serve` on a fresh port for `seconds` with `extra` flags, its setpoints
/// collected; `client(listen)` runs meanwhile (300 ms in). The summary
/// and the setpoints.
fn serve_with(
    extra: &[&str],
    seconds: &str,
    client: impl FnOnce(&str),
) -> (serde_json::Value, Vec<Setpoint>, String) {
    let send = UdpSocket::bind("127.0.0.1:0").unwrap();
    let send_addr = send.local_addr().unwrap().to_string();
    let done = Arc::new(AtomicBool::new(false));
    let computer = motion_computer(send, Arc::clone(&done));
    let listen = free_port().to_string();
    let mut args = vec![
        "serve",
        "--preset",
        "hexapod",
        "--listen",
        &listen,
        "--send",
        &send_addr,
        "--duration",
        seconds,
        "--json",
    ];
    args.extend_from_slice(extra);
    let server = cuegen(&args).spawn().unwrap();
    thread::sleep(Duration::from_millis(300));
    client(&listen);
    let out = server.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(out.status.success(), "{stderr}");
    done.store(true, Ordering::Relaxed);
    let setpoints = computer.join().unwrap();
    let served = serde_json::from_slice(&out.stdout).expect("one JSON object on stdout");
    (served, setpoints, stderr)
}

/// `replay --scenario braking` to `to` at speed 4 with `extra` flags.
fn replay_braking(to: &str, extra: &[&str]) -> serde_json::Value {
    let mut args = vec![
        "replay",
        "--scenario",
        "braking",
        "--to",
        to,
        "--speed",
        "4",
        "--json",
    ];
    args.extend_from_slice(extra);
    summary(cuegen(&args).spawn().unwrap())
}

/// A key file (0600) in a fresh directory.
fn key_file(name: &str) -> std::path::PathBuf {
    use std::os::unix::fs::PermissionsExt;
    let dir = std::env::temp_dir().join(format!("cuegen-cli-key-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("rig.key");
    let hex: String = (0..32u8)
        .map(|b| format!("{:02x}", b.wrapping_mul(37) ^ 0x5c))
        .collect();
    std::fs::write(&path, format!("{hex}\n")).unwrap();
    std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o600)).unwrap();
    path
}

/// With `--key`: a drive replayed with the same key is used whole; the
/// same drive untagged, from another port after the first has gone quiet,
/// is dropped whole, as unauthenticated.
#[test]
fn keyed_serve_uses_tagged_packets_only() {
    let key = key_file("keyed");
    let key = key.to_str().unwrap();
    let mut replays = Vec::new();
    let (served, setpoints, _) = serve_with(&["--key", key], "5", |to| {
        replays.push(replay_braking(to, &["--key", key]));
        // Past the silence (0.5 s), when the tagged sender's latch is
        // released: until then the untagged one would be foreign.
        thread::sleep(Duration::from_millis(700));
        replays.push(replay_braking(to, &[]));
    });
    let (tagged, untagged) = (&replays[0], &replays[1]);
    assert_eq!(tagged["authenticated"], true);
    assert_eq!(served["authenticated"], true);
    assert_eq!(served["used"], tagged["sent"], "{served}");
    assert_eq!(served["unauthenticated"], untagged["sent"], "{served}");
    assert_eq!(served["malformed"], 0);
    assert!(
        served["parking_ticks"].as_u64().unwrap() > 0,
        "braked: {served}"
    );
    assert_inside_and_parked(&setpoints, &served);

    let forza = cuegen(&[
        "replay",
        "--scenario",
        "braking",
        "--to",
        "127.0.0.1:9",
        "--format",
        "forza",
        "--key",
        key,
    ])
    .output()
    .unwrap();
    assert_eq!(forza.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&forza.stderr).contains("--key needs --format cuegen"));

    // A key others may read is refused before anything is bound.
    use std::os::unix::fs::PermissionsExt;
    let open = key_file("open");
    std::fs::set_permissions(&open, std::fs::Permissions::from_mode(0o644)).unwrap();
    let refused = cuegen(&[
        "serve",
        "--preset",
        "hexapod",
        "--listen",
        "127.0.0.1:0",
        "--send",
        "127.0.0.1:9",
        "--key",
        open.to_str().unwrap(),
    ])
    .output()
    .unwrap();
    assert_eq!(refused.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&refused.stderr);
    assert!(
        stderr.contains(open.to_str().unwrap()) && stderr.contains("mode 0644"),
        "{stderr}"
    );
}

/// A braking drive replayed as Forza Data Out into `serve --format forza`:
/// every packet used, the braking cued, the platform parked.
#[test]
fn forza_replay_into_forza_serve() {
    let mut sent = serde_json::Value::Null;
    let (served, setpoints, _) = serve_with(&["--format", "forza"], "4", |to| {
        sent = replay_braking(to, &["--format", "forza"]);
    });
    assert_eq!(sent["format"], "forza");
    assert_eq!(served["format"], "forza");
    assert_eq!(served["used"], sent["sent"], "{served}");
    assert_eq!(served["malformed"], 0);
    assert!(
        served["parking_ticks"].as_u64().unwrap() > 0,
        "braked: {served}"
    );
    let pitched = setpoints.iter().any(|s| s.state.q()[4].abs() > 0.02);
    assert!(pitched, "the braking pitched the platform");
    assert_inside_and_parked(&setpoints, &served);
}

/// `--allow` another address: every packet of the replay (from 127.0.0.1)
/// is foreign, none used; `--allow any` warns on standard error.
#[test]
fn allow_lists_and_any() {
    let mut sent = serde_json::Value::Null;
    let (served, _, _) = serve_with(&["--allow", "127.0.0.2", "--allow", "::1"], "3", |to| {
        sent = replay_braking(to, &[]);
    });
    assert_eq!(served["foreign"], sent["sent"], "{served}");
    assert_eq!(
        (served["used"].as_u64(), served["senders"].as_u64()),
        (Some(0), Some(0))
    );
    assert_eq!(
        served["sources"],
        "127.0.0.2/32, ::1/128 (one sender at a time)"
    );

    let (served, _, stderr) = serve_with(&["--allow", "any"], "0.5", |_| {});
    assert_eq!(served["sources"], "any");
    assert!(stderr.contains("warning: --allow any"), "{stderr}");
}
