//! Forward-mode derivatives with running error bounds: the value `v`, one
//! directional derivative `d`, and first-order bounds `e`, `ed` (in units
//! of `f64::EPSILON`) on the rounding error of any chain-rule evaluation of
//! them, symbolic (forward or reverse) or with dual numbers.
//!
//! This is running error analysis (Higham, *Accuracy and Stability of
//! Numerical Algorithms*, §3.3): each operation `f(a, b)` contributes the
//! errors of its operands propagated through `f` (for
//! `d = f_a·a.d + f_b·b.d`: through the partials, whose own error comes from
//! the operands' errors through the second partials and from at most three
//! operations computing them) and one ulp per rounding: the basic
//! operations round to half an ulp and the libm functions to within one; an
//! integer power counts one per multiplication (at most `|n|`), the
//! derivative two (products and sum). A sum's rounding counts `|a| + |b|`
//! rather than `|a + b|`, which also bounds the sums that simplification
//! reassociates (constants combined, `c·x + d·x → (c + d)·x`).

use std::ops::{Add, Div, Mul, Neg, Sub};

use super::scalar::Scalar;

/// Operations (at most) that compute a partial derivative.
const PARTIAL_OPS: f64 = 3.0;

/// A value and directional derivative with their error bounds.
#[derive(Clone, Copy, Debug)]
pub struct Bounded {
    /// Value.
    pub v: f64,
    /// Error bound of the value, in ε.
    pub e: f64,
    /// Directional derivative.
    pub d: f64,
    /// Error bound of the derivative, in ε.
    pub ed: f64,
}

impl Bounded {
    /// An exact input with derivative `d` (1 along the direction, else 0).
    pub fn input(v: f64, d: f64) -> Self {
        Self {
            v,
            e: 0.0,
            d,
            ed: 0.0,
        }
    }

    /// `f(self)` with derivatives `f1`, `f2` at `self.v`.
    fn unary(self, f: f64, f1: f64, f2: f64) -> Self {
        let d = f1 * self.d;
        let err_f1 = f2.abs() * self.e + PARTIAL_OPS * f1.abs();
        Self {
            v: f,
            e: f1.abs() * self.e + f.abs(),
            d,
            ed: f1.abs() * self.ed + self.d.abs() * err_f1 + d.abs(),
        }
    }

    /// `f(a, b)` with first partials `fa, fb`, second `[faa, fab, fbb]`,
    /// and `round` the magnitude of the value's rounding.
    fn binary(
        a: Self,
        b: Self,
        f: f64,
        [fa, fb]: [f64; 2],
        [faa, fab, fbb]: [f64; 3],
        round: f64,
    ) -> Self {
        let err_fa = faa.abs() * a.e + fab.abs() * b.e + PARTIAL_OPS * fa.abs();
        let err_fb = fab.abs() * a.e + fbb.abs() * b.e + PARTIAL_OPS * fb.abs();
        let terms = (fa * a.d).abs() + (fb * b.d).abs();
        Self {
            v: f,
            e: fa.abs() * a.e + fb.abs() * b.e + round,
            d: fa * a.d + fb * b.d,
            ed: fa.abs() * a.ed
                + fb.abs() * b.ed
                + a.d.abs() * err_fa
                + b.d.abs() * err_fb
                + 2.0 * terms,
        }
    }
}

impl Add for Bounded {
    type Output = Self;
    fn add(self, b: Self) -> Self {
        Self::binary(
            self,
            b,
            self.v + b.v,
            [1.0, 1.0],
            [0.0; 3],
            self.v.abs() + b.v.abs(),
        )
    }
}

impl Sub for Bounded {
    type Output = Self;
    fn sub(self, b: Self) -> Self {
        Self::binary(
            self,
            b,
            self.v - b.v,
            [1.0, -1.0],
            [0.0; 3],
            self.v.abs() + b.v.abs(),
        )
    }
}

impl Mul for Bounded {
    type Output = Self;
    fn mul(self, b: Self) -> Self {
        let f = self.v * b.v;
        Self::binary(self, b, f, [b.v, self.v], [0.0, 1.0, 0.0], f.abs())
    }
}

impl Div for Bounded {
    type Output = Self;
    fn div(self, b: Self) -> Self {
        let (a, q) = (self.v, self.v / b.v);
        let partials = [1.0 / b.v, -q / b.v];
        let second = [0.0, -1.0 / (b.v * b.v), 2.0 * a / (b.v * b.v * b.v)];
        Self::binary(self, b, q, partials, second, q.abs())
    }
}

impl Neg for Bounded {
    type Output = Self;
    fn neg(self) -> Self {
        Self {
            v: -self.v,
            d: -self.d,
            ..self
        }
    }
}

impl Add<f64> for Bounded {
    type Output = Self;
    fn add(self, c: f64) -> Self {
        self + self.lit(c)
    }
}

impl Mul<f64> for Bounded {
    type Output = Self;
    fn mul(self, c: f64) -> Self {
        self * self.lit(c)
    }
}

impl Scalar for Bounded {
    fn lit(self, v: f64) -> Self {
        Self::input(v, 0.0)
    }
    fn sin(self) -> Self {
        let (s, c) = self.v.sin_cos();
        self.unary(s, c, -s)
    }
    fn cos(self) -> Self {
        let (s, c) = self.v.sin_cos();
        self.unary(c, -s, -c)
    }
    fn tan(self) -> Self {
        let t = self.v.tan();
        self.unary(t, 1.0 + t * t, 2.0 * t * (1.0 + t * t))
    }
    fn sqrt(self) -> Self {
        let r = self.v.sqrt();
        self.unary(r, 0.5 / r, -0.25 / (r * self.v))
    }
    fn exp(self) -> Self {
        let r = self.v.exp();
        self.unary(r, r, r)
    }
    fn ln(self) -> Self {
        self.unary(self.v.ln(), 1.0 / self.v, -1.0 / (self.v * self.v))
    }
    fn abs(self) -> Self {
        let s = if self.v < 0.0 { -1.0 } else { 1.0 };
        Self {
            v: self.v.abs(),
            d: s * self.d,
            ..self
        }
    }
    fn powi(self, n: i32) -> Self {
        let (x, k) = (self.v, f64::from(n));
        let r = x.powi(n);
        let mut b = self.unary(r, k * x.powi(n - 1), k * (k - 1.0) * x.powi(n - 2));
        // One rounding per multiplication of the power (at most |n|).
        b.e += (k.abs() - 1.0).max(0.0) * r.abs();
        b
    }
}

/// `f` at `x` with the derivative along coordinate `j` and the bounds.
pub fn bounded_partial(
    f: impl Fn(&[Bounded]) -> Vec<Bounded>,
    x: &[f64],
    j: usize,
) -> Vec<Bounded> {
    let xb: Vec<Bounded> = x
        .iter()
        .enumerate()
        .map(|(k, &v)| Bounded::input(v, if k == j { 1.0 } else { 0.0 }))
        .collect();
    f(&xb)
}
