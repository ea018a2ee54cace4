//! Simplification on construction: every node goes through these rules
//! before it is interned, so the graph never holds `x + 0`, `x - x`,
//! `-(-x)`, `x * x` (it holds `x²`) or an operation on constants.
//!
//! The rules are exact in real arithmetic; in floating point they may change
//! the last bit of a result (constant factors are combined, for instance) and
//! treat `0 · x` as `0` for every `x`.

use crate::graph::{Arena, Node, NodeId};

/// Builds `node` with simplification.
pub(crate) fn make(ar: &mut Arena, node: Node) -> NodeId {
    match node {
        Node::Const(_) | Node::Var(_) | Node::Signum(_) => unary_or_leaf(ar, node),
        Node::Add(a, b) => add(ar, a, b),
        Node::Mul(a, b) => mul(ar, a, b),
        Node::Div(a, b) => div(ar, a, b),
        Node::Neg(a) => neg(ar, a),
        Node::Powi(a, n) => powi(ar, a, n),
        _ => unary_or_leaf(ar, node),
    }
}

fn konst(ar: &Arena, id: NodeId) -> Option<f64> {
    ar.node(id).as_const()
}

/// Splits `id` into `(coefficient, base)` so that `id = coefficient · base`.
fn split_coefficient(ar: &Arena, id: NodeId) -> (f64, NodeId) {
    match ar.node(id) {
        Node::Neg(x) => (-1.0, x),
        Node::Mul(a, b) => match (konst(ar, a), konst(ar, b)) {
            (Some(c), _) => (c, b),
            (_, Some(c)) => (c, a),
            _ => (1.0, id),
        },
        _ => (1.0, id),
    }
}

/// `a + b`.
pub(crate) fn add(ar: &mut Arena, a: NodeId, b: NodeId) -> NodeId {
    match (konst(ar, a), konst(ar, b)) {
        (Some(x), Some(y)) => return ar.constant(x + y),
        (Some(0.0), None) => return b,
        (None, Some(0.0)) => return a,
        (Some(x), None) => {
            if let Some((rest, y)) = add_with_constant(ar, b).filter(|&(_, y)| (x + y).is_finite())
            {
                let c = ar.constant(x + y);
                return add(ar, rest, c);
            }
        }
        (None, Some(y)) => {
            if let Some((rest, x)) = add_with_constant(ar, a).filter(|&(_, x)| (x + y).is_finite())
            {
                let c = ar.constant(x + y);
                return add(ar, rest, c);
            }
        }
        (None, None) => {}
    }
    let (ca, base_a) = split_coefficient(ar, a);
    let (cb, base_b) = split_coefficient(ar, b);
    if base_a == base_b && konst(ar, base_a).is_none() && (ca + cb).is_finite() {
        let c = ar.constant(ca + cb);
        return mul(ar, c, base_a);
    }
    if let (Node::Neg(x), Node::Neg(y)) = (ar.node(a), ar.node(b)) {
        let s = add(ar, x, y);
        return neg(ar, s);
    }
    ar.intern(Node::Add(a.min(b), a.max(b)))
}

/// If `id` is `rest + c` with a constant `c`, returns `(rest, c)`.
fn add_with_constant(ar: &Arena, id: NodeId) -> Option<(NodeId, f64)> {
    match ar.node(id) {
        Node::Add(x, y) => match (konst(ar, x), konst(ar, y)) {
            (Some(c), _) => Some((y, c)),
            (_, Some(c)) => Some((x, c)),
            _ => None,
        },
        _ => None,
    }
}

/// `a - b`, stored as `a + (-b)`.
pub(crate) fn sub(ar: &mut Arena, a: NodeId, b: NodeId) -> NodeId {
    let nb = neg(ar, b);
    add(ar, a, nb)
}

/// `a · b`.
pub(crate) fn mul(ar: &mut Arena, a: NodeId, b: NodeId) -> NodeId {
    match (konst(ar, a), konst(ar, b)) {
        (Some(x), Some(y)) => return ar.constant(x * y),
        (Some(c), None) => return scale(ar, c, b),
        (None, Some(c)) => return scale(ar, c, a),
        (None, None) => {}
    }
    match (ar.node(a), ar.node(b)) {
        (Node::Neg(x), _) => {
            let m = mul(ar, x, b);
            return neg(ar, m);
        }
        (_, Node::Neg(y)) => {
            let m = mul(ar, a, y);
            return neg(ar, m);
        }
        _ => {}
    }
    // Pull constant factors outward so that they combine.
    let (ca, base_a) = split_coefficient(ar, a);
    let (cb, base_b) = split_coefficient(ar, b);
    if (ca != 1.0 || cb != 1.0) && combinable(ca, cb) {
        let m = mul(ar, base_a, base_b);
        return scale(ar, ca * cb, m);
    }
    let (base_a, na) = power_of(ar, a);
    let (base_b, nb) = power_of(ar, b);
    if base_a == base_b {
        if let Some(n) = na.checked_add(nb) {
            return powi(ar, base_a, n);
        }
    }
    ar.intern(Node::Mul(a.min(b), a.max(b)))
}

/// Splits `id` into `(base, n)` with `id = baseⁿ`.
fn power_of(ar: &Arena, id: NodeId) -> (NodeId, i32) {
    match ar.node(id) {
        Node::Powi(x, n) => (x, n),
        _ => (id, 1),
    }
}

