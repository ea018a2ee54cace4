//! Direct evaluation of graph nodes in f64: the reference semantics that the
//! tape and the emitted code are tested against.

use crate::graph::{Arena, Node, NodeId};

/// Evaluates `roots` with `vars[i]` the value of the `i`-th variable.
///
/// # Panics
/// If a root depends on a variable beyond `vars`.
pub(crate) fn eval_nodes(ar: &Arena, roots: &[NodeId], vars: &[f64]) -> Vec<f64> {
    let top = roots.iter().map(|r| r.index() + 1).max().unwrap_or(0);
    let mut values = vec![0.0; top];
    for i in 0..top {
        values[i] = eval_node(ar.node_at(i), &values, vars);
    }
    roots.iter().map(|r| values[r.index()]).collect()
}

fn eval_node(node: Node, v: &[f64], vars: &[f64]) -> f64 {
    let at = |id: NodeId| v[id.index()];
    match node {
        Node::Const(bits) => f64::from_bits(bits),
        Node::Var(x) => vars[x.index()],
        Node::Add(a, b) => at(a) + at(b),
        Node::Mul(a, b) => at(a) * at(b),
        Node::Div(a, b) => at(a) / at(b),
        Node::Neg(a) => -at(a),
        Node::Sin(a) => at(a).sin(),
        Node::Cos(a) => at(a).cos(),
        Node::Tan(a) => at(a).tan(),
        Node::Sqrt(a) => at(a).sqrt(),
        Node::Powi(a, n) => at(a).powi(n),
        Node::Exp(a) => at(a).exp(),
        Node::Ln(a) => at(a).ln(),
        Node::Abs(a) => at(a).abs(),
        Node::Signum(a) => at(a).signum(),
    }
}
