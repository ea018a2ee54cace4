//! Sparse symbolic Jacobians and their structural sparsity pattern.

use crate::diff::{adjoints, reachable, tangents};
use crate::graph::{Arena, Expr, Graph, Node, NodeId};

/// How the derivatives of a Jacobian are accumulated.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum JacobianMode {
    /// Build both and keep the one whose evaluation (outputs and Jacobian
    /// together) costs fewer weighted operations.
    #[default]
    Auto,
    /// Forward accumulation: one tangent sweep per variable.
    Forward,
    /// Reverse accumulation: one adjoint sweep per output.
    Reverse,
}

/// The structural sparsity pattern of a matrix in compressed sparse column
/// (CSC) form: entries ordered by column, then by row.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SparsityPattern {
    nrows: usize,
    ncols: usize,
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
}

impl SparsityPattern {
    /// The pattern of the given `(row, col)` entries, which must be sorted by
    /// column, then row, without duplicates.
    fn from_sorted(nrows: usize, ncols: usize, entries: &[(usize, usize)]) -> Self {
        debug_assert!(entries
            .windows(2)
            .all(|w| (w[0].1, w[0].0) < (w[1].1, w[1].0)));
        let mut col_ptr = vec![0; ncols + 1];
        for &(_, c) in entries {
            col_ptr[c + 1] += 1;
        }
        for c in 0..ncols {
            col_ptr[c + 1] += col_ptr[c];
        }
        let row_idx = entries.iter().map(|&(r, _)| r).collect();
        Self {
            nrows,
            ncols,
            col_ptr,
            row_idx,
        }
    }

    /// Number of rows.
    pub fn nrows(&self) -> usize {
        self.nrows
    }

    /// Number of columns.
    pub fn ncols(&self) -> usize {
        self.ncols
    }

    /// Number of structural nonzeros.
    pub fn nnz(&self) -> usize {
        self.row_idx.len()
    }

    /// CSC column pointers (`ncols + 1` entries): the entries of column `c`
    /// are `col_ptr[c]..col_ptr[c + 1]`.
    pub fn col_ptr(&self) -> &[usize] {
        &self.col_ptr
    }

    /// CSC row index of every entry.
    pub fn row_idx(&self) -> &[usize] {
        &self.row_idx
    }

    /// Column index of every entry (expanded from the column pointers).
    pub fn col_idx(&self) -> Vec<usize> {
        (0..self.ncols)
            .flat_map(|c| std::iter::repeat_n(c, self.col_ptr[c + 1] - self.col_ptr[c]))
            .collect()
    }

    /// Position of entry `(row, col)` in the value order, if it is a
    /// structural nonzero.
    pub fn position(&self, row: usize, col: usize) -> Option<usize> {
        if col >= self.ncols {
            return None;
        }
        let (lo, hi) = (self.col_ptr[col], self.col_ptr[col + 1]);
        self.row_idx[lo..hi]
            .binary_search(&row)
            .ok()
            .map(|k| lo + k)
    }
}

/// A sparse symbolic Jacobian `∂outputs/∂vars`: its structural nonzeros in
/// CSC order and the pattern they occupy.
///
/// Entries that are identically zero (after simplification) are not part of
/// the pattern.
///
/// # Example
/// ```
/// use codegen::{Graph, JacobianMode};
/// let g = Graph::new();
/// let x = g.vars("x", 2);
/// let f = [x[0] * x[1], x[1].sin()];
/// let jac = g.jacobian(&f, &x, JacobianMode::Auto);
/// assert_eq!(jac.pattern().nnz(), 3); // ∂f1/∂x0 is structurally zero
/// assert_eq!(jac.get(0, 0), x[1]);
/// assert_eq!(jac.get(1, 1), x[1].cos());
/// assert!(jac.get(1, 0).is_zero());
/// ```
pub struct Jacobian<'g> {
    values: Vec<Expr<'g>>,
    pattern: SparsityPattern,
    mode: JacobianMode,
    /// The constant zero of the graph, for the structural zeros.
    zero: Expr<'g>,
}

impl<'g> Jacobian<'g> {
    /// The structural nonzeros in CSC order.
    pub fn values(&self) -> &[Expr<'g>] {
        &self.values
    }

    /// The sparsity pattern of [`Jacobian::values`].
    pub fn pattern(&self) -> &SparsityPattern {
        &self.pattern
    }

    /// The accumulation that was used (`Forward` or `Reverse`; never `Auto`).
    pub fn mode(&self) -> JacobianMode {
        self.mode
    }

