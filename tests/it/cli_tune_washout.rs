//! `cuegen tune-washout`'s constraint flags: check drives, the rails' use
//! on named drives and the f_x ratio on named drives, in the table's
//! header; a drive name that is not a drive of the run is an input error
//! that lists them.
use std::process::{Command, Output};

fn cuegen(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_cuegen"))
        .args(args)
        .output()
        .expect("cuegen runs")
}

#[test]
fn constraint_flags_reach_the_search_and_the_table() {
    let out = cuegen(&[
        "tune-washout",
        "--preset",
        "hexapod",
        "--scenario",
        "corner",
        "--evaluations",
        "3",
        "--check-held=-3,0,5",
        "--max-fx-ratio",
        "held -3,0,5=2",
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        text.contains("# Checked (constraints, not in J) on held -3,0,5.\n"),
        "{text}"
    );
    assert!(
        text.contains(
            "# Required: f_x RMSE at most 2 of the reference's f_x RMS on held -3,0,5.\n"
        ),
        "{text}"
    );
    assert!(text.contains("\n[washout]\n"), "{text}");
}

#[test]
fn unknown_drive_names_list_the_drives() {
    for (flag, value) in [
        ("--rail-use-on", "braking"),
        ("--max-fx-ratio", "braking=0.9"),
    ] {
        let out = cuegen(&[
            "tune-washout",
            "--preset",
            "ruby-space",
            "--scenario",
            "corner",
            "--evaluations",
            "3",
            flag,
            value,
        ]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{flag}: {err}");
        assert!(
            err.contains("`braking` is not one of the drives: corner"),
            "{flag}: {err}"
        );
    }
    let out = cuegen(&["tune-washout", "--preset", "hexapod", "--check-held", "1,2"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("expected FX,FY,SECONDS"));
}
