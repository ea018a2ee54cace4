//! Symbolic differentiation: local partial derivatives of every operation,
//! accumulated forward (tangents, one sweep per variable) or in reverse
//! (adjoints, one sweep per output).
//!
//! Both sweeps build their results in the same hash-consed graph, so a
//! derivative shares every subexpression it has in common with the
//! function itself.

use std::collections::HashMap;

use crate::graph::{Arena, Graph, Node, NodeId};
use crate::simplify;

/// The partial derivatives `∂node/∂child` of `node` (id `id`), paired with
/// the child; at most two.
fn partials(ar: &mut Arena, id: NodeId) -> [Option<(NodeId, NodeId)>; 2] {
    let one = ar.constant(1.0);
    match ar.node(id) {
        Node::Const(_) | Node::Var(_) | Node::Signum(_) => [None, None],
        Node::Add(a, b) => [Some((a, one)), Some((b, one))],
        Node::Mul(a, b) => [Some((a, b)), Some((b, a))],
        Node::Div(a, b) => {
            // d(a/b) = da / b - (a/b) db / b
            let inv_b = simplify::div(ar, one, b);
            let q_over_b = simplify::mul(ar, id, inv_b);
            let dq_db = simplify::neg(ar, q_over_b);
            [Some((a, inv_b)), Some((b, dq_db))]
        }
        Node::Neg(a) => [Some((a, ar.constant(-1.0))), None],
        Node::Sin(a) => [Some((a, simplify::make(ar, Node::Cos(a)))), None],
        Node::Cos(a) => {
            let s = simplify::make(ar, Node::Sin(a));
            [Some((a, simplify::neg(ar, s))), None]
        }
        Node::Tan(a) => {
            let t2 = simplify::powi(ar, id, 2);
            [Some((a, simplify::add(ar, one, t2))), None]
        }
        Node::Sqrt(a) => {
            let half = ar.constant(0.5);
            [Some((a, simplify::div(ar, half, id))), None]
        }
        Node::Powi(a, n) => {
            let p = simplify::powi(ar, a, n - 1);
            let k = ar.constant(f64::from(n));
            [Some((a, simplify::mul(ar, k, p))), None]
        }
        Node::Exp(a) => [Some((a, id)), None],
        Node::Ln(a) => [Some((a, simplify::div(ar, one, a))), None],
        Node::Abs(a) => [Some((a, simplify::make(ar, Node::Signum(a)))), None],
    }
}

/// The nodes reachable from `roots`, in ascending (topological) order.
pub(crate) fn reachable(ar: &Arena, roots: &[NodeId]) -> Vec<NodeId> {
    let mut seen = vec![false; ar.len()];
    let mut stack: Vec<NodeId> = roots.to_vec();
    while let Some(id) = stack.pop() {
        if !std::mem::replace(&mut seen[id.index()], true) {
            stack.extend(ar.node(id).children());
        }
    }
    seen.iter()
        .enumerate()
        .filter(|(_, &s)| s)
        .map(|(i, _)| ar.id_at(i))
        .collect()
}

/// Forward sweep: the derivative of every node in `order` (ascending ids)
/// with respect to the variable node `var`.
pub(crate) fn tangents(ar: &mut Arena, order: &[NodeId], var: NodeId) -> HashMap<NodeId, NodeId> {
    let zero = ar.constant(0.0);
    let mut dot: HashMap<NodeId, NodeId> = HashMap::new();
    for &id in order {
        let d = if id == var {
            ar.constant(1.0)
        } else {
            let children: Vec<NodeId> = ar.node(id).children().collect();
            if children
                .iter()
                .all(|c| dot.get(c).is_none_or(|&d| d == zero))
            {
                zero
            } else {
                let mut acc = zero;
                for (child, partial) in partials(ar, id).into_iter().flatten() {
                    let dc = dot.get(&child).copied().unwrap_or(zero);
                    if dc != zero {
                        let term = simplify::mul(ar, partial, dc);
                        acc = simplify::add(ar, acc, term);
                    }
                }
                acc
            }
        };
        if d != zero {
            dot.insert(id, d);
        }
    }
    dot
}

/// Reverse sweep: the adjoint of every node in `order` (ascending ids) for
/// the output `root`.
pub(crate) fn adjoints(ar: &mut Arena, order: &[NodeId], root: NodeId) -> HashMap<NodeId, NodeId> {
    let zero = ar.constant(0.0);
    let mut bar: HashMap<NodeId, NodeId> = HashMap::new();
    bar.insert(root, ar.constant(1.0));
    for &id in order.iter().rev() {
        let Some(&b) = bar.get(&id) else { continue };
        if b == zero {
            continue;
        }
        for (child, partial) in partials(ar, id).into_iter().flatten() {
            let term = simplify::mul(ar, b, partial);
            let acc = bar.get(&child).copied().unwrap_or(zero);
            let sum = simplify::add(ar, acc, term);
            bar.insert(child, sum);
        }
    }
    bar
}

impl Graph {
    /// The derivative of `e` with respect to the variable `x`.
    ///
    /// # Panics
    /// If `x` is not a variable.
    ///
    /// # Example
    /// ```
    /// use codegen::Graph;
    /// let g = Graph::new();
    /// let x = g.var("x");
    /// let d = g.diff(x.sin() * x, x);
    /// assert_eq!(d, x.cos() * x + x.sin());
    /// ```
    pub fn diff<'g>(&'g self, e: crate::Expr<'g>, x: crate::Expr<'g>) -> crate::Expr<'g> {
        assert!(x.as_var().is_some(), "diff: {x} is not a variable");
        let id = {
            let mut ar = self.arena_mut();
            let order = reachable(&ar, &[e.id()]);
            let dot = tangents(&mut ar, &order, x.id());
            match dot.get(&e.id()) {
                Some(&d) => d,
                None => ar.constant(0.0),
            }
        };
        self.expr(id)
    }
}
