//! One arithmetic interface over graph expressions, plain `f64` and dual
//! numbers, so that a formula is written once and evaluated symbolically,
//! directly and with forward-mode automatic differentiation.

use std::ops::{Add, Div, Mul, Neg, Sub};

use codegen::Expr;
use num_dual::{Dual3_64, Dual64, DualNum};

/// The operations of the engine's expressions.
pub trait Scalar:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Add<f64, Output = Self>
    + Mul<f64, Output = Self>
{
    /// The constant `v`, of the same kind as `self` (same graph).
    fn lit(self, v: f64) -> Self;
    /// Sine.
    fn sin(self) -> Self;
    /// Cosine.
    fn cos(self) -> Self;
    /// Tangent.
    fn tan(self) -> Self;
    /// Square root.
    fn sqrt(self) -> Self;
    /// Exponential.
    fn exp(self) -> Self;
    /// Natural logarithm.
    fn ln(self) -> Self;
    /// Absolute value (derivative +1 at +0, like the engine's `signum`).
    fn abs(self) -> Self;
    /// Integer power.
    fn powi(self, n: i32) -> Self;
}

impl Scalar for f64 {
    fn lit(self, v: f64) -> Self {
        v
    }
    fn sin(self) -> Self {
        f64::sin(self)
    }
    fn cos(self) -> Self {
        f64::cos(self)
    }
    fn tan(self) -> Self {
        f64::tan(self)
    }
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    fn exp(self) -> Self {
        f64::exp(self)
    }
    fn ln(self) -> Self {
        f64::ln(self)
    }
    fn abs(self) -> Self {
        f64::abs(self)
    }
    fn powi(self, n: i32) -> Self {
        f64::powi(self, n)
    }
}

macro_rules! dual_scalar {
    ($($t:ty),*) => {$(
        impl Scalar for $t {
            fn lit(self, v: f64) -> Self {
                <$t>::from(v)
            }
            fn sin(self) -> Self {
                DualNum::sin(&self)
            }
            fn cos(self) -> Self {
                DualNum::cos(&self)
            }
            fn tan(self) -> Self {
                DualNum::tan(&self)
            }
            fn sqrt(self) -> Self {
                DualNum::sqrt(&self)
            }
            fn exp(self) -> Self {
                DualNum::exp(&self)
            }
            fn ln(self) -> Self {
                DualNum::ln(&self)
            }
            fn abs(self) -> Self {
                if self.re < 0.0 {
                    -self
                } else {
                    self
                }
            }
            fn powi(self, n: i32) -> Self {
                DualNum::powi(&self, n)
            }
        }
    )*};
}

dual_scalar!(Dual64, Dual3_64);

impl Scalar for Expr<'_> {
    fn lit(self, v: f64) -> Self {
        self.graph().constant(v)
    }
    fn sin(self) -> Self {
        Expr::sin(self)
    }
    fn cos(self) -> Self {
        Expr::cos(self)
    }
    fn tan(self) -> Self {
        Expr::tan(self)
    }
    fn sqrt(self) -> Self {
        Expr::sqrt(self)
    }
    fn exp(self) -> Self {
        Expr::exp(self)
    }
    fn ln(self) -> Self {
        Expr::ln(self)
    }
    fn abs(self) -> Self {
        Expr::abs(self)
    }
    fn powi(self, n: i32) -> Self {
        Expr::powi(self, n)
    }
}

/// `f(x)` in `Dual64` seeded along coordinate `j`: the value and `∂f/∂x_j`.
pub fn dual_partial(f: impl Fn(&[Dual64]) -> Vec<Dual64>, x: &[f64], j: usize) -> Vec<(f64, f64)> {
    let xd: Vec<Dual64> = x
        .iter()
        .enumerate()
        .map(|(k, &v)| Dual64::new(v, if k == j { 1.0 } else { 0.0 }))
        .collect();
    f(&xd).iter().map(|d| (d.re, d.eps)).collect()
}

/// `∂³f/∂x_j³` at `x`, in `Dual3_64` seeded along coordinate `j`.
pub fn third_partial(f: impl Fn(&[Dual3_64]) -> Vec<Dual3_64>, x: &[f64], j: usize) -> Vec<f64> {
    let xd: Vec<Dual3_64> = x
        .iter()
        .enumerate()
        .map(|(k, &v)| Dual3_64::new(v, if k == j { 1.0 } else { 0.0 }, 0.0, 0.0))
        .collect();
    f(&xd).iter().map(|d| d.v3).collect()
}
