//! Expression trees independent of the engine: evaluated directly in any
//! [`Scalar`] (plain `f64`, dual numbers, or graph expressions to build the
//! same function in a [`codegen::Graph`]), with a running error bound.
//!
//! Trees live in a thread-local arena so that a handle is `Copy`, like the
//! engine's `Expr`, and generic formulas can be evaluated to trees.

use std::cell::RefCell;
use std::fmt;
use std::ops::{Add, Div, Mul, Neg, Sub};

use super::bounded::Bounded;
use super::scalar::Scalar;
use testkit::SplitMix64 as Rng;

/// A handle to a tree node in this thread's arena.
#[derive(Clone, Copy)]
pub struct Ast(usize);

#[derive(Clone, Copy, Debug)]
enum Node {
    Var(usize),
    Const(f64),
    Add(Ast, Ast),
    Sub(Ast, Ast),
    Mul(Ast, Ast),
    Div(Ast, Ast),
    Neg(Ast),
    Sin(Ast),
    Cos(Ast),
    Tan(Ast),
    Sqrt(Ast),
    Exp(Ast),
    Ln(Ast),
    Abs(Ast),
    Powi(Ast, i32),
}

thread_local! {
    static NODES: RefCell<Vec<Node>> = const { RefCell::new(Vec::new()) };
}

fn push(node: Node) -> Ast {
    NODES.with_borrow_mut(|n| {
        n.push(node);
        Ast(n.len() - 1)
    })
}

impl Ast {
    fn node(self) -> Node {
        NODES.with_borrow(|n| n[self.0])
    }

    /// Variable `k`.
    pub fn var(k: usize) -> Ast {
        push(Node::Var(k))
    }

    /// The constant `v`.
    pub fn constant(v: f64) -> Ast {
        push(Node::Const(v))
    }

    /// Evaluates the tree with `x[k]` the value of variable `k`.
    pub fn eval<T: Scalar>(self, x: &[T]) -> T {
        let e = |a: Ast| a.eval(x);
        match self.node() {
            Node::Var(k) => x[k],
            Node::Const(c) => x[0].lit(c),
            Node::Add(a, b) => e(a) + e(b),
            Node::Sub(a, b) => e(a) - e(b),
            Node::Mul(a, b) => e(a) * e(b),
            Node::Div(a, b) => e(a) / e(b),
            Node::Neg(a) => -e(a),
            Node::Sin(a) => e(a).sin(),
            Node::Cos(a) => e(a).cos(),
            Node::Tan(a) => e(a).tan(),
            Node::Sqrt(a) => e(a).sqrt(),
            Node::Exp(a) => e(a).exp(),
            Node::Ln(a) => e(a).ln(),
            Node::Abs(a) => e(a).abs(),
            Node::Powi(a, n) => e(a).powi(n),
        }
    }

    /// The value at `x` and a first-order bound `E` on the rounding error of
    /// any evaluation order of the same operations, in units of
    /// `f64::EPSILON`: `|computed - exact| ≤ ε·E` (running error analysis,
    /// Higham, *Accuracy and Stability of Numerical Algorithms*, §3.3).
    ///
    /// Evaluated with [`Bounded`], whose rules are stated there.
    pub fn bound(self, x: &[f64]) -> (f64, f64) {
        // With no variables, a placeholder lends constants their type.
        let mut xb: Vec<Bounded> = x.iter().map(|&v| Bounded::input(v, 0.0)).collect();
        if xb.is_empty() {
            xb.push(Bounded::input(0.0, 0.0));
        }
        let b = self.eval(&xb);
        (b.v, b.e)
    }

    /// The values at `x` of the operands of every `abs` in the tree (where
    /// the tree is not differentiable if one is zero).
    pub fn abs_arguments(self, x: &[f64], out: &mut Vec<f64>) {
        match self.node() {
            Node::Var(_) | Node::Const(_) => {}
            Node::Add(p, q) | Node::Sub(p, q) | Node::Mul(p, q) | Node::Div(p, q) => {
                p.abs_arguments(x, out);
                q.abs_arguments(x, out);
            }
            Node::Abs(a) => {
                out.push(a.eval(x));
                a.abs_arguments(x, out);
            }
            Node::Neg(a)
            | Node::Sin(a)
            | Node::Cos(a)
            | Node::Tan(a)
            | Node::Sqrt(a)
            | Node::Exp(a)
            | Node::Ln(a)
            | Node::Powi(a, _) => a.abs_arguments(x, out),
        }
    }

    /// A random tree of at most `depth` levels of operations over `nvars`
    /// variables, from [`Op::ALL`] with the domain guards of [`Ast::apply`].
    pub fn random(rng: &mut Rng, depth: u32, nvars: usize) -> Ast {
        if depth == 0 || rng.below(4) == 0 {
            // Two leaves in three are variables.
            let k = match rng.below(3) {
                0 => nvars + rng.below(LEAF_CONSTANTS.len()),
                _ => rng.below(nvars),
            };
            return Ast::leaf(k, nvars);
        }
        let op = Op::ALL[rng.below(Op::ALL.len())];
        let a = Ast::random(rng, depth - 1, nvars);
        let b = Ast::random(rng, depth - 1, nvars);
        Ast::apply(op, a, b)
    }

