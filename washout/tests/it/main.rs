//! cuegen-washout's integration tests: one module per capability, all in
//! one test binary. The test hexapod chain and the reference helpers are
//! cuegen-mpc's test support, shared by path (as mpc's benches do).

#[path = "../../../mpc/tests/common/mod.rs"]
mod common;

mod baseline;
mod no_alloc;
mod reference;
mod safety;
mod set_up;

use kinematics_gen::{ChainDef, Preset, RuntimeChain, Variant};
use washout::{Washout, WashoutSettings, WashoutSettingsBuilder};

/// The washout of the chain definition `def` on its tape chain, with the
/// layout of its stages.
pub fn tape_washout(def: &ChainDef, settings: WashoutSettings) -> Washout {
    let chain = RuntimeChain::new(def, Variant::Exact).expect("a chain the tapes compile");
    Washout::new(&chain, &def.layout().expect("a layout"), settings).expect("a washout")
}

/// The global washout tuning a preset's config ships, at step `dt`.
pub fn global_washout(preset: Preset, dt: f64) -> WashoutSettings {
    let file = format!("{}.toml", preset.name());
    assert!(
        preset.toml().contains("\n[washout]\n"),
        "{preset}: every preset config carries a [washout] table"
    );
    WashoutSettingsBuilder::from_config(preset.toml(), std::path::Path::new(&file))
        .unwrap()
        .dt(dt)
        .build()
        .unwrap()
}
