//! `include/cuegen.h` is what cbindgen generates from the sources now;
//! `CUEGEN_UPDATE_HEADER=1 cargo test -p cuegen-capi --test it header`
//! rewrites it.

use std::path::Path;

#[test]
fn header_is_current() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let config = cbindgen::Config::from_file(dir.join("cbindgen.toml")).unwrap();
    let mut generated = Vec::new();
    cbindgen::Builder::new()
        .with_crate(dir)
        .with_config(config)
        .generate()
        .expect("cbindgen parses the crate")
        .write(&mut generated);
    let generated = String::from_utf8(generated).unwrap();
    let path = dir.join("include/cuegen.h");
    if std::env::var_os("CUEGEN_UPDATE_HEADER").is_some() {
        std::fs::write(&path, &generated).unwrap();
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        committed == generated,
        "{} is stale: run `CUEGEN_UPDATE_HEADER=1 cargo test -p cuegen-capi --test it header`",
        path.display()
    );
    for name in [
        "typedef struct cuegen_chain cuegen_chain;",
        "typedef struct cuegen_mpc cuegen_mpc;",
        "int32_t cuegen_chain_open(const char *preset_or_config_path, cuegen_chain **out);",
        "const char *cuegen_last_error(void);",
        "double qdd[CUEGEN_MAX_DOF];",
        "CUEGEN_ERROR_NULL_POINTER = 1",
    ] {
        assert!(generated.contains(name), "header lacks `{name}`");
    }
}
