//! Hash-consed expression graph: an arena of nodes where equal
//! subexpressions are stored once.

use std::cell::RefCell;
use std::collections::HashMap;
use std::fmt;

use crate::simplify;

/// Handle of a node in a [`Graph`].
///
/// Ids grow in creation order and every node's children are created before
/// it, so ascending id order is a topological order of the graph.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct NodeId(u32);

impl NodeId {
    /// Position of the node in the arena.
    pub(crate) fn index(self) -> usize {
        self.0 as usize
    }
}

/// Index of a variable in a [`Graph`] (the order in which variables were
/// declared).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct VarId(u32);

impl VarId {
    /// Position of the variable in declaration order.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// One operation of the graph.
///
/// Commutative operations (`Add`, `Mul`) keep their children in ascending id
/// order; subtraction is `Add(a, Neg(b))`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) enum Node {
    /// A constant, stored as its bit pattern (`-0.0` is normalised to `0.0`).
    Const(u64),
    /// A variable.
    Var(VarId),
    Add(NodeId, NodeId),
    Mul(NodeId, NodeId),
    Div(NodeId, NodeId),
    Neg(NodeId),
    Sin(NodeId),
    Cos(NodeId),
    Tan(NodeId),
    Sqrt(NodeId),
    Powi(NodeId, i32),
    Exp(NodeId),
    Ln(NodeId),
    Abs(NodeId),
    /// `f64::signum`, the derivative of `Abs`.
    Signum(NodeId),
}

impl Node {
    /// The children of this node, in order.
    pub(crate) fn children(&self) -> impl Iterator<Item = NodeId> {
        let (a, b) = match *self {
            Node::Const(_) | Node::Var(_) => (None, None),
            Node::Add(a, b) | Node::Mul(a, b) | Node::Div(a, b) => (Some(a), Some(b)),
            Node::Neg(a)
            | Node::Sin(a)
            | Node::Cos(a)
            | Node::Tan(a)
            | Node::Sqrt(a)
            | Node::Powi(a, _)
            | Node::Exp(a)
            | Node::Ln(a)
            | Node::Abs(a)
            | Node::Signum(a) => (Some(a), None),
        };
        a.into_iter().chain(b)
    }

    /// The constant value, if this is a constant.
    pub(crate) fn as_const(&self) -> Option<f64> {
        match *self {
            Node::Const(bits) => Some(f64::from_bits(bits)),
            _ => None,
        }
    }
}

/// The arena behind a [`Graph`]: nodes, the memo table that makes equal nodes
/// one, and the variable names.
#[derive(Default)]
pub(crate) struct Arena {
    nodes: Vec<Node>,
    memo: HashMap<Node, NodeId>,
    var_names: Vec<String>,
    var_nodes: Vec<NodeId>,
}

impl Arena {
    /// The node behind an id.
    pub(crate) fn node(&self, id: NodeId) -> Node {
        self.nodes[id.index()]
    }

    /// The node at arena position `i`.
    pub(crate) fn node_at(&self, i: usize) -> Node {
        self.nodes[i]
    }

    /// The id of arena position `i`.
    pub(crate) fn id_at(&self, i: usize) -> NodeId {
        debug_assert!(i < self.nodes.len());
        NodeId(i as u32)
    }

    /// Number of nodes in the arena.
    pub(crate) fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Inserts `node` as given (no simplification) or returns the id of the
    /// equal node already present.
    pub(crate) fn intern(&mut self, node: Node) -> NodeId {
        if let Some(&id) = self.memo.get(&node) {
            return id;
        }
        let id = NodeId(u32::try_from(self.nodes.len()).expect("graph exceeds u32::MAX nodes"));
        debug_assert!(node.children().all(|c| c < id), "children precede parents");
        self.nodes.push(node);
        self.memo.insert(node, id);
        id
    }

    /// The id of `node` if it is already in the arena.
    pub(crate) fn lookup(&self, node: &Node) -> Option<NodeId> {
        self.memo.get(node).copied()
    }

    /// The node for constant `value`.
    pub(crate) fn constant(&mut self, value: f64) -> NodeId {
        let value = if value == 0.0 { 0.0 } else { value };
        self.intern(Node::Const(value.to_bits()))
    }

    /// Declares a new variable.
    fn var(&mut self, name: String) -> NodeId {
        let var = VarId(u32::try_from(self.var_names.len()).expect("too many variables"));
        self.var_names.push(name);
        let id = self.intern(Node::Var(var));
        self.var_nodes.push(id);
        id
    }

