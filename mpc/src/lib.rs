//! Model-predictive motion cueing on generated kinematic chains, solved with
//! Clarabel.
#![warn(missing_docs)]

mod chain;

pub use chain::{Chain, Limits};
