//! The JSON contracts of `cuegen bench` and `cuegen cue`, as scripts parse
//! them.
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

#[test]
fn bench_eval_rows() {
    let v = json(&["bench", "--json", "--skip-mpc", "--seconds", "0.001"]);
    let rows = v["eval"].as_array().expect("eval");
    assert_eq!(rows.len(), 18, "3 presets x 3 variants x 2 backends");
    for r in rows {
        assert!(["hexapod", "ruby-space", "sapphire-space"].contains(&r["chain"].as_str().unwrap()));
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
    let csv = std::fs::read_to_string(dir.join("hexapod_corner_rti.csv")).unwrap();
    assert_eq!(csv.lines().count() as u64, steps + 1);
    assert!(dir.join("hexapod_corner_rti_cues.png").exists());
    std::fs::remove_dir_all(&dir).ok();
}
