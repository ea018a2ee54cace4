//! The generated module of each preset's exact variant is committed in
//! `tests/fixtures/<preset>_exact.rs` (what `cuegen generate --preset
//! <preset>` prints), so that a reviewer sees generated code in the tree;
//! these tests keep the files up to date. Run with `UPDATE_FIXTURES=1` to
//! rewrite them and review the diff.

use crate::fixture;

use std::path::Path;

use kinematics_gen::{generate_source, Preset, Variant};

fn source(preset: Preset) -> String {
    generate_source(&preset.chain(), Variant::Exact).expect("presets generate")
}

#[test]
fn preset_fixtures_are_up_to_date() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures");
    for &preset in Preset::ALL {
        let file = format!("{}_exact.rs", preset.name().replace('-', "_"));
        fixture::ensure_file_contents(&dir.join(file), &source(preset));
    }
}

#[test]
fn preset_generation_is_deterministic() {
    for &preset in Preset::ALL {
        assert_eq!(source(preset), source(preset), "{preset}");
    }
}
