//! `examples/c/braking.c`, compiled with the system C compiler (`cc`)
//! against the static and against the dynamic library, runs the MPC in
//! closed loop on its braking manoeuvre: no error, no fallback, no limit
//! violation, and the braking force tracked.

use std::path::{Path, PathBuf};
use std::process::Command;

/// Where cargo put the static and dynamic library for this test: beside
/// the test executable (`target/<profile>/deps`, where `cargo test` builds
/// them), else one level up (where `cargo build -p cuegen-capi` puts them).
fn library_dir() -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    let deps = exe.parent().unwrap();
    if deps.join("libcuegen_capi.a").exists() {
        deps.to_owned()
    } else {
        deps.parent().unwrap().to_owned()
    }
}

/// The system libraries a Rust static library needs on Linux
/// (`rustc --print native-static-libs`).
const NATIVE_LIBS: [&str; 6] = ["-lgcc_s", "-lutil", "-lrt", "-lpthread", "-lm", "-ldl"];

fn compile(linkage: &str, out: &Path) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap();
    let lib = library_dir();
    let mut cc = Command::new(std::env::var("CC").unwrap_or_else(|_| "cc".into()));
    cc.args([
        "-std=c99",
        "-O2",
        "-Wall",
        "-Wextra",
        "-Werror",
        "-pedantic",
    ])
    .arg("-I")
    .arg(root.join("capi/include"))
    .arg(root.join("examples/c/braking.c"))
    .arg("-o")
    .arg(out);
    match linkage {
        "static" => cc.arg(lib.join("libcuegen_capi.a")),
        _ => cc
            .arg(format!("-L{}", lib.display()))
            .arg(format!("-Wl,-rpath,{}", lib.display()))
            .arg("-lcuegen_capi"),
    };
    cc.args(NATIVE_LIBS);
    let status = cc.status().expect("a C compiler `cc` on PATH");
    assert!(status.success(), "cc failed ({linkage}): {cc:?}");
}

fn run(exe: &Path, preset: &str) -> serde_json::Value {
    // `cargo test` puts `target/debug` on the loader's path, ahead of the
    // executable's run path, and a `libcuegen_capi.so` there is only as
    // new as the last `cargo build -p cuegen-capi`: load the one linked.
    let out = Command::new(exe)
        .arg(preset)
        .env("LD_LIBRARY_PATH", library_dir())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert_eq!(stdout.lines().count(), 1, "one line of JSON: {stdout}");
    serde_json::from_str(&stdout).unwrap()
}

#[test]
fn braking_example_runs_against_static_and_dynamic_library() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    let mut summaries = Vec::new();
    for linkage in ["static", "dynamic"] {
        let exe = dir.join(format!("braking-{linkage}"));
        compile(linkage, &exe);
        let ldd = Command::new("ldd").arg(&exe).output().unwrap();
        let linked = String::from_utf8_lossy(&ldd.stdout).contains("libcuegen_capi.so");
        assert_eq!(linked, linkage == "dynamic", "{linkage}");
        let s = run(&exe, "sapphire-space");
        assert_eq!(s["preset"], "sapphire-space");
        assert_eq!(s["dof"], 9);
        assert_eq!(s["steps"], 160);
        assert_eq!(s["errors"], 0, "{s}");
        assert_eq!(s["fallbacks"], 0, "{s}");
        assert_eq!(s["limit_violations"], 0, "{s}");
        assert_eq!(s["unknown_preset_code"], 3, "CUEGEN_ERROR_UNKNOWN_CHAIN");
        // Tracked: the error is well below the signal, the shapes agree,
        // and most of the 4 m/s² peak is rendered.
        let rmse = s["rmse_f_x"].as_f64().unwrap();
        let rms = s["rms_f_x_reference"].as_f64().unwrap();
        assert!(rmse < 0.5 * rms, "{s}");
        assert!(s["correlation_f_x"].as_f64().unwrap() > 0.8, "{s}");
        assert!(s["peak_f_x"].as_f64().unwrap() < -2.0, "{s}");
        summaries.push(s);
    }
    assert_eq!(
        summaries[0], summaries[1],
        "the same library, statically or dynamically linked"
    );
}
