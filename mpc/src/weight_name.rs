//! The name of a cost weight ([`Weight`]: the keys of a configuration's
//! `[mpc.weights]` table and of the command line's `--weight`), with no
//! dependency inside the crate, so that the error that names one
//! (`Error::WeightValues`) and the weights that take one form no cycle.

use strum::{Display, EnumString, IntoStaticStr, VariantNames};

/// A field of [`Weights`](crate::Weights) by its name (`specific_force`, `input_rate`,
/// ...): the keys of a configuration's `[mpc.weights]` table and of the
/// command line's `--weight`.
///
/// # Example
///
/// ```
/// use mpc::{Weight, Weights};
/// let mut w = Weights::default();
/// w.set("body_rate".parse().unwrap(), &[100.0, 100.0, 300.0]).unwrap();
/// w.set(Weight::Input, &[0.05]).unwrap();
/// assert_eq!((w.body_rate, w.input), ([100.0, 100.0, 300.0], 0.05));
/// assert!(w.set(Weight::Input, &[1.0, 2.0]).is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Display, EnumString, IntoStaticStr, VariantNames)]
#[strum(
    serialize_all = "snake_case",
    parse_err_ty = UnknownWeight,
    parse_err_fn = UnknownWeight::new
)]
pub enum Weight {
    /// [`Weights::specific_force`](crate::Weights::specific_force) (three values).
    SpecificForce,
    /// [`Weights::body_rate`](crate::Weights::body_rate) (three values).
    BodyRate,
    /// [`Weights::specific_force_rate`](crate::Weights::specific_force_rate) (three values).
    SpecificForceRate,
    /// [`Weights::angular_acceleration`](crate::Weights::angular_acceleration) (three values).
    AngularAcceleration,
    /// [`Weights::position`](crate::Weights::position).
    Position,
    /// [`Weights::velocity`](crate::Weights::velocity).
    Velocity,
    /// [`Weights::input`](crate::Weights::input).
    Input,
    /// [`Weights::input_rate`](crate::Weights::input_rate).
    InputRate,
    /// [`Weights::terminal_position`](crate::Weights::terminal_position).
    TerminalPosition,
    /// [`Weights::terminal_velocity`](crate::Weights::terminal_velocity).
    TerminalVelocity,
}

/// A weight name that is not one of [`Weight`]'s.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("unknown weight `{0}`: expected one of {names}", names = <Weight as strum::VariantNames>::VARIANTS.join(", "))]
pub struct UnknownWeight(pub String);

impl UnknownWeight {
    fn new(name: &str) -> Self {
        UnknownWeight(name.to_owned())
    }
}
