//! The chains of the preset motion systems (`kinematics_gen::Preset`),
//! generated at build time (`build.rs`) in every variant: one module per
//! preset and variant (`presets::sapphire_space::exact::eval_with_jacobian`,
//! `presets::sapphire_space::exact::CHAIN`, …), and [`chain`] to pick one
//! at run time by its names.
//!
//! Generated code depends on `cuegen-runtime` alone; the generator
//! (kinematics-gen) is this crate's build dependency, not a dependency of
//! what links it.
#![warn(missing_docs)]

use cuegen_runtime::Chain;

include!(concat!(env!("OUT_DIR"), "/presets.rs"));

/// The generated chain of the preset named `preset` in the variant named
/// `variant` (`kinematics_gen::Preset::name`, `kinematics_gen::Variant::name`:
/// `"sapphire-space"`, `"exact"`, …), its module's `CHAIN`; `None` for a
/// name that is not generated.
///
/// # Example
/// ```
/// use cuegen_runtime::Chain;
/// let chain = presets::chain("sapphire-space", "exact").unwrap();
/// let mut y = [0.0; 6];
/// chain.eval(&[0.0; 9], &[0.0; 9], &[0.0; 9], &mut y);
/// assert_eq!(y, [0.0, 0.0, 9.81, 0.0, 0.0, 0.0]);
/// assert_eq!(chain.dof_names(), presets::sapphire_space::exact::DOF_NAMES);
/// assert!(presets::chain("sapphire-space", "no-such-variant").is_none());
/// ```
pub fn chain(preset: &str, variant: &str) -> Option<&'static (dyn Chain + Sync)> {
    CHAINS
        .iter()
        .find(|(c, v, _)| *c == preset && *v == variant)
        .map(|&(_, _, chain)| chain)
}
