//! Lowering of a function's graph to a straight-line program: the common
//! instruction list behind both the Rust emitter and the tape.
//!
//! Every needed node becomes one instruction, in ascending (topological)
//! order, so each shared subexpression is computed once. `a + (-b)` becomes
//! one subtraction, `sin` and `cos` of the same argument one `SinCos`, and
//! integer powers multiplications (shared per base: `x²` is reused by `x³`).

use std::collections::HashMap;

use crate::diff::reachable;
use crate::graph::{Arena, Node, NodeId, VarId};

/// Where a value lives.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Slot {
    /// Element `index` of input array `array`.
    Input { array: usize, index: usize },
    /// A literal.
    Const(f64),
    /// The result of an instruction.
    Temp(usize),
}

/// Operations of one operand.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum UnOp {
    Neg,
    Sin,
    Cos,
    Tan,
    Sqrt,
    Exp,
    Ln,
    Abs,
    Signum,
}

/// Operations of two operands.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum BinOp {
    Add,
    Sub,
    Mul,
    Div,
}

/// One instruction; `dst` indices are temporaries.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Instr {
    Unary {
        op: UnOp,
        dst: usize,
        a: Slot,
    },
    Binary {
        op: BinOp,
        dst: usize,
        a: Slot,
        b: Slot,
    },
    SinCos {
        sin: usize,
        cos: usize,
        a: Slot,
    },
}

/// A straight-line program: instructions over inputs, literals and
/// temporaries, and the slots holding each output element.
#[derive(Clone, Debug)]
pub(crate) struct Program {
    pub(crate) input_lens: Vec<usize>,
    pub(crate) instrs: Vec<Instr>,
    pub(crate) temps: usize,
    pub(crate) outputs: Vec<Vec<Slot>>,
}

/// The operands an instruction for `node` reads (negations folded into
/// subtractions are skipped).
fn operands(ar: &Arena, node: Node) -> Vec<NodeId> {
    match node {
        Node::Add(a, b) => match (ar.node(a), ar.node(b)) {
            (Node::Neg(_), Node::Neg(_)) => vec![a, b],
            (_, Node::Neg(c)) => vec![a, c],
            (Node::Neg(c), _) => vec![b, c],
            _ => vec![a, b],
        },
        other => other.children().collect(),
    }
}

struct Lowering<'a> {
    ar: &'a Arena,
    slots: Vec<Option<Slot>>,
    instrs: Vec<Instr>,
    temps: usize,
    powers: HashMap<(NodeId, u32), Slot>,
}

