//! Bad input on the command line: each case exits with code 2 and a message
//! that names the place and what would be valid.
use std::path::PathBuf;
use std::process::{Command, Output};

fn cuegen(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_cuegen"))
        .args(args)
        .output()
        .expect("cuegen runs")
}

fn temp_file(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("cuegen-cli-errors-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

/// Asserts exit code 2 and that stderr contains every `needle`.
fn fails_with(args: &[&str], needles: &[&str]) {
    let out = cuegen(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    for n in needles {
        assert!(err.contains(n), "{args:?}: `{n}` not in: {err}");
    }
    assert!(
        out.stdout.is_empty(),
        "{args:?}: nothing on stdout on error"
    );
}

#[test]
fn unknown_preset_lists_the_valid_ones() {
    fails_with(
        &["eval", "--preset", "ruby"],
        &["unknown preset `ruby`", "sapphire-space"],
    );
}

#[test]
fn unknown_variant_lists_the_valid_ones() {
    fails_with(
        &["eval", "--preset", "hexapod", "--variant", "fast"],
        &["unknown variant `fast`", "small-angle"],
    );
}

#[test]
fn preset_and_config_are_exclusive() {
    fails_with(
        &["eval", "--preset", "hexapod", "--config", "x.toml"],
        &["cannot be used with"],
    );
}

#[test]
fn wrong_number_of_positions_names_the_dofs() {
    fails_with(
        &["eval", "--preset", "hexapod", "--q", "1,2"],
        &["--q: 2 values given", "6 DoFs", "x_h,y_h,z_h,phi,theta,psi"],
    );
}

#[test]
fn non_numeric_position_names_the_value() {
    fails_with(
        &["eval", "--preset", "hexapod", "--qd", "0,0,abc,0,0,0"],
        &["--qd: value 3 (`abc`) is not a number"],
    );
}

#[test]
fn non_finite_position_is_rejected() {
    fails_with(
        &["eval", "--preset", "hexapod", "--qdd", "0,0,0,inf,0,0"],
        &["--qdd: value 4 (phi) must be finite"],
    );
}

#[test]
fn missing_config_file_names_the_path() {
    fails_with(
        &["eval", "--config", "/nonexistent/sim.toml"],
        &["/nonexistent/sim.toml"],
    );
}

#[test]
fn config_error_names_file_line_and_field() {
    let path = temp_file(
        "bad-range.toml",
        "name = \"t\"\n[[stages]]\nkind = \"yaw-drive\"\n[limits]\npsi_d = { position = [10, -10], velocity = 60, acceleration = 120 }\n",
    );
    let p = path.to_str().unwrap();
    fails_with(
        &["eval", "--config", p],
        &[&format!("{p}:5:"), "limits.psi_d.position", "min"],
    );
}

#[test]
fn unknown_stage_in_config() {
    let path = temp_file(
        "bad-stage.toml",
        "name = \"t\"\n[[stages]]\nkind = \"gantry\"\n[limits]\n",
    );
    let p = path.to_str().unwrap();
    fails_with(
        &["generate", "--config", p],
        &[&format!("{p}:3:"), "unknown stage `gantry`", "hexapod"],
    );
}

#[test]
fn unknown_scenario_lists_the_valid_ones() {
    fails_with(
        &["cue", "--preset", "hexapod", "--scenario", "drift"],
        &["drift", "lane-change"],
    );
}

#[test]
fn csv_without_gravity_is_rejected_with_its_line() {
    let path = temp_file(
        "no-gravity.csv",
        "t,f_x,f_y,f_z,omega_x,omega_y,omega_z\n0,0,0,0,0,0,0\n1,0.5,0,0,0,0,0\n2,0,0,0,0,0,0\n",
    );
    let p = path.to_str().unwrap();
    fails_with(
        &["cue", "--preset", "hexapod", "--input", p],
        &[p, "f_z", "gravity"],
    );
}

#[test]
fn csv_with_decreasing_time_names_the_line() {
    let path = temp_file(
        "time.csv",
        "t,f_x,f_y,f_z,omega_x,omega_y,omega_z\n0,0,0,9.81,0,0,0\n1,0,0,9.81,0,0,0\n0.5,0,0,9.81,0,0,0\n",
    );
    let p = path.to_str().unwrap();
    fails_with(
        &["cue", "--preset", "hexapod", "--input", p],
        &[&format!("{p}:4"), "t"],
    );
}

#[test]
fn invalid_controller_step_is_an_input_error() {
    fails_with(
        &[
            "cue",
            "--preset",
            "hexapod",
            "--scenario",
            "corner",
            "--dt",
            "-0.1",
        ],
        &["dt"],
    );
}

/// A QP grid that does not sum to the horizon, or does not parse, is an
/// input error naming what would be valid.
#[test]
fn invalid_blocking_is_an_input_error() {
    let cue = ["cue", "--preset", "hexapod", "--scenario", "corner"];
    fails_with(
        &[&cue[..], &["--horizon", "10", "--blocking", "1,2,3"]].concat(),
        &["blocking", "must sum to the horizon N"],
    );
    fails_with(
        &[&cue[..], &["--blocking", "1,x"]].concat(),
        &["expected uniform, growing, growing:R or block lengths"],
    );
    fails_with(
        &[&cue[..], &["--blocking", "growing:0"]].concat(),
        &["at least once"],
    );
}

#[test]
fn bench_rejects_non_positive_duration() {
    fails_with(
        &["bench", "--seconds", "0"],
        &["--seconds must be finite and > 0 s"],
    );
}

#[test]
fn missing_subcommand_is_a_usage_error() {
    let out = cuegen(&[]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("Usage"));
}

#[test]
fn closed_stdout_is_not_an_error() {
    // `cuegen eval … | head -1`: the pipe closes early; the tool still
    // exits 0 without a panic message.
    use std::io::Read;
    use std::process::Stdio;
    let mut child = Command::new(env!("CARGO_BIN_EXE_cuegen"))
        .args(["eval", "--preset", "sapphire-space"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let status = child.wait().unwrap();
    let mut err = String::new();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut err)
        .unwrap();
    assert!(status.success(), "{err}");
    assert!(!err.contains("panicked"), "{err}");
}

/// A chain of `dof` prismatic joints along x (`j0`, `j1`, …).
fn rail_config(name: &str, dof: usize) -> PathBuf {
    let mut text = format!("name = \"{name}\"\n");
    for i in 0..dof {
        text += &format!("[[stages]]\nkind = \"prismatic\"\nname = \"j{i}\"\naxis = [1, 0, 0]\n");
    }
    text += "[limits]\n";
    for i in 0..dof {
        text += &format!("j{i} = {{ position = 1.0, velocity = 1.0, acceleration = 2.0 }}\n");
    }
    temp_file(&format!("{name}.toml"), &text)
}

/// Input errors that used to exit 1: a chain the controller cannot run is
/// bad input.
#[test]
fn washout_on_a_chain_without_its_stages_is_an_input_error() {
    let path = rail_config("rail", 1);
    let p = path.to_str().unwrap();
    let cue = [
        "cue",
        "--config",
        p,
        "--scenario",
        "corner",
        "--mode",
        "washout",
    ];
    fails_with(
        &cue,
        &[
            "washout filter cannot drive this chain",
            "xy-drive, a yaw-drive or a hexapod",
        ],
    );
}

#[test]
fn more_dofs_than_the_mpc_holds_is_an_input_error() {
    let path = rail_config("rail17", 17);
    let p = path.to_str().unwrap();
    fails_with(
        &["cue", "--config", p, "--scenario", "corner"],
        &["17 DoF", "at most 16"],
    );
}

/// A step outside the one dt range (mpc::DT_RANGE) fails as the settings
/// are validated, before any reference is sampled at it.
#[test]
fn a_step_the_scenarios_cannot_be_sampled_at_is_an_input_error() {
    let dt = ["--dt", "0.00005"];
    fails_with(
        &[&["soak", "--preset", "hexapod", "--minutes", "1"][..], &dt].concat(),
        &["`dt` = 0.00005", "must be in [1e-4, 1] s"],
    );
    fails_with(
        &[
            &[
                "compare",
                "cueing",
                "--preset",
                "hexapod",
                "--scenario",
                "corner",
            ][..],
            &dt,
        ]
        .concat(),
        &["`dt` = 0.00005", "must be in [1e-4, 1] s"],
    );
    fails_with(
        &[
            "cue",
            "--preset",
            "hexapod",
            "--scenario",
            "corner",
            "--dt",
            "0.00005",
        ],
        &["`dt` = 0.00005", "must be in [1e-4, 1] s"],
    );
}

/// An invalid `[mpc]` table names the file, line and field.
#[test]
fn mpc_table_error_names_file_line_and_field() {
    let path = temp_file(
        "bad-mpc.toml",
        "name = \"t\"\n[[stages]]\nkind = \"hexapod\"\n[limits]\n\
         x_h = { position = 0.3, velocity = 0.5, acceleration = 5 }\n\
         y_h = { position = 0.3, velocity = 0.5, acceleration = 5 }\n\
         z_h = { position = 0.3, velocity = 0.5, acceleration = 5 }\n\
         phi = { position = 20, velocity = 30, acceleration = 300 }\n\
         theta = { position = 20, velocity = 30, acceleration = 300 }\n\
         psi = { position = 20, velocity = 30, acceleration = 300 }\n\
         [mpc]\nhorizon = 20\n[mpc.weights]\ninput = 0\n",
    );
    let p = path.to_str().unwrap();
    fails_with(
        &["cue", "--config", p, "--scenario", "corner"],
        &[&format!("{p}:14:9"), "mpc.weights.input", "must be > 0"],
    );
}

#[test]
fn controller_flags_out_of_range_are_input_errors() {
    let cue = ["cue", "--preset", "hexapod", "--scenario", "corner"];
    fails_with(
        &[&cue[..], &["--weight", "speed=3"]].concat(),
        &["unknown weight `speed`", "input_rate"],
    );
    fails_with(
        &[&cue[..], &["--weight", "body_rate=1,2"]].concat(),
        &["weight `body_rate` takes 3 value(s), got 2"],
    );
    fails_with(
        &[&cue[..], &["--deadline", "0"]].concat(),
        &["--deadline must be finite and > 0 ms"],
    );
    // The mode is set on the validated settings; the rule tying it to the
    // objective still holds.
    fails_with(
        &[&cue[..], &["--mode", "sqp", "--objective", "perceived"]].concat(),
        &["objective", "perceived needs mode rti, lti or mrp"],
    );
    fails_with(
        &[&cue[..], &["--output-rate", "-5"]].concat(),
        &["--output-rate must be finite and > 0 Hz"],
    );
    // One rule (mpc::check_positive) for every such flag: infinity and NaN
    // fail as zero does.
    for bad in ["inf", "NaN"] {
        fails_with(
            &[&cue[..], &["--deadline", bad]].concat(),
            &["--deadline must be finite and > 0 ms"],
        );
        fails_with(
            &[&cue[..], &["--output-rate", bad]].concat(),
            &["--output-rate must be finite and > 0 Hz"],
        );
    }
    fails_with(
        &[
            "serve",
            "--preset",
            "hexapod",
            "--listen",
            "127.0.0.1:0",
            "--send",
            "127.0.0.1:9",
            "--output-rate",
            "30",
        ],
        &["output rate 30 Hz is not a whole multiple (≥ 1) of the controller's 20 Hz (dt 0.05 s)"],
    );
}

/// `serve`'s sender flags: a bad `--allow`, `any` with addresses, a
/// silence out of range, key files too short or missing; each names the
/// flag or the file and what is wrong.
#[test]
fn serve_sender_flags_are_checked() {
    let serve = [
        "serve",
        "--preset",
        "hexapod",
        "--listen",
        "127.0.0.1:0",
        "--send",
        "127.0.0.1:9",
    ];
    fails_with(
        &[&serve[..], &["--allow", "10.0.0.0/40"]].concat(),
        &["--allow", "prefix /40 is longer than the address (32 bits)"],
    );
    fails_with(
        &[&serve[..], &["--allow", "rig.lan"]].concat(),
        &["`rig.lan` is not an IP address, a network ADDR/PREFIX or `any`"],
    );
    fails_with(
        &[&serve[..], &["--allow", "any", "--allow", "10.0.0.1"]].concat(),
        &["--allow: `any` admits every sender"],
    );
    fails_with(
        &[&serve[..], &["--silence", "0"]].concat(),
        &["--silence must be finite and > 0 s"],
    );
    let dir = std::env::temp_dir().join(format!("cuegen-cli-errors-key-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let short = dir.join("short.key");
    std::fs::write(&short, [7u8; 16]).unwrap();
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(&short, std::fs::Permissions::from_mode(0o600)).unwrap();
    let short = short.to_str().unwrap();
    fails_with(
        &[&serve[..], &["--key", short]].concat(),
        &[short, "16 bytes of key, expected 32"],
    );
    let missing = dir.join("missing.key");
    let missing = missing.to_str().unwrap();
    fails_with(
        &[&serve[..], &["--key", missing]].concat(),
        &[missing, "No such file"],
    );
}

/// A command that uses no controller does not read the `[mpc]` and
/// `[washout]` tables, so their errors do not stop it; `cue`, which uses
/// them, still names the file, line and field.
#[test]
fn unused_tables_do_not_stop_generate_or_eval() {
    let chain = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/kinematics-gen/configs/hexapod.toml"
    ))
    .unwrap();
    let path = temp_file(
        "bad-tables.toml",
        &format!(
            "{}\n[mpc]\nbogus = 2\n",
            chain.replace("[washout]\n", "[washout]\nbogus_key = 1\n")
        ),
    );
    let p = path.to_str().unwrap();
    for args in [
        &["generate", "--config", p][..],
        &["eval", "--config", p][..],
    ] {
        let out = cuegen(args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{args:?}: {err}");
        assert!(!out.stdout.is_empty(), "{args:?}");
    }
    fails_with(
        &["cue", "--config", p, "--scenario", "braking"],
        &[p, "mpc.bogus"],
    );
}
