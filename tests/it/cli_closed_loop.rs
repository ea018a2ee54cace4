//! The closed-loop commands at the servo rate, under a deadline and
//! pipelined: `cue --output-rate`, `soak --deadline`, `--pipelined`,
//! `--weight` and the `[mpc]` table.
use std::process::Command;

fn json(args: &[&str]) -> serde_json::Value {
    let out = Command::new(env!("CARGO_BIN_EXE_cuegen"))
        .args(args)
        .output()
        .expect("cuegen runs");
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("exactly one JSON object on stdout")
}

fn temp_dir(name: &str) -> std::path::PathBuf {
    std::env::temp_dir().join(format!("cuegen-{name}-{}", std::process::id()))
}

/// At 1000 Hz the CSV has 50 rows per 20 Hz tick, and every row follows
/// from the one before by exact integration of its acceleration, across
/// the ticks too: q and q̇ are continuous where the command changes.
#[test]
fn cue_at_the_servo_rate_is_continuous_across_ticks() {
    let dir = temp_dir("servo");
    let d = dir.to_str().unwrap();
    let v = json(&[
        "cue",
        "--preset",
        "hexapod",
        "--scenario",
        "corner",
        "--output-rate",
        "1000",
        "--json",
        "--out",
        d,
    ]);
    assert_eq!(v["output_rate_hz"], 1000.0);
    let steps = v["steps"].as_u64().unwrap() as usize;
    let text = std::fs::read_to_string(dir.join("hexapod_corner_rti.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| {
            let cells: Vec<&str> = l.split(',').collect();
            cells[..cells.len() - 1]
                .iter()
                .map(|c| c.parse().unwrap())
                .collect()
        })
        .collect();
    assert_eq!(rows.len(), steps * 50);
    let dofs = ["x_h", "y_h", "z_h", "phi", "theta", "psi"];
    let mut changes = 0;
    for w in rows.windows(2) {
        let h = w[1][0] - w[0][0];
        assert!((h - 0.001).abs() < 1e-12, "row step {h}");
        for d in dofs {
            let (q, qd, qdd) = (
                col(&format!("q_{d}")),
                col(&format!("qd_{d}")),
                col(&format!("qdd_{d}")),
            );
            let q1 = w[0][q] + w[0][qd] * h + 0.5 * w[0][qdd] * h * h;
            let qd1 = w[0][qd] + w[0][qdd] * h;
            assert!((w[1][q] - q1).abs() < 1e-9, "{d} at t = {}", w[1][0]);
            assert!((w[1][qd] - qd1).abs() < 1e-9, "{d}' at t = {}", w[1][0]);
            changes += usize::from(w[1][qdd] != w[0][qdd]);
        }
    }
    assert!(
        changes > 100,
        "the commands change between ticks: {changes}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// A deadline no solve can meet: every step is a counted deadline miss
/// and a fallback, and the motion stays within every limit.
#[test]
fn soak_deadline_overrun_falls_back_safely() {
    let v = json(&[
        "soak",
        "--preset",
        "hexapod",
        "--minutes",
        "1",
        "--deadline",
        "0.001",
        "--json",
    ]);
    let r = &v[0];
    assert_eq!(r["dt"], 0.01, "the soak runs at 100 Hz");
    assert_eq!(r["solver"], "riccati", "the default solver, named");
    assert_eq!(r["deadline_ms"], 0.001);
    let steps = r["steps"].as_u64().unwrap();
    assert_eq!(steps, 6000);
    assert_eq!(r["deadline_misses"].as_u64().unwrap(), steps);
    assert_eq!(r["deadline_misses_per_minute"][0].as_u64().unwrap(), steps);
    assert!(r["fallbacks"].as_u64().unwrap() > steps / 2, "{r}");
    assert_eq!(r["limit_violations"], 0, "{r}");
    assert_eq!(r["pipelined"], false);
}

/// Pipelined, the soak reports the worker's time per tick; the default
/// deadline is 80 % of the step.
#[test]
fn soak_pipelined_reports_the_worker_time() {
    let v = json(&[
        "soak",
        "--preset",
        "hexapod",
        "--minutes",
        "1",
        "--dt",
        "0.05",
        "--pipelined",
        "--json",
    ]);
    let r = &v[0];
    assert_eq!(r["pipelined"], true);
    assert!(
        (r["deadline_ms"].as_f64().unwrap() - 40.0).abs() < 1e-9,
        "{r}"
    );
    assert_eq!(r["steps"], 1200);
    assert_eq!(r["limit_violations"], 0, "{r}");
    let worker = r["worker_us_p99_per_minute"].as_array().unwrap();
    assert_eq!(worker.len(), 1);
    assert!(worker[0].as_f64().unwrap() > 0.0);
}

/// Pipelined cueing gives the direct MPC's run when the worker keeps up
/// (no deadline: it always does).
#[test]
fn cue_pipelined_matches_direct() {
    let dir = temp_dir("pipelined");
    let d = dir.to_str().unwrap();
    let cue = [
        "cue",
        "--preset",
        "hexapod",
        "--scenario",
        "braking",
        "--json",
        "--out",
        d,
    ];
    let direct = json(&cue);
    let pipelined = json(&[&cue[..], &["--pipelined"]].concat());
    assert_eq!(pipelined["pipelined"], true);
    assert_eq!(direct["rmse"], pipelined["rmse"]);
    std::fs::remove_dir_all(&dir).ok();
}

/// The [mpc] table of a configuration and `--weight` set the controller;
/// `--false-rotation-threshold` sets what the MPC holds as well as what
/// is reported.
#[test]
fn mpc_table_and_weight_flags_tune_the_controller() {
    let dir = temp_dir("tuning");
    let d = dir.to_str().unwrap();
    let base = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/kinematics-gen/configs/hexapod.toml"
    ))
    .unwrap();
    std::fs::create_dir_all(&dir).unwrap();
    let config = dir.join("tuned.toml");
    std::fs::write(
        &config,
        format!("{base}\n[mpc]\nhorizon = 20\n[mpc.weights]\nspecific_force = [60, 60, 30]\n"),
    )
    .unwrap();
    let c = config.to_str().unwrap();
    let run = |extra: &[&str]| {
        json(
            &[
                &["cue", "--scenario", "lane-change", "--json", "--out", d][..],
                extra,
            ]
            .concat(),
        )
    };
    let preset = run(&["--preset", "hexapod"]);
    let tuned = run(&["--config", c]);
    assert_eq!(tuned["horizon"], 20);
    assert_ne!(preset["rmse"], tuned["rmse"]);
    let flag = run(&[
        "--config",
        c,
        "--horizon",
        "40",
        "--weight",
        "specific_force=20,20,10",
    ]);
    assert_eq!(flag["horizon"], 40);
    // The flags restore the defaults the table changed: the preset's run.
    assert_eq!(flag["rmse"], preset["rmse"]);
    let loose = run(&["--preset", "hexapod", "--false-rotation-threshold", "10"]);
    let sum = |v: &serde_json::Value| -> f64 {
        v["false_rotation_s"]
            .as_object()
            .unwrap()
            .values()
            .map(|x| x.as_f64().unwrap())
            .sum()
    };
    assert_ne!(loose["rmse"], preset["rmse"], "the MPC holds the new limit");
    assert!(sum(&loose) <= sum(&preset), "and it is what is reported");
    std::fs::remove_dir_all(&dir).ok();
}
