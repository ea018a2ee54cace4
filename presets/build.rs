//! Generates every preset chain in every variant into `OUT_DIR/presets.rs`.
//! The presets' TOML files are compiled into kinematics-gen (this script's
//! build-dependency), so cargo reruns the script whenever they change.
fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    if let Err(e) = kinematics_gen::compile_presets("presets.rs") {
        panic!("generating the preset chains failed: {e}");
    }
}
