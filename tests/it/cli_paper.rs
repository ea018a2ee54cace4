//! `cuegen paper` as a user runs it: the JSON contract, the files written.
use std::process::Command;

#[test]
fn paper_json_and_files() {
    let dir = std::env::temp_dir().join(format!("cuegen-paper-{}", std::process::id()));
    let out = Command::new(env!("CARGO_BIN_EXE_cuegen"))
        .args(["paper", "--json", "--out"])
        .arg(&dir)
        .output()
        .expect("cuegen runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("one JSON object");
    let conditions = v["conditions"].as_array().expect("conditions");
    assert_eq!(conditions.len(), 5);
    for (c, (name, yaw, amp)) in conditions.iter().zip([
        ("C1", "none", 0.0),
        ("C2", "below", 20.0),
        ("C3", "below", 180.0),
        ("C4", "above", 20.0),
        ("C5", "above", 180.0),
    ]) {
        assert_eq!(c["name"], name);
        assert_eq!(c["yaw_drive"], yaw);
        assert_eq!(c["yaw_amplitude_deg"], amp);
        let max_norm = c["max_norm"].as_f64().expect("max_norm");
        assert_eq!(
            (max_norm * 100.0).round() / 100.0,
            c["paper_value"].as_f64().unwrap()
        );
        for key in ["max_abs", "min", "max"] {
            assert_eq!(c[key].as_array().map(Vec::len), Some(3), "{key}");
        }
        let max_abs: Vec<f64> = c["max_abs"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        assert!(max_abs.iter().all(|&m| m <= max_norm + 1e-12));
    }
    let sweep = &v["sweep"];
    assert_eq!(sweep["amplitude_deg"].as_array().map(Vec::len), Some(181));
    assert_eq!(sweep["below"].as_array().map(Vec::len), Some(181));
    assert_eq!(sweep["above"].as_array().map(Vec::len), Some(181));
    for stem in ["fig4_forcing", "fig5_delta_f", "fig6_sweep", "variants"] {
        for ext in ["svg", "png"] {
            let path = dir.join(format!("{stem}.{ext}"));
            assert!(
                std::fs::metadata(&path)
                    .map(|m| m.len() > 1000)
                    .unwrap_or(false),
                "{}",
                path.display()
            );
        }
    }
    let csv = std::fs::read_to_string(dir.join("fig6_sweep.csv")).expect("sweep CSV");
    assert_eq!(csv.lines().next(), Some("amplitude_deg,below,above"));
    assert_eq!(csv.lines().count(), 182);
    std::fs::remove_dir_all(&dir).ok();
}
