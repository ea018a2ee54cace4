//! Generates the preset chains (every variant) into `OUT_DIR/presets.rs`.
fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    for preset in ["hexapod", "ruby-space", "sapphire-space"] {
        println!("cargo:rerun-if-changed=../configs/{preset}.toml");
    }
    if let Err(e) = kinematics_gen::compile_presets("presets.rs") {
        panic!("generating the preset chains failed: {e}");
    }
}
