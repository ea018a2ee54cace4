//! The input formats of `serve` and `replay`.

use std::fmt;
use std::str::FromStr;

/// A vehicle-motion packet format (docs/PROTOCOL.md).
///
/// ```
/// use live::Format;
/// assert_eq!("beamng".parse::<Format>(), Ok(Format::BeamNg));
/// assert_eq!(Format::Cuegen.to_string(), "cuegen");
/// assert_eq!("forza".parse::<Format>(), Ok(Format::Forza));
/// assert!("f1".parse::<Format>().is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Format {
    /// cuegen v1 (`CUE1`): specific force and body rates at the head.
    Cuegen,
    /// BeamNG's MotionSim (`BNG1`).
    BeamNg,
    /// Forza's Data Out (Sled, Dash; Forza Motorsport and Horizon).
    Forza,
}

impl fmt::Display for Format {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Format::Cuegen => "cuegen",
            Format::BeamNg => "beamng",
            Format::Forza => "forza",
        })
    }
}

impl FromStr for Format {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "cuegen" => Ok(Format::Cuegen),
            "beamng" => Ok(Format::BeamNg),
            "forza" => Ok(Format::Forza),
            _ => Err(format!(
                "unknown format `{s}`: expected cuegen, beamng or forza"
            )),
        }
    }
}
