//! Prints the generated source of a preset: `dump PRESET [VARIANT]`.
fn main() {
    let p: kinematics_gen::Preset = std::env::args().nth(1).unwrap().parse().unwrap();
    let v: kinematics_gen::Variant = std::env::args()
        .nth(2)
        .unwrap_or("exact".into())
        .parse()
        .unwrap();
    print!(
        "{}",
        kinematics_gen::generate_source(&p.chain(), v).unwrap()
    );
}
