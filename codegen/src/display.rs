//! Infix rendering of expressions for `Debug` and `Display`.

use std::fmt;

use crate::graph::{Arena, Node, NodeId};

/// An expression rendered in infix notation with full parentheses.
pub(crate) struct Infix<'a> {
    arena: &'a Arena,
    id: NodeId,
}

impl<'a> Infix<'a> {
    /// Renders node `id` of `arena`.
    pub(crate) fn new(arena: &'a Arena, id: NodeId) -> Self {
        Self { arena, id }
    }

    fn sub(&self, id: NodeId) -> Infix<'a> {
        Infix::new(self.arena, id)
    }
}

impl fmt::Display for Infix<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let s = |id| self.sub(id);
        match self.arena.node(self.id) {
            Node::Const(bits) => write!(f, "{:?}", f64::from_bits(bits)),
            Node::Var(v) => f.write_str(self.arena.var_name(v)),
            Node::Add(a, b) => match self.arena.node(b) {
                Node::Neg(c) => write!(f, "({} - {})", s(a), s(c)),
                _ => write!(f, "({} + {})", s(a), s(b)),
            },
            Node::Mul(a, b) => write!(f, "({} * {})", s(a), s(b)),
            Node::Div(a, b) => write!(f, "({} / {})", s(a), s(b)),
            Node::Neg(a) => write!(f, "-{}", s(a)),
            Node::Powi(a, n) => write!(f, "{}^{n}", s(a)),
            Node::Sin(a) => write!(f, "sin({})", s(a)),
            Node::Cos(a) => write!(f, "cos({})", s(a)),
            Node::Tan(a) => write!(f, "tan({})", s(a)),
            Node::Sqrt(a) => write!(f, "sqrt({})", s(a)),
            Node::Exp(a) => write!(f, "exp({})", s(a)),
            Node::Ln(a) => write!(f, "ln({})", s(a)),
            Node::Abs(a) => write!(f, "abs({})", s(a)),
            Node::Signum(a) => write!(f, "signum({})", s(a)),
        }
    }
}
