//! The paper's three motion systems, built from the TOML files in `configs/`.

use std::fmt;
use std::path::Path;
use std::str::FromStr;

use crate::chain::Chain;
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
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Preset {
    /// A six-DoF hexapod.
    Hexapod,
    /// BMW Ruby Space: xy-drive and yaw-drive below a hexapod.
    RubySpace,
    /// BMW Sapphire Space: xy-drive below, hexapod, yaw-drive on top.
    SapphireSpace,
}

impl Preset {
    /// Every preset, in a fixed order.
    pub const ALL: [Preset; 3] = [Preset::Hexapod, Preset::RubySpace, Preset::SapphireSpace];

    /// Name as used on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Preset::Hexapod => "hexapod",
            Preset::RubySpace => "ruby-space",
            Preset::SapphireSpace => "sapphire-space",
        }
    }

    /// The TOML source of the preset (the file in `configs/`).
    pub fn toml(self) -> &'static str {
        match self {
            Preset::Hexapod => include_str!("../../configs/hexapod.toml"),
            Preset::RubySpace => include_str!("../../configs/ruby-space.toml"),
            Preset::SapphireSpace => include_str!("../../configs/sapphire-space.toml"),
        }
    }

    /// The chain of the preset.
    pub fn chain(self) -> Chain {
        let file = format!("configs/{}.toml", self.name());
        parse_config(self.toml(), Path::new(&file))
            .unwrap_or_else(|e| panic!("built-in preset is invalid: {e}"))
    }
}

impl fmt::Display for Preset {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A preset name that is not one of the built-in systems.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("unknown preset `{0}`: expected one of hexapod, ruby-space, sapphire-space")]
pub struct UnknownPreset(pub String);

impl FromStr for Preset {
    type Err = UnknownPreset;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Preset::ALL
            .into_iter()
            .find(|p| p.name() == s)
            .ok_or_else(|| UnknownPreset(s.to_owned()))
    }
}
