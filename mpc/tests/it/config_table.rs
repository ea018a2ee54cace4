//! The `[mpc]` table of a configuration file: applied over the defaults,
//! accepted by the chain's parser, and every bad entry reported with the
//! file, line, column and field.

use std::path::Path;

use mpc::{Blocking, SettingsBuilder};

const BASE: &str = r#"name = "yaw-table"
[[stages]]
kind = "yaw-drive"
[limits]
psi_d = { position = 180, velocity = 60, acceleration = 120 }

[mpc]
horizon = 200
dt = 0.01
blocking = "growing:4"
false_rotation_limit = 2.0
solver_tolerance = 1e-6

[mpc.weights]
specific_force = [30, 30, 10]
input_rate = 0.5
"#;

fn error(text: &str) -> kinematics_gen::ConfigError {
    SettingsBuilder::from_config(text, Path::new("sim.toml"))
        .err()
        .unwrap_or_else(|| panic!("accepted:\n{text}"))
}

/// Line and column (1-based) of the first `at` on the line containing
/// `line_with`.
fn place(text: &str, line_with: &str, at: &str) -> (usize, usize) {
    let (i, line) = text
        .lines()
        .enumerate()
        .find(|(_, l)| l.contains(line_with))
        .expect("line present");
    (i + 1, line.find(at).expect("on the line") + 1)
}

#[test]
fn table_is_applied_over_the_defaults() {
    let s = SettingsBuilder::from_config(BASE, Path::new("sim.toml"))
        .unwrap()
        .build()
        .unwrap();
    assert_eq!((s.horizon(), s.dt()), (200, 0.01));
    assert_eq!(s.blocking(), &Blocking::Growing(4));
    assert_eq!(s.false_rotation_limit(), Some(2f64.to_radians()));
    assert_eq!(s.solver_tolerance(), 1e-6);
    let w = s.weights();
    assert_eq!(w.specific_force, [30.0, 30.0, 10.0]);
    assert_eq!(w.input_rate, 0.5);
    assert_eq!(w.body_rate, mpc::Weights::default().body_rate);
    // The chain's parser takes the file with its [mpc] table.
    let chain = kinematics_gen::parse_config(BASE, Path::new("sim.toml")).unwrap();
    assert_eq!(chain.name(), "yaw-table");
}

#[test]
fn objective_key_selects_the_perceived_objective() {
    let text = BASE.replace("solver_tolerance = 1e-6", "objective = \"perceived\"");
    let s = SettingsBuilder::from_config(&text, Path::new("sim.toml"))
        .unwrap()
        .build()
        .unwrap();
    assert_eq!(s.objective(), mpc::CueObjective::Perceived);
}

#[test]
fn no_table_gives_the_defaults() {
    let text = &BASE[..BASE.find("[mpc]").unwrap()];
    let s = SettingsBuilder::from_config(text, Path::new("sim.toml"))
        .unwrap()
        .build()
        .unwrap();
    assert_eq!(s, mpc::Settings::default());
}

#[test]
fn invalid_values_name_the_field() {
    for (from, to, line_with, at, field) in [
        (
            "horizon = 200",
            "horizon = 0",
            "horizon",
            "0",
            "mpc.horizon",
        ),
        ("dt = 0.01", "dt = 2.0", "dt =", "2.0", "mpc.dt"),
        (
            "input_rate = 0.5",
            "input_rate = -1",
            "input_rate",
            "-1",
            "mpc.weights.input_rate",
        ),
        (
            "specific_force = [30, 30, 10]",
            "specific_force = [30, -30, 10]",
            "specific_force",
            "[",
            "mpc.weights.specific_force[1]",
        ),
        (
            "= 2.0\n",
            "= -2.0\n",
            "false_rotation_limit",
            "-2.0",
            "mpc.false_rotation_limit",
        ),
        (
            "\"growing:4\"",
            "\"1,x\"",
            "blocking",
            "\"1,x\"",
            "mpc.blocking",
        ),
        (
            "\"growing:4\"",
            "\"1,2\"",
            "blocking",
            "\"1,2\"",
            "mpc.blocking",
        ),
        (
            "solver_tolerance = 1e-6",
            "solver_tolerance = 1e-6\nobjective = \"felt\"",
            "objective",
            "\"felt\"",
            "mpc.objective",
        ),
    ] {
        let text = BASE.replacen(from, to, 1);
        let e = error(&text);
        let (line, column) = place(&text, line_with, at);
        assert_eq!(
            (e.line, e.column, e.field.as_str()),
            (line, column, field),
            "{e}"
        );
        assert!(
            e.to_string()
                .starts_with(&format!("sim.toml:{line}:{column}: {field}: ")),
            "{e}"
        );
    }
}

#[test]
fn unknown_keys_and_wrong_types_are_located() {
    let text = BASE.replacen("horizon = 200", "horizon = 200\nhorizn = 3", 1);
    let e = error(&text);
    assert_eq!(
        (e.line, e.field.as_str()),
        (place(&text, "horizn", "h").0, "mpc.horizn"),
        "{e}"
    );
    assert!(e.message.contains("unknown field `horizn`"), "{e}");
    let text = BASE.replacen("input_rate = 0.5", "input_rate = \"high\"", 1);
    let e = error(&text);
    let (line, column) = place(&text, "input_rate", "\"high\"");
    assert_eq!(
        (e.line, e.column, e.field.as_str()),
        (line, column, "mpc.weights.input_rate"),
        "{e}"
    );
}