    /// The name a variable was declared with.
    pub(crate) fn var_name(&self, var: VarId) -> &str {
        &self.var_names[var.index()]
    }
}

/// A hash-consed expression graph.
///
/// Expressions are built through [`Expr`] handles with ordinary operators and
/// methods; every construction simplifies (constant folding, identities such
/// as `x + 0`, `x - x`, `-(-x)`, `x * x → x²`) and returns the existing node
/// when an equal one is already present, so shared subexpressions are shared
/// nodes.
///
/// # Example
/// ```
/// use codegen::Graph;
/// let g = Graph::new();
/// let x = g.var("x");
/// let y = g.var("y");
/// let a = (x + y) * x.sin();
/// let b = x.sin() * (y + x);
/// assert_eq!(a, b); // same node, whatever the construction order
/// assert_eq!(x - x, g.constant(0.0));
/// assert_eq!(a.eval(&[2.0, 3.0]), 5.0 * 2.0_f64.sin());
/// ```
#[derive(Default)]
pub struct Graph {
    arena: RefCell<Arena>,
}

impl Graph {
    /// An empty graph.
    pub fn new() -> Self {
        Self::default()
    }

    /// Declares a new scalar variable named `name` (names are for display and
    /// need not be unique).
    pub fn var(&self, name: &str) -> Expr<'_> {
        let id = self.arena.borrow_mut().var(name.to_owned());
        self.expr(id)
    }

    /// Declares `len` variables named `name[0]`, `name[1]`, ….
    pub fn vars(&self, name: &str, len: usize) -> Vec<Expr<'_>> {
        (0..len)
            .map(|i| self.var(&format!("{name}[{i}]")))
            .collect()
    }

    /// The constant `value`.
    pub fn constant(&self, value: f64) -> Expr<'_> {
        let id = self.arena.borrow_mut().constant(value);
        self.expr(id)
    }

    /// Number of nodes created so far.
    pub fn node_count(&self) -> usize {
        self.arena.borrow().len()
    }

    /// Number of variables declared so far.
    pub fn var_count(&self) -> usize {
        self.arena.borrow().var_nodes.len()
    }

    /// The handle of an existing node.
    pub(crate) fn expr(&self, id: NodeId) -> Expr<'_> {
        Expr { graph: self, id }
    }

    /// Shared access to the arena.
    pub(crate) fn arena(&self) -> std::cell::Ref<'_, Arena> {
        self.arena.borrow()
    }

    /// Exclusive access to the arena.
    pub(crate) fn arena_mut(&self) -> std::cell::RefMut<'_, Arena> {
        self.arena.borrow_mut()
    }

    /// Builds `node` with simplification.
    pub(crate) fn make(&self, node: Node) -> NodeId {
        simplify::make(&mut self.arena.borrow_mut(), node)
    }

    fn unary(&self, op: fn(NodeId) -> Node, a: Expr<'_>) -> Expr<'_> {
        self.check(a);
        self.expr(self.make(op(a.id)))
    }

    fn binary(
        &self,
        op: fn(&mut Arena, NodeId, NodeId) -> NodeId,
        a: Expr<'_>,
        b: Expr<'_>,
    ) -> Expr<'_> {
        self.check(a);
        self.check(b);
        self.expr(op(&mut self.arena.borrow_mut(), a.id, b.id))
    }

    /// The sum of `terms` (zero when empty).
    pub fn sum<'g>(&'g self, terms: impl IntoIterator<Item = Expr<'g>>) -> Expr<'g> {
        terms.into_iter().fold(self.constant(0.0), |acc, t| acc + t)
    }

    fn check(&self, e: Expr<'_>) {
        assert!(
            std::ptr::eq(self, e.graph),
            "expressions of different graphs cannot be combined"
        );
    }
}

/// A handle to an expression in a [`Graph`]: cheap to copy, combined with
/// `+ - * /`, unary `-` and the methods below. Two handles are equal exactly
/// when they are the same node.
#[derive(Clone, Copy)]
pub struct Expr<'g> {
    graph: &'g Graph,
    id: NodeId,
}

impl PartialEq for Expr<'_> {
    fn eq(&self, other: &Self) -> bool {
        std::ptr::eq(self.graph, other.graph) && self.id == other.id
    }
}

impl Eq for Expr<'_> {}