    /// Entry `(row, col)`, zero where structurally zero.
    pub fn get(&self, row: usize, col: usize) -> Expr<'g> {
        match self.pattern.position(row, col) {
            Some(k) => self.values[k],
            None => self.zero,
        }
    }
}

/// Relative cost of evaluating one node, in units of an addition.
fn weight(node: Node) -> usize {
    match node {
        Node::Const(_) | Node::Var(_) => 0,
        Node::Add(..) | Node::Mul(..) | Node::Neg(_) | Node::Abs(_) | Node::Signum(_) => 1,
        Node::Div(..) | Node::Sqrt(_) => 4,
        Node::Powi(_, n) => 2 * (32 - n.unsigned_abs().leading_zeros()) as usize,
        Node::Sin(_) | Node::Cos(_) | Node::Tan(_) | Node::Exp(_) | Node::Ln(_) => 20,
    }
}

/// Weighted operation count of evaluating `roots` once, sharing every
/// common subexpression.
pub(crate) fn cost(ar: &Arena, roots: &[NodeId]) -> usize {
    reachable(ar, roots)
        .iter()
        .map(|&id| weight(ar.node(id)))
        .sum()
}

/// Dense Jacobian (row-major, `NodeId`s) by one accumulation.
fn dense(ar: &mut Arena, outputs: &[NodeId], vars: &[NodeId], mode: JacobianMode) -> Vec<NodeId> {
    let zero = ar.constant(0.0);
    let order = reachable(ar, outputs);
    let (m, n) = (outputs.len(), vars.len());
    let mut out = vec![zero; m * n];
    match mode {
        JacobianMode::Reverse => {
            for (i, &o) in outputs.iter().enumerate() {
                let bar = adjoints(ar, &order, o);
                for (j, v) in vars.iter().enumerate() {
                    out[i * n + j] = bar.get(v).copied().unwrap_or(zero);
                }
            }
        }
        _ => {
            for (j, &v) in vars.iter().enumerate() {
                let dot = tangents(ar, &order, v);
                for (i, o) in outputs.iter().enumerate() {
                    out[i * n + j] = dot.get(o).copied().unwrap_or(zero);
                }
            }
        }
    }
    out
}

impl Graph {
    /// The Jacobian of `outputs` with respect to the variables `vars`.
    ///
    /// With [`JacobianMode::Auto`] both accumulations are built and the one
    /// that is cheaper to evaluate together with the outputs is kept.
    ///
    /// # Panics
    /// If an element of `vars` is not a variable.
    pub fn jacobian<'g>(
        &'g self,
        outputs: &[Expr<'g>],
        vars: &[Expr<'g>],
        mode: JacobianMode,
    ) -> Jacobian<'g> {
        for v in vars {
            assert!(v.as_var().is_some(), "jacobian: {v} is not a variable");
        }
        let outs: Vec<NodeId> = outputs.iter().map(|e| e.id()).collect();
        let vs: Vec<NodeId> = vars.iter().map(|e| e.id()).collect();
        let (mode, ids) = {
            let mut ar = self.arena_mut();
            let mut build = |mode| (mode, dense(&mut ar, &outs, &vs, mode));
            match mode {
                JacobianMode::Auto => {
                    let fwd = build(JacobianMode::Forward);
                    let rev = build(JacobianMode::Reverse);
                    let zero = ar.constant(0.0);
                    let cost_of = |ids: &[NodeId]| {
                        let roots: Vec<NodeId> = outs
                            .iter()
                            .chain(ids)
                            .copied()
                            .filter(|&i| i != zero)
                            .collect();
                        cost(&ar, &roots)
                    };
                    if cost_of(&rev.1) < cost_of(&fwd.1) {
                        rev
                    } else {
                        fwd
                    }
                }
                m => build(m),
            }
        };
        let (m, n) = (outputs.len(), vars.len());
        let zero = self.constant(0.0).id();
        let mut entries = Vec::new();
        let mut values = Vec::new();
        for c in 0..n {
            for r in 0..m {
                let id = ids[r * n + c];
                if id != zero {
                    entries.push((r, c));
                    values.push(self.expr(id));
                }
            }
        }
        Jacobian {
            values,
            pattern: SparsityPattern::from_sorted(m, n, &entries),
            mode,
            zero: self.expr(zero),
        }
    }

    /// Weighted operation count of evaluating `roots` once with every common
    /// subexpression computed once (additions count 1, divisions and square
    /// roots 4, transcendental functions 20).
    pub fn cost(&self, roots: &[Expr<'_>]) -> usize {
        let ids: Vec<NodeId> = roots.iter().map(|e| e.id()).collect();
        cost(&self.arena(), &ids)
    }
}