    /// Leaf `k`: variable `k` if `k < nvars`, else one of
    /// [`LEAF_CONSTANTS`] (which include `0` and `1` so that identities fire).
    pub fn leaf(k: usize, nvars: usize) -> Ast {
        if k < nvars {
            Ast::var(k)
        } else {
            Ast::constant(LEAF_CONSTANTS[(k - nvars) % LEAF_CONSTANTS.len()])
        }
    }

    /// `op` applied to `a` (and `b` for binary operations), guarded so that
    /// the result is finite and smooth for every finite operand except at a
    /// zero of an `abs` argument: `a / (b² + 1)`, `tan(a / (a² + 1))`,
    /// `sqrt(a² + 1/2)`, `ln(a² + 1/2)`, `exp(a / (a² + 1))` and negative
    /// powers of `a² + 1/2`.
    pub fn apply(op: Op, a: Ast, b: Ast) -> Ast {
        let squashed = |a: Ast| a / (a * a + 1.0);
        let positive = |a: Ast| a * a + 0.5;
        match op {
            Op::Add => a + b,
            Op::Sub => a - b,
            Op::Mul => a * b,
            Op::Div => a / (b * b + 1.0),
            Op::Neg => -a,
            Op::Sin => a.sin(),
            Op::Cos => a.cos(),
            Op::Tan => squashed(a).tan(),
            Op::Sqrt => positive(a).sqrt(),
            Op::Exp => squashed(a).exp(),
            Op::Ln => positive(a).ln(),
            Op::Abs => a.abs(),
            Op::Powi(n) if n < 0 => positive(a).powi(n),
            Op::Powi(n) => a.powi(n),
        }
    }
}

/// The constants at the leaves of random trees.
pub const LEAF_CONSTANTS: [f64; 6] = [0.0, 1.0, -1.0, 2.0, -0.5, 0.1];

/// The operations of random trees.
#[derive(Clone, Copy, Debug)]
pub enum Op {
    Add,
    Sub,
    Mul,
    Div,
    Neg,
    Sin,
    Cos,
    Tan,
    Sqrt,
    Exp,
    Ln,
    Abs,
    Powi(i32),
}

impl Op {
    /// Every operation, with the powers -3, -1, 2, 3 and 5.
    pub const ALL: [Op; 17] = [
        Op::Add,
        Op::Sub,
        Op::Mul,
        Op::Div,
        Op::Neg,
        Op::Sin,
        Op::Cos,
        Op::Tan,
        Op::Sqrt,
        Op::Exp,
        Op::Ln,
        Op::Abs,
        Op::Powi(-3),
        Op::Powi(-1),
        Op::Powi(2),
        Op::Powi(3),
        Op::Powi(5),
    ];
}

macro_rules! binary {
    ($($trait:ident $method:ident $node:ident;)*) => {$(
        impl $trait for Ast {
            type Output = Ast;
            fn $method(self, rhs: Ast) -> Ast {
                push(Node::$node(self, rhs))
            }
        }
    )*};
}

binary! {
    Add add Add;
    Sub sub Sub;
    Mul mul Mul;
    Div div Div;
}

impl Add<f64> for Ast {
    type Output = Ast;
    fn add(self, rhs: f64) -> Ast {
        self + Ast::constant(rhs)
    }
}

impl Mul<f64> for Ast {
    type Output = Ast;
    fn mul(self, rhs: f64) -> Ast {
        self * Ast::constant(rhs)
    }
}

impl Neg for Ast {
    type Output = Ast;
    fn neg(self) -> Ast {
        push(Node::Neg(self))
    }
}

impl Scalar for Ast {
    fn lit(self, v: f64) -> Self {
        Ast::constant(v)
    }
    fn sin(self) -> Self {
        push(Node::Sin(self))
    }
    fn cos(self) -> Self {
        push(Node::Cos(self))
    }
    fn tan(self) -> Self {
        push(Node::Tan(self))
    }
    fn sqrt(self) -> Self {
        push(Node::Sqrt(self))
    }
    fn exp(self) -> Self {
        push(Node::Exp(self))
    }
    fn ln(self) -> Self {
        push(Node::Ln(self))
    }
    fn abs(self) -> Self {
        push(Node::Abs(self))
    }
    fn powi(self, n: i32) -> Self {
        push(Node::Powi(self, n))
    }
}

impl fmt::Debug for Ast {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.node() {
            Node::Var(k) => write!(f, "x{k}"),
            Node::Const(c) => write!(f, "{c:?}"),
            Node::Add(a, b) => write!(f, "({a:?} + {b:?})"),
            Node::Sub(a, b) => write!(f, "({a:?} - {b:?})"),
            Node::Mul(a, b) => write!(f, "({a:?} * {b:?})"),
            Node::Div(a, b) => write!(f, "({a:?} / {b:?})"),
            Node::Neg(a) => write!(f, "-{a:?}"),
            Node::Sin(a) => write!(f, "sin({a:?})"),
            Node::Cos(a) => write!(f, "cos({a:?})"),
            Node::Tan(a) => write!(f, "tan({a:?})"),
            Node::Sqrt(a) => write!(f, "sqrt({a:?})"),
            Node::Exp(a) => write!(f, "exp({a:?})"),
            Node::Ln(a) => write!(f, "ln({a:?})"),
            Node::Abs(a) => write!(f, "abs({a:?})"),
            Node::Powi(a, n) => write!(f, "{a:?}^{n}"),
        }
    }
}