impl fmt::Debug for Expr<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}",
            crate::display::Infix::new(&self.graph.arena(), self.id)
        )
    }
}

impl fmt::Display for Expr<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Debug::fmt(self, f)
    }
}

impl<'g> Expr<'g> {
    /// The node id of this expression.
    pub fn id(self) -> NodeId {
        self.id
    }

    /// The graph this expression lives in.
    pub fn graph(self) -> &'g Graph {
        self.graph
    }

    /// The value if this expression is a constant.
    pub fn as_const(self) -> Option<f64> {
        self.graph.arena().node(self.id).as_const()
    }

    /// The variable if this expression is one.
    pub fn as_var(self) -> Option<VarId> {
        match self.graph.arena().node(self.id) {
            Node::Var(v) => Some(v),
            _ => None,
        }
    }

    /// Whether this expression is the constant zero.
    pub fn is_zero(self) -> bool {
        self.as_const() == Some(0.0)
    }

    /// Sine.
    pub fn sin(self) -> Self {
        self.graph.unary(Node::Sin, self)
    }
    /// Cosine.
    pub fn cos(self) -> Self {
        self.graph.unary(Node::Cos, self)
    }
    /// Tangent.
    pub fn tan(self) -> Self {
        self.graph.unary(Node::Tan, self)
    }
    /// Square root.
    pub fn sqrt(self) -> Self {
        self.graph.unary(Node::Sqrt, self)
    }
    /// Natural exponential.
    pub fn exp(self) -> Self {
        self.graph.unary(Node::Exp, self)
    }
    /// Natural logarithm.
    pub fn ln(self) -> Self {
        self.graph.unary(Node::Ln, self)
    }
    /// Absolute value.
    pub fn abs(self) -> Self {
        self.graph.unary(Node::Abs, self)
    }
    /// Sign (`f64::signum`: ±1, and 1 at +0).
    pub fn signum(self) -> Self {
        self.graph.unary(Node::Signum, self)
    }
    /// Integer power; emitted as multiplications.
    pub fn powi(self, n: i32) -> Self {
        self.graph.check(self);
        self.graph.expr(self.graph.make(Node::Powi(self.id, n)))
    }

    /// Evaluates the expression directly in f64 with `vars[i]` the value of
    /// the variable declared `i`-th (a reference evaluator; compile to a
    /// [`crate::Tape`] or Rust for speed).
    ///
    /// # Panics
    /// If `vars` is shorter than the number of declared variables.
    pub fn eval(self, vars: &[f64]) -> f64 {
        crate::eval::eval_nodes(&self.graph.arena(), &[self.id], vars)[0]
    }
}

macro_rules! binary_ops {
    ($($trait:ident $method:ident $node:expr;)*) => {$(
        impl<'g> std::ops::$trait for Expr<'g> {
            type Output = Expr<'g>;
            fn $method(self, rhs: Expr<'g>) -> Expr<'g> {
                self.graph.binary($node, self, rhs)
            }
        }
        impl<'g> std::ops::$trait<f64> for Expr<'g> {
            type Output = Expr<'g>;
            fn $method(self, rhs: f64) -> Expr<'g> {
                self.graph.binary($node, self, self.graph.constant(rhs))
            }
        }
        impl<'g> std::ops::$trait<Expr<'g>> for f64 {
            type Output = Expr<'g>;
            fn $method(self, rhs: Expr<'g>) -> Expr<'g> {
                rhs.graph.binary($node, rhs.graph.constant(self), rhs)
            }
        }
    )*};
}

binary_ops! {
    Add add simplify::add;
    Sub sub simplify::sub;
    Mul mul simplify::mul;
    Div div simplify::div;
}

impl<'g> std::ops::Neg for Expr<'g> {
    type Output = Expr<'g>;
    fn neg(self) -> Expr<'g> {
        self.graph.unary(Node::Neg, self)
    }
}

macro_rules! assign_ops {
    ($($trait:ident $method:ident $op:tt;)*) => {$(
        impl<'g> std::ops::$trait for Expr<'g> {
            fn $method(&mut self, rhs: Expr<'g>) {
                *self = *self $op rhs;
            }
        }
        impl<'g> std::ops::$trait<f64> for Expr<'g> {
            fn $method(&mut self, rhs: f64) {
                *self = *self $op rhs;
            }
        }
    )*};
}

assign_ops! {
    AddAssign add_assign +;
    SubAssign sub_assign -;
    MulAssign mul_assign *;
    DivAssign div_assign /;
}
