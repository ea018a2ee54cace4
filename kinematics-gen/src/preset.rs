//! The paper's three motion systems and a representative MOOG-class
//! hexapod, built from the TOML files in this crate's `configs/` (embedded,
//! so the crate packages on its own).

use std::path::Path;

use strum::{Display, EnumString, IntoStaticStr, VariantArray, VariantNames};

use crate::chain::ChainDef;
use crate::config::parse_config;

/// A built-in motion system.
///
/// # Example
/// ```
/// use kinematics_gen::Preset;
/// let chain = "sapphire-space".parse::<Preset>().unwrap().chain();
/// let names: Vec<&str> = chain.dofs().iter().map(|d| d.name.as_str()).collect();
/// assert_eq!(names, ["x_d", "y_d", "psi_d", "x_h", "y_h", "z_h", "phi", "theta", "psi"]);
/// ```
#[derive(
    Clone,
    Copy,
    Debug,
    PartialEq,
    Eq,
    Hash,
    PartialOrd,
    Ord,
    Display,
    EnumString,
    IntoStaticStr,
    VariantArray,
    VariantNames,
)]
#[strum(
    serialize_all = "kebab-case",
    parse_err_ty = UnknownPreset,
    parse_err_fn = UnknownPreset::new
)]
pub enum Preset {
    /// A six-DoF hexapod.
    Hexapod,
    /// BMW Ruby Space: xy-drive and yaw-drive below a hexapod.
    RubySpace,
    /// BMW Sapphire Space: xy-drive below, hexapod, yaw-drive on top.
    SapphireSpace,
    /// A representative MOOG-class hexapod (a synergistic 6-6 geometry of
    /// the class of the MOOG 6DOF2000E, not a manufacturer's data), with its
    /// legs, and box limits at the legs' single-DoF reach.
    MoogClass,
}

impl Preset {
    /// Every preset, in declaration order.
    pub const ALL: &'static [Preset] = <Preset as VariantArray>::VARIANTS;

    /// The three systems of the paper (Kolff et al.), in a fixed order.
    pub const PAPER: [Preset; 3] = [Preset::Hexapod, Preset::RubySpace, Preset::SapphireSpace];

    /// Name as used on the command line (`ruby-space`), as by
    /// [`std::fmt::Display`] and [`std::str::FromStr`].
    pub fn name(self) -> &'static str {
        self.into()
    }

    /// The TOML source of the preset (`kinematics-gen/configs/<name>.toml`).
    pub fn toml(self) -> &'static str {
        match self {
            Preset::Hexapod => include_str!("../configs/hexapod.toml"),
            Preset::RubySpace => include_str!("../configs/ruby-space.toml"),
            Preset::SapphireSpace => include_str!("../configs/sapphire-space.toml"),
            Preset::MoogClass => include_str!("../configs/moog-class.toml"),
        }
    }

    /// The chain of the preset.
    pub fn chain(self) -> ChainDef {
        let file = format!("kinematics-gen/configs/{}.toml", self.name());
        parse_config(self.toml(), Path::new(&file))
            .unwrap_or_else(|e| panic!("built-in preset is invalid: {e}"))
    }
}

/// A preset name that is not one of the built-in systems.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("unknown preset `{0}`: expected one of {names}", names = <Preset as VariantNames>::VARIANTS.join(", "))]
pub struct UnknownPreset(pub String);

impl UnknownPreset {
    fn new(name: &str) -> Self {
        UnknownPreset(name.to_owned())
    }
}
