//! The JSON contracts of `cuegen bench`, `cuegen cue` and `cuegen compare
//! cueing`, as scripts parse them.
use std::process::Command;

/// The smoothness, deadline-miss and false-rotation fields of a run exist,
/// with one finite jerk per DoF of `dofs` and finite, non-negative values.
fn assert_quality(v: &serde_json::Value, dofs: &[&str]) {
    let s = &v["smoothness"];
    for key in ["f_hf", "omega_hf", "f_hf_reference", "omega_hf_reference"] {
        assert!(
            s[key].as_f64().is_some_and(|x| x.is_finite() && x >= 0.0),
            "smoothness.{key}: {v}"
        );
    }
    let jerk = s["jerk_rms"].as_object().expect("smoothness.jerk_rms");
    assert_eq!(jerk.len(), dofs.len(), "{jerk:?}");
    for d in dofs {
        assert!(
            jerk[*d].as_f64().is_some_and(|x| x.is_finite() && x >= 0.0),
            "jerk_rms.{d}"
        );
    }
    assert!(
        v["deadline_misses"].as_u64().is_some(),
        "deadline_misses: {v}"
    );
    let fr = v["false_rotation_s"].as_object().expect("false_rotation_s");
    assert_eq!(fr.len(), 3);
    for axis in ["omega_x", "omega_y", "omega_z"] {
        assert!(
            fr[axis].as_f64().is_some_and(|x| x.is_finite() && x >= 0.0),
            "false_rotation_s.{axis}"
        );
    }
    let p = &v["perceived"];
    for field in ["rmse", "false_cue_s", "missing_cue_s", "scaled_cue_s"] {
        for c in ["f_x", "f_y", "f_z", "omega_x", "omega_y", "omega_z"] {
            assert!(
                p[field][c]
                    .as_f64()
                    .is_some_and(|x| x.is_finite() && x >= 0.0),
                "perceived.{field}.{c}: {v}"
            );
        }
    }
    assert_eq!(p["correlation"].as_object().map(|o| o.len()), Some(6));
}

const HEXAPOD_DOFS: [&str; 6] = ["x_h", "y_h", "z_h", "phi", "theta", "psi"];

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

#[test]
fn bench_eval_rows() {
    let v = json(&["bench", "--json", "--skip-mpc", "--seconds", "0.001"]);
    let rows = v["eval"].as_array().expect("eval");
    assert_eq!(rows.len(), 24, "4 presets x 3 variants x 2 backends");
    for r in rows {
        assert!(["hexapod", "ruby-space", "sapphire-space", "moog-class"]
            .contains(&r["chain"].as_str().unwrap()));
        assert!(["exact", "paper", "small-angle"].contains(&r["variant"].as_str().unwrap()));
        assert!(["generated", "tape"].contains(&r["backend"].as_str().unwrap()));
        for key in ["y_ns", "y_jac_ns"] {
            assert!(r[key].as_f64().is_some_and(|x| x > 0.0), "{key}: {r}");
        }
    }
    assert!(v["mpc"].as_array().is_some_and(Vec::is_empty));
}

