//! A general symbolic engine that turns expression graphs into fast Rust.
//!
//! - [`Graph`]: a hash-consed arena of expressions, simplified on
//!   construction, built with ordinary operators through [`Expr`] handles.
//! - [`Graph::diff`] and [`Graph::jacobian`]: symbolic derivatives and sparse
//!   Jacobians ([`SparsityPattern`]), accumulated forward or in reverse,
//!   whichever is cheaper ([`JacobianMode`]).
//! - [`Function`]: named array inputs and outputs, emitted as an
//!   allocation-free Rust `fn` (`Function::to_rust`, feature `emit`) or
//!   compiled to a [`Tape`] for evaluation at run time; both run the same
//!   instruction list and give bit-identical results.
//!
//! Feature `emit` (off by default) adds the Rust emission and with it syn,
//! quote, proc-macro2 and prettyplease: what build scripts and the CLI's
//! `generate` need, not a program that only evaluates tapes.
//!
//! # Example
//! ```
//! use codegen::{Function, Graph, JacobianMode};
//! let g = Graph::new();
//! let q = g.vars("q", 2);
//! let y = [q[0].cos() * q[1], q[0].sin() * q[1]];
//! let jac = g.jacobian(&y, &q, JacobianMode::Auto);
//! let f = Function::new(&g, "polar").input("q", &q).output("y", &y).output("jac", jac.values());
//! let src = f.to_rust().unwrap();
//! assert!(src.contains("sin_cos()")); // one call for both
//! ```
#![warn(missing_docs)]

mod diff;
mod display;
#[cfg(feature = "emit")]
mod emit;
mod error;
mod eval;
mod function;
mod graph;
mod jacobian;
mod schedule;
mod simplify;
mod tape;

#[cfg(feature = "emit")]
pub use emit::{f64_tokens, format_file};
pub use error::{Error, LengthMismatch};
pub use function::Function;
pub use graph::{Expr, Graph, NodeId, VarId};
pub use jacobian::{Jacobian, JacobianMode, SparsityPattern};
pub use tape::Tape;