impl Lowering<'_> {
    fn slot(&self, id: NodeId) -> Slot {
        self.slots[id.index()].expect("operands are lowered before their users")
    }

    fn temp(&mut self) -> usize {
        self.temps += 1;
        self.temps - 1
    }

    fn unary(&mut self, op: UnOp, a: Slot) -> Slot {
        let dst = self.temp();
        self.instrs.push(Instr::Unary { op, dst, a });
        Slot::Temp(dst)
    }

    fn binary(&mut self, op: BinOp, a: Slot, b: Slot) -> Slot {
        let dst = self.temp();
        self.instrs.push(Instr::Binary { op, dst, a, b });
        Slot::Temp(dst)
    }

    /// `base^k` for `k ≥ 1` by squaring, reusing powers already computed.
    fn power(&mut self, base: NodeId, k: u32) -> Slot {
        if k == 1 {
            return self.slot(base);
        }
        if let Some(&s) = self.powers.get(&(base, k)) {
            return s;
        }
        let s = if k % 2 == 0 {
            let h = self.power(base, k / 2);
            self.binary(BinOp::Mul, h, h)
        } else {
            let p = self.power(base, k - 1);
            let b = self.slot(base);
            self.binary(BinOp::Mul, p, b)
        };
        self.powers.insert((base, k), s);
        s
    }

    fn lower(&mut self, id: NodeId, needed: &[bool]) {
        if self.slots[id.index()].is_some() {
            return; // the cosine or sine of an earlier SinCos
        }
        let ar = self.ar;
        let slot = match ar.node(id) {
            Node::Const(bits) => Slot::Const(f64::from_bits(bits)),
            Node::Var(_) => unreachable!("variables are bound before lowering"),
            Node::Add(a, b) => match (ar.node(a), ar.node(b)) {
                (Node::Neg(_), Node::Neg(_)) => self.binary(BinOp::Add, self.slot(a), self.slot(b)),
                (_, Node::Neg(c)) => self.binary(BinOp::Sub, self.slot(a), self.slot(c)),
                (Node::Neg(c), _) => self.binary(BinOp::Sub, self.slot(b), self.slot(c)),
                // `x + (-c)` is exactly `x - c`.
                (Node::Const(_), _) | (_, Node::Const(_)) => {
                    let (x, c) = if ar.node(a).as_const().is_some() {
                        (b, a)
                    } else {
                        (a, b)
                    };
                    match ar.node(c).as_const() {
                        Some(v) if v.is_sign_negative() => {
                            self.binary(BinOp::Sub, self.slot(x), Slot::Const(-v))
                        }
                        _ => self.binary(BinOp::Add, self.slot(x), self.slot(c)),
                    }
                }
                _ => self.binary(BinOp::Add, self.slot(a), self.slot(b)),
            },
            Node::Mul(a, b) => self.binary(BinOp::Mul, self.slot(a), self.slot(b)),
            Node::Div(a, b) => self.binary(BinOp::Div, self.slot(a), self.slot(b)),
            Node::Powi(a, n) => {
                let p = self.power(a, n.unsigned_abs());
                if n < 0 {
                    self.binary(BinOp::Div, Slot::Const(1.0), p)
                } else {
                    p
                }
            }
            node @ (Node::Sin(a) | Node::Cos(a)) => {
                let is_sin = matches!(node, Node::Sin(_));
                let partner = if is_sin { Node::Cos(a) } else { Node::Sin(a) };
                match ar.lookup(&partner).filter(|p| needed[p.index()]) {
                    Some(p) => {
                        let (sin, cos) = (self.temp(), self.temp());
                        self.instrs.push(Instr::SinCos {
                            sin,
                            cos,
                            a: self.slot(a),
                        });
                        let (mine, other) = if is_sin { (sin, cos) } else { (cos, sin) };
                        self.slots[p.index()] = Some(Slot::Temp(other));
                        Slot::Temp(mine)
                    }
                    None => {
                        let op = if is_sin { UnOp::Sin } else { UnOp::Cos };
                        self.unary(op, self.slot(a))
                    }
                }
            }
            Node::Neg(a) => self.unary(UnOp::Neg, self.slot(a)),
            Node::Tan(a) => self.unary(UnOp::Tan, self.slot(a)),
            Node::Sqrt(a) => self.unary(UnOp::Sqrt, self.slot(a)),
            Node::Exp(a) => self.unary(UnOp::Exp, self.slot(a)),
            Node::Ln(a) => self.unary(UnOp::Ln, self.slot(a)),
            Node::Abs(a) => self.unary(UnOp::Abs, self.slot(a)),
            Node::Signum(a) => self.unary(UnOp::Signum, self.slot(a)),
        };
        self.slots[id.index()] = Some(slot);
    }
}

impl Program {
    /// Lowers the outputs `roots` (per output array, per element) with
    /// variables bound to input slots by `bindings`.
    ///
    /// On an unbound variable, returns `(output array, element, variable)`
    /// of the first output element that depends on it.
    pub(crate) fn lower(
        ar: &Arena,
        bindings: &HashMap<VarId, Slot>,
        input_lens: &[usize],
        roots: &[Vec<NodeId>],
    ) -> Result<Program, (usize, usize, VarId)> {
        let mut needed = vec![false; ar.len()];
        let mut stack: Vec<NodeId> = roots.iter().flatten().copied().collect();
        while let Some(id) = stack.pop() {
            if !std::mem::replace(&mut needed[id.index()], true) {
                stack.extend(operands(ar, ar.node(id)));
            }
        }
        let mut lowering = Lowering {
            ar,
            slots: vec![None; ar.len()],
            instrs: Vec::new(),
            temps: 0,
            powers: HashMap::new(),
        };
        for (i, _) in needed.iter().enumerate().filter(|(_, &n)| n) {
            let id = ar.id_at(i);
            if let Node::Var(v) = ar.node(id) {
                match bindings.get(&v) {
                    Some(&slot) => lowering.slots[i] = Some(slot),
                    None => return Err(first_user(ar, roots, v)),
                }
            } else {
                lowering.lower(id, &needed);
            }
        }
        let outputs = roots
            .iter()
            .map(|r| r.iter().map(|&id| lowering.slot(id)).collect())
            .collect();
        Ok(Program {
            input_lens: input_lens.to_vec(),
            instrs: lowering.instrs,
            temps: lowering.temps,
            outputs,
        })
    }
}

/// The first output element that depends on variable `v`.
fn first_user(ar: &Arena, roots: &[Vec<NodeId>], v: VarId) -> (usize, usize, VarId) {
    for (o, elems) in roots.iter().enumerate() {
        for (i, &id) in elems.iter().enumerate() {
            if reachable(ar, &[id])
                .iter()
                .any(|&n| ar.node(n) == Node::Var(v))
            {
                return (o, i, v);
            }
        }
    }
    unreachable!("an unbound variable is reachable from some output")
}
