//! The kinematic models a chain can be generated in.

use std::fmt;
use std::str::FromStr;

/// Which kinematic model of a chain to generate.
///
/// # Example
/// ```
/// use kinematics_gen::Variant;
/// assert_eq!("small-angle".parse::<Variant>().unwrap(), Variant::SmallAngle);
/// assert_eq!(Variant::Paper.to_string(), "paper");
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Variant {
    /// Full rigid-body kinematics.
    Exact,
    /// The paper's specific force (eqs. 3, 5, 7) taken literally: every
    /// commanded translation adds its acceleration as seen in its own frame,
    /// without the tangential, centripetal and Coriolis terms caused by the
    /// rotation of that frame. Rotations and the CRP transfer (eq. 16) are
    /// exact. Differs from `Exact` only where a translation stage sits on a
    /// rotating one (the Ruby Space tripod).
    Paper,
    /// Exact, except that the roll and pitch of every hexapod enter through
    /// `sin x ≈ x`, `cos x ≈ 1` (first-order small-angle rotations; see
    /// docs/CONVENTIONS.md).
    SmallAngle,
}

impl Variant {
    /// Every variant, in a fixed order.
    pub const ALL: [Variant; 3] = [Variant::Exact, Variant::Paper, Variant::SmallAngle];

    /// Name as used on the command line and in configuration files.
    pub fn name(self) -> &'static str {
        match self {
            Variant::Exact => "exact",
            Variant::Paper => "paper",
            Variant::SmallAngle => "small-angle",
        }
    }

    /// Name as a Rust module (`small_angle`).
    pub fn module_name(self) -> &'static str {
        match self {
            Variant::Exact => "exact",
            Variant::Paper => "paper",
            Variant::SmallAngle => "small_angle",
        }
    }
}

impl fmt::Display for Variant {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A variant name that is not one of `exact`, `paper`, `small-angle`.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("unknown variant `{0}`: expected one of exact, paper, small-angle")]
pub struct UnknownVariant(pub String);

impl FromStr for Variant {
    type Err = UnknownVariant;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Variant::ALL
            .into_iter()
            .find(|v| v.name() == s)
            .ok_or_else(|| UnknownVariant(s.to_owned()))
    }
}