#[test]
fn cue_summary_on_a_scenario() {
    let dir = std::env::temp_dir().join(format!("cuegen-cue-json-{}", std::process::id()));
    let v = json(&[
        "cue",
        "--preset",
        "hexapod",
        "--scenario",
        "corner",
        "--json",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(v["mode"], "rti");
    assert_eq!(v["preset"], "hexapod");
    assert_eq!(v["objective"], "physical");
    let steps = v["steps"].as_u64().unwrap();
    assert!(steps > 100);
    for key in ["f_x", "f_y", "f_z", "omega_x", "omega_y", "omega_z"] {
        assert!(
            v["rmse"][key].as_f64().is_some_and(f64::is_finite),
            "rmse {key}"
        );
        assert!(v["correlation"].get(key).is_some(), "correlation {key}");
    }
    let workspace = v["max_workspace_use"].as_object().unwrap();
    assert_eq!(workspace.len(), 6);
    assert!(workspace
        .values()
        .all(|u| u.as_f64().unwrap() <= 1.0 + 1e-9));
    assert_eq!(v["limit_violations"], 0);
    assert!(v["fallbacks"].as_u64().is_some());
    for key in [
        "iterations_mean",
        "step_us_p50",
        "step_us_p99",
        "step_us_max",
    ] {
        assert!(
            v["solver"][key].as_f64().is_some_and(|x| x > 0.0),
            "solver.{key}"
        );
    }
    assert_eq!(v["solver"]["failures"], 0);
    assert_quality(&v, &HEXAPOD_DOFS);
    // The vehicle's cornering has content above 3 Hz only from its onsets,
    // and the simulator's tilt coordination rotates it a little.
    assert!(v["smoothness"]["f_hf"].as_f64().unwrap() > 0.0);
    let csv = std::fs::read_to_string(dir.join("hexapod_corner_rti.csv")).unwrap();
    assert_eq!(csv.lines().count() as u64, steps + 1);
    assert!(dir.join("hexapod_corner_rti_cues.png").exists());
    assert!(dir.join("hexapod_corner_rti_perceived.png").exists());
    std::fs::remove_dir_all(&dir).ok();
}

/// `--objective perceived` (and the `[mpc]` key) is said in the summary,
/// and cues better than the physical objective on the perceived RMSE of
/// specific force, its own metric; a bad objective is an input error.
#[test]
fn perceived_objective_flag() {
    let dir = std::env::temp_dir().join(format!("cuegen-cue-perc-{}", std::process::id()));
    let run = |objective: &str| {
        json(&[
            "cue",
            "--preset",
            "hexapod",
            "--scenario",
            "corner",
            "--objective",
            objective,
            "--json",
            "--out",
            dir.to_str().unwrap(),
        ])
    };
    let (physical, perceived) = (run("physical"), run("perceived"));
    assert_eq!(perceived["objective"], "perceived");
    let f = |v: &serde_json::Value| {
        ["f_x", "f_y", "f_z"]
            .iter()
            .map(|k| v["perceived"]["rmse"][k].as_f64().unwrap().powi(2))
            .sum::<f64>()
    };
    assert!(f(&perceived) < f(&physical), "{perceived} vs {physical}");
    assert_eq!(perceived["limit_violations"], 0);
    // Each run keeps its own files.
    for stem in ["hexapod_corner_rti", "hexapod_corner_rti-perceived"] {
        assert!(dir.join(format!("{stem}.csv")).exists(), "{stem}.csv");
        assert!(
            dir.join(format!("{stem}_cues.png")).exists(),
            "{stem}_cues.png"
        );
    }
    // The washout tracks the physical cues whatever the flag says.
    let washout = json(&[
        "cue",
        "--preset",
        "hexapod",
        "--scenario",
        "lane-change",
        "--mode",
        "washout",
        "--objective",
        "perceived",
        "--json",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(washout["objective"], "physical");
    std::fs::remove_dir_all(&dir).ok();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_cuegen"))
        .args(["cue", "--preset", "hexapod", "--scenario", "corner"])
        .args(["--objective", "felt", "--json"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("perceived"), "{err}");
}

#[test]
fn false_rotation_threshold_flag() {
    let dir = std::env::temp_dir().join(format!("cuegen-cue-fr-{}", std::process::id()));
    let run = |deg: &str| {
        json(&[
            "cue",
            "--preset",
            "hexapod",
            "--scenario",
            "lane-change",
            "--json",
            "--false-rotation-threshold",
            deg,
            "--out",
            dir.to_str().unwrap(),
        ])
    };
    let total = |v: &serde_json::Value| -> f64 {
        v["false_rotation_s"]
            .as_object()
            .unwrap()
            .values()
            .map(|x| x.as_f64().unwrap())
            .sum()
    };
    // At 0 °/s every step with any rate error counts: most of the 9 s.
    let (strict, default) = (run("0"), run("3"));
    assert!(total(&strict) > 5.0, "{}", strict["false_rotation_s"]);
    assert!(total(&strict) > total(&default));
    let out = Command::new(env!("CARGO_BIN_EXE_cuegen"))
        .args(["cue", "--preset", "hexapod", "--scenario", "corner"])
        .args(["--false-rotation-threshold", "-1"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--false-rotation-threshold"));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn compare_cueing_runs() {
    let dir = std::env::temp_dir().join(format!("cuegen-compare-json-{}", std::process::id()));
    let v = json(&[
        "compare",
        "cueing",
        "--preset",
        "hexapod",
        "--scenario",
        "braking",
        "--json",
        "--out",
        dir.to_str().unwrap(),
    ]);
    let runs = v["runs"].as_array().expect("runs");
    assert_eq!(runs.len(), 6, "one run per mode");
    let modes: Vec<&str> = runs.iter().map(|r| r["mode"].as_str().unwrap()).collect();
    assert!(modes.contains(&"washout") && modes.contains(&"washout-oracle"));
    for r in runs {
        assert!(r["rmse"]["f_x"].as_f64().is_some_and(f64::is_finite));
        assert_quality(r, &HEXAPOD_DOFS);
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// `--mode` (repeatable) runs only the modes named, in the MPC-first
/// order of every mode, and their figure overlays just those.
#[test]
fn compare_cueing_runs_only_the_modes_asked() {
    let dir = std::env::temp_dir().join(format!("cuegen-compare-modes-{}", std::process::id()));
    let v = json(&[
        "compare",
        "cueing",
        "--preset",
        "hexapod",
        "--scenario",
        "braking",
        "--mode",
        "washout",
        "--mode",
        "rti",
        "--json",
        "--out",
        dir.to_str().unwrap(),
    ]);
    let runs = v["runs"].as_array().expect("runs");
    let modes: Vec<&str> = runs.iter().map(|r| r["mode"].as_str().unwrap()).collect();
    assert_eq!(modes, ["rti", "washout"]);
    assert!(dir.join("cueing_hexapod_braking.png").is_file());
    std::fs::remove_dir_all(&dir).ok();
}

/// One row per horizon, all solved by Clarabel.
#[test]
fn bench_mpc_rows_at_20_hz() {
    let v = json(&[
        "bench",
        "--json",
        "--seconds",
        "0.001",
        "--preset",
        "hexapod",
        "--profile",
        "20hz",
    ]);
    let rows = v["mpc"].as_array().expect("mpc");
    let cases: Vec<(u64, &str)> = rows
        .iter()
        .map(|r| {
            (
                r["horizon"].as_u64().unwrap(),
                r["solver"].as_str().unwrap(),
            )
        })
        .collect();
    let expected: Vec<(u64, &str)> = [20, 40, 80].map(|n| (n, "riccati")).to_vec();
    assert_eq!(cases, expected);
    for r in rows {
        assert_eq!(r["chain"], "hexapod");
        assert_eq!(r["dt"], 0.05);
        assert_eq!(r["leg_rows"], false, "the hexapod has no geometry");
        assert!(r["fallbacks"].as_u64().is_some(), "fallbacks: {r}");
        for key in ["step_us_p50", "step_us_p99", "f_rmse", "omega_rmse"] {
            assert!(r[key].as_f64().is_some_and(|x| x > 0.0), "{key}: {r}");
        }
        // Iterations per step: every step solves, the median at most the
        // 99th percentile.
        let (p50, p99) = (
            r["iterations_p50"].as_u64().unwrap(),
            r["iterations_p99"].as_u64().unwrap(),
        );
        assert!(1 <= p50 && p50 <= p99, "iterations: {r}");
        assert!(r["iterations_mean"].as_f64().unwrap() >= 1.0, "{r}");
        assert_quality(r, &HEXAPOD_DOFS);
    }
}

/// `--leg-rows on --leg-rows off` times each case twice, back to back, on
/// a chain with a hexapod geometry: the rows differ in `leg_rows` and in
/// what was measured, not in the case.
#[test]
fn bench_mpc_rows_with_and_without_leg_rows() {
    let v = json(&[
        "bench",
        "--json",
        "--seconds",
        "0.001",
        "--preset",
        "moog-class",
        "--profile",
        "20hz",
        "--leg-rows",
        "on",
        "--leg-rows",
        "off",
    ]);
    let rows = v["mpc"].as_array().expect("mpc");
    let cases: Vec<(u64, bool)> = rows
        .iter()
        .map(|r| {
            (
                r["horizon"].as_u64().unwrap(),
                r["leg_rows"].as_bool().unwrap(),
            )
        })
        .collect();
    let expected: Vec<(u64, bool)> = [20, 40, 80]
        .into_iter()
        .flat_map(|n| [(n, true), (n, false)])
        .collect();
    assert_eq!(cases, expected);
    for pair in rows.chunks(2) {
        let keys = [
            "chain",
            "solver",
            "dt",
            "horizon",
            "blocking",
            "intervals",
            "stages",
            "steps",
            "pipelined",
            "realtime",
        ];
        for key in keys {
            assert_eq!(pair[0][key], pair[1][key], "{key}");
        }
        // `intervals` is the first name of `stages`.
        assert_eq!(pair[0]["intervals"], pair[0]["stages"]);
        assert!(pair[0]["stages"].as_u64().is_some_and(|m| m > 0));
        for r in pair {
            assert_eq!(r["chain"], "moog-class");
            assert!(r["fallbacks"].as_u64().is_some(), "fallbacks: {r}");
            assert!(r["step_us_p50"].as_f64().is_some_and(|x| x > 0.0), "{r}");
            assert_quality(r, &HEXAPOD_DOFS);
        }
    }
}

/// `eval --json` adds the legs of a chain with a hexapod geometry (the
/// generated preset and the tape of its config alike), equal to the
/// geometry's inverse kinematics, and omits them for a chain without one.
#[test]
fn eval_leg_fields() {
    let q = [0.05, -0.02, 0.03, 0.1, -0.05, 0.08];
    let q_arg = q.map(|v| v.to_string()).join(",");
    let config = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/kinematics-gen/configs/moog-class.toml"
    );
    let geometry = kinematics_gen::Preset::MoogClass
        .chain()
        .hexapod_geometry()
        .unwrap()
        .clone();
    let want = geometry.leg_lengths(&q);
    for source in [["--preset", "moog-class"], ["--config", config]] {
        let v = json(&[&["eval", "--json", "--q", &q_arg][..], &source].concat());
        let lengths: Vec<f64> =
            serde_json::from_value(v["leg_lengths"].clone()).expect("leg_lengths");
        for (l, w) in lengths.iter().zip(want) {
            assert!((l - w).abs() < 1e-12, "{source:?}: {l} vs {w}");
        }
        let jac = v["leg_jacobian"].as_array().expect("leg_jacobian");
        assert_eq!(jac.len(), 6);
        for row in jac {
            let row = row.as_array().unwrap();
            assert_eq!(row.len(), 18, "the columns of `jacobian`");
            assert!(
                row[6..].iter().all(|x| x.as_f64() == Some(0.0)),
                "legs depend on q only"
            );
            assert!(row[..6].iter().any(|x| x.as_f64().unwrap().abs() > 0.1));
        }
    }
    let v = json(&["eval", "--json", "--preset", "hexapod"]);
    assert!(v.get("leg_lengths").is_none() && v.get("leg_jacobian").is_none());
}

/// `legs --json`: the single-DoF reach of moog-class, each end stopped by
/// a leg, its box limits just inside; a chain without a geometry is an
/// input error.
#[test]
fn legs_reach() {
    let dir = std::env::temp_dir().join(format!("cuegen-legs-{}", std::process::id()));
    let v = json(&[
        "legs",
        "--preset",
        "moog-class",
        "--json",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!((v["stroke"].as_f64().unwrap() - 0.32).abs() < 1e-12);
    let dofs = v["dofs"].as_array().unwrap();
    assert_eq!(dofs.len(), 6);
    for d in dofs {
        let f = |k: &str| d[k].as_f64().unwrap();
        assert!(f("reach_min") < 0.0 && f("reach_max") > 0.0, "{d}");
        assert!(
            f("box_min") >= f("reach_min") && f("box_max") <= f("reach_max"),
            "{d}"
        );
        let tol = if d["unit"] == "m" { 1e-4 } else { 0.01 };
        assert!(
            f("box_min") - f("reach_min") < tol && f("reach_max") - f("box_max") < tol,
            "{d}"
        );
        assert!(d["stop_min"].as_str().unwrap().starts_with("leg_"), "{d}");
        assert!(f("velocity") > 0.0 && f("acceleration") > 0.0);
    }
    assert!(dir.join("moog-class_legs.png").exists());
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_cuegen"))
        .args([
            "legs",
            "--preset",
            "hexapod",
            "--out",
            dir.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no [hexapod_geometry]"));
}

/// `cue` on a chain with a hexapod geometry: `max_leg_use` per leg (inside
/// the stroke), the CSV's `l_1 … l_6` equal to the geometry's inverse
/// kinematics at the row's pose; none of it without a geometry.
#[test]
fn cue_leg_fields() {
    let dir = std::env::temp_dir().join(format!("cuegen-cue-legs-{}", std::process::id()));
    let out = dir.to_str().unwrap();
    let v = json(&[
        "cue",
        "--preset",
        "moog-class",
        "--scenario",
        "lane-change",
        "--json",
        "--out",
        out,
    ]);
    let legs = v["max_leg_use"].as_object().expect("max_leg_use");
    assert_eq!(legs.len(), 6);
    for (name, u) in legs {
        let u = u.as_f64().unwrap();
        assert!(
            name.starts_with("leg_") && u > 0.05 && u <= 1.0,
            "{name}: {u}"
        );
    }
    assert_eq!(v["limit_violations"], 0);
    let csv = std::fs::read_to_string(dir.join("moog-class_lane-change_rti.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let geometry = kinematics_gen::Preset::MoogClass
        .chain()
        .hexapod_geometry()
        .unwrap()
        .clone();
    for line in lines.step_by(37) {
        let cells: Vec<f64> = line
            .split(',')
            .map(|c| c.parse().unwrap_or(f64::NAN))
            .collect();
        let pose: [f64; 6] =
            ["x_h", "y_h", "z_h", "phi", "theta", "psi"].map(|d| cells[col(&format!("q_{d}"))]);
        let want = geometry.leg_lengths(&pose);
        for (i, w) in want.iter().enumerate() {
            let l = cells[col(&format!("l_{}", i + 1))];
            assert!((l - w).abs() < 1e-12, "l_{}: {l} vs {w}", i + 1);
        }
    }
    let v = json(&[
        "cue",
        "--preset",
        "hexapod",
        "--scenario",
        "lane-change",
        "--json",
        "--out",
        out,
    ]);
    assert!(v.get("max_leg_use").is_none());
}

/// `cue --solver clarabel` names the solver in the `"solver"` object and
/// runs without a fallback; without the flag the solver is the default
/// (riccati).
#[test]
fn cue_solver_flag() {
    let dir = std::env::temp_dir().join(format!("cuegen-cue-solver-{}", std::process::id()));
    let out = dir.to_str().unwrap();
    let v = json(&[
        "cue",
        "--preset",
        "hexapod",
        "--scenario",
        "braking",
        "--solver",
        "clarabel",
        "--json",
        "--out",
        out,
    ]);
    assert_eq!(v["solver"]["name"], "clarabel");
    assert_eq!(v["fallbacks"], 0);
    assert_eq!(v["limit_violations"], 0);
    let v = json(&[
        "cue",
        "--preset",
        "hexapod",
        "--scenario",
        "braking",
        "--json",
        "--out",
        out,
    ]);
    assert_eq!(v["solver"]["name"], "riccati");
}