/// `c · x` for a constant `c` and a non-constant `x`.
fn scale(ar: &mut Arena, c: f64, x: NodeId) -> NodeId {
    if c == 0.0 {
        return ar.constant(0.0);
    }
    if c == 1.0 {
        return x;
    }
    if c == -1.0 {
        return neg(ar, x);
    }
    match ar.node(x) {
        Node::Neg(y) => scale(ar, -c, y),
        Node::Mul(p, q) => match (konst(ar, p), konst(ar, q)) {
            (Some(d), _) if combinable(c, d) => scale(ar, c * d, q),
            (_, Some(d)) if combinable(c, d) => scale(ar, c * d, p),
            _ => intern_scaled(ar, c, x),
        },
        _ => intern_scaled(ar, c, x),
    }
}

/// Whether `c · (d · x)` may become `(c · d) · x`: only if `c · d` neither
/// overflows nor underflows (`1e-200 · (1e-200 · x)` is not `0 · x`).
fn combinable(c: f64, d: f64) -> bool {
    (c * d).is_normal()
}

fn intern_scaled(ar: &mut Arena, c: f64, x: NodeId) -> NodeId {
    let k = ar.constant(c);
    ar.intern(Node::Mul(k.min(x), k.max(x)))
}

/// `a / b`.
pub(crate) fn div(ar: &mut Arena, a: NodeId, b: NodeId) -> NodeId {
    match (konst(ar, a), konst(ar, b)) {
        (Some(x), Some(y)) => return ar.constant(x / y),
        (Some(0.0), None) => return a,
        (None, Some(1.0)) => return a,
        (None, Some(-1.0)) => return neg(ar, a),
        (None, Some(y)) if is_power_of_two(y) => {
            // Multiplying by an exact reciprocal gives the same bits.
            return scale(ar, 1.0 / y, a);
        }
        _ => {}
    }
    if a == b {
        return ar.constant(1.0);
    }
    match (ar.node(a), ar.node(b)) {
        (Node::Neg(x), _) => {
            let d = div(ar, x, b);
            neg(ar, d)
        }
        (_, Node::Neg(y)) => {
            let d = div(ar, a, y);
            neg(ar, d)
        }
        _ => ar.intern(Node::Div(a, b)),
    }
}

fn is_power_of_two(y: f64) -> bool {
    let m = y.abs();
    m.is_normal() && (1.0 / m).is_normal() && m.to_bits() & ((1u64 << 52) - 1) == 0
}

/// `-a`.
pub(crate) fn neg(ar: &mut Arena, a: NodeId) -> NodeId {
    if let Some(x) = konst(ar, a) {
        return ar.constant(-x);
    }
    match ar.node(a) {
        Node::Neg(x) => x,
        Node::Mul(p, q) => match (konst(ar, p), konst(ar, q)) {
            (Some(c), _) => scale(ar, -c, q),
            (_, Some(c)) => scale(ar, -c, p),
            _ => ar.intern(Node::Neg(a)),
        },
        _ => ar.intern(Node::Neg(a)),
    }
}

/// `aⁿ`.
pub(crate) fn powi(ar: &mut Arena, a: NodeId, n: i32) -> NodeId {
    if n == 0 {
        return ar.constant(1.0);
    }
    if n == 1 {
        return a;
    }
    if let Some(x) = konst(ar, a) {
        return ar.constant(x.powi(n));
    }
    match ar.node(a) {
        Node::Powi(x, m) => {
            if let Some(k) = m.checked_mul(n) {
                return powi(ar, x, k);
            }
        }
        Node::Neg(x) => {
            let p = powi(ar, x, n);
            return if n % 2 == 0 { p } else { neg(ar, p) };
        }
        _ => {}
    }
    ar.intern(Node::Powi(a, n))
}

/// Elementary functions and leaves.
fn unary_or_leaf(ar: &mut Arena, node: Node) -> NodeId {
    let folded = match node {
        Node::Sin(a) => konst(ar, a).map(f64::sin),
        Node::Cos(a) => konst(ar, a).map(f64::cos),
        Node::Tan(a) => konst(ar, a).map(f64::tan),
        Node::Sqrt(a) => konst(ar, a).map(f64::sqrt),
        Node::Exp(a) => konst(ar, a).map(f64::exp),
        Node::Ln(a) => konst(ar, a).map(f64::ln),
        Node::Abs(a) => konst(ar, a).map(f64::abs),
        Node::Signum(a) => konst(ar, a).map(f64::signum),
        _ => None,
    };
    if let Some(v) = folded {
        return ar.constant(v);
    }
    match node {
        Node::Sin(a) | Node::Tan(a) => {
            if let Node::Neg(x) = ar.node(a) {
                let inner = unary_or_leaf(ar, with_arg(node, x));
                return neg(ar, inner);
            }
        }
        Node::Cos(a) | Node::Abs(a) => {
            if let Node::Neg(x) = ar.node(a) {
                return unary_or_leaf(ar, with_arg(node, x));
            }
            if let (Node::Abs(_), Node::Abs(_)) = (node, ar.node(a)) {
                return a;
            }
            if let (Node::Abs(_), Node::Powi(_, n)) = (node, ar.node(a)) {
                if n % 2 == 0 {
                    return a;
                }
            }
        }
        Node::Sqrt(a) => {
            if let Node::Powi(x, 2) = ar.node(a) {
                return unary_or_leaf(ar, Node::Abs(x));
            }
        }
        Node::Ln(a) => {
            if let Node::Exp(x) = ar.node(a) {
                return x;
            }
        }
        _ => {}
    }
    ar.intern(node)
}

/// The same unary operation applied to `x`.
fn with_arg(node: Node, x: NodeId) -> Node {
    match node {
        Node::Sin(_) => Node::Sin(x),
        Node::Cos(_) => Node::Cos(x),
        Node::Tan(_) => Node::Tan(x),
        Node::Abs(_) => Node::Abs(x),
        other => other,
    }
}
