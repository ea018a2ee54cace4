//! `compare kinematics` numbers are consistent: a variant identical to
//! `exact` shows zero error, the small-angle error vanishes at zero
//! amplitude and grows with it, and the CLI reports the same sweeps.
use cuegen::chain_source::ResolvedChain;
use cuegen::compare_kinematics::{sweeps, SweepKind};
use kinematics_gen::{Preset, Variant};

#[test]
fn hexapod_sweep_is_consistent() {
    let s = sweeps(&ResolvedChain::preset(Preset::Hexapod)).unwrap();
    assert_eq!(s.len(), 1, "a hexapod has no yaw-drive sweep");
    let sweep = &s[0];
    assert_eq!(sweep.kind, SweepKind::HexapodRotations);
    assert_eq!(
        sweep.amplitude_deg.len(),
        21,
        "0..=20° (the hexapod's limit)"
    );
    let paper = sweep
        .variants
        .iter()
        .find(|v| v.variant == Variant::Paper)
        .unwrap();
    // The paper variant is exact for a hexapod: bit-identical outputs.
    assert!(paper
        .f_crp_norm
        .iter()
        .chain(&paper.omega_norm)
        .all(|&e| e == 0.0));
    let small = sweep
        .variants
        .iter()
        .find(|v| v.variant == Variant::SmallAngle)
        .unwrap();
    assert_eq!(
        small.f_crp_norm[0], 0.0,
        "no rotation, no small-angle error"
    );
    assert!(small.f_crp_norm.windows(2).all(|w| w[1] > w[0]));
    // Second order in the angle: doubling 5° → 10° roughly quadruples it.
    let ratio = small.f_crp_norm[10] / small.f_crp_norm[5];
    assert!((3.0..5.0).contains(&ratio), "ratio {ratio}");
    assert_eq!(small.exceeds_f_norm(&sweep.amplitude_deg), Some(7.0));
}

#[test]
fn config_chain_through_the_tape_matches_the_preset() {
    let path = std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/kinematics-gen/configs/hexapod.toml"
    ));
    let runtime = sweeps(&ResolvedChain::config(path).unwrap()).unwrap();
    let preset = sweeps(&ResolvedChain::preset(Preset::Hexapod)).unwrap();
    assert_eq!(
        runtime, preset,
        "tape and generated code give identical sweeps"
    );
}
