//! The tape interpreter: a lowered program as a flat instruction list over
//! one register file, evaluated at run time without allocation.

use crate::error::LengthMismatch;
use crate::schedule::{BinOp, Instr, Program, Slot, UnOp};

#[derive(Clone, Copy, Debug)]
enum Op {
    Bin(BinOp),
    Un(UnOp),
    SinCos,
}

/// One tape instruction: registers `dst` (and `b` as the second result of
/// `SinCos`) computed from `a` and `b`.
#[derive(Clone, Copy, Debug)]
struct TapeInstr {
    op: Op,
    dst: u32,
    a: u32,
    b: u32,
}

/// A compiled function evaluated by interpretation, for functions that
/// exist only at run time. Registers hold the inputs (flattened in input
/// order), then the literals, then the temporaries.
///
/// It performs exactly the operations of the emitted Rust in the same order,
/// so both give bit-identical results.
///
/// # Example
/// ```
/// use codegen::{Function, Graph};
/// let g = Graph::new();
/// let x = g.var("x");
/// let mut tape = Function::new(&g, "f").input("x", &[x]).output("y", &[x.sin() * 2.0])
///     .to_tape().unwrap();
/// let mut y = [0.0];
/// tape.eval(&[0.5], &mut y).unwrap();
/// assert_eq!(y[0], 0.5_f64.sin() * 2.0);
/// ```
#[derive(Clone, Debug)]
pub struct Tape {
    instrs: Vec<TapeInstr>,
    regs: Vec<f64>,
    n_inputs: usize,
    outputs: Vec<u32>,
}

impl Tape {
    /// Compiles a lowered program.
    pub(crate) fn new(program: &Program) -> Self {
        let n_inputs: usize = program.input_lens.iter().sum();
        let offsets: Vec<usize> = program
            .input_lens
            .iter()
            .scan(0, |acc, &len| {
                let start = *acc;
                *acc += len;
                Some(start)
            })
            .collect();
        let mut consts: Vec<f64> = Vec::new();
        let const_reg = |v: f64, consts: &mut Vec<f64>| {
            let k = consts
                .iter()
                .position(|c| c.to_bits() == v.to_bits())
                .unwrap_or_else(|| {
                    consts.push(v);
                    consts.len() - 1
                });
            n_inputs + k
        };
        // Literals first, so that temporaries can follow them.
        for instr in &program.instrs {
            for slot in instr_slots(instr) {
                if let Slot::Const(v) = slot {
                    const_reg(v, &mut consts);
                }
            }
        }
        for slot in program.outputs.iter().flatten() {
            if let Slot::Const(v) = *slot {
                const_reg(v, &mut consts);
            }
        }
        let temp_base = n_inputs + consts.len();
        let mut reg = |slot: Slot| -> u32 {
            let r = match slot {
                Slot::Input { array, index } => offsets[array] + index,
                Slot::Const(v) => const_reg(v, &mut consts),
                Slot::Temp(t) => temp_base + t,
            };
            u32::try_from(r).expect("tape exceeds u32 registers")
        };
        let instrs: Vec<TapeInstr> = program
            .instrs
            .iter()
            .map(|instr| match *instr {
                Instr::Binary { op, dst, a, b } => TapeInstr {
                    op: Op::Bin(op),
                    dst: reg(Slot::Temp(dst)),
                    a: reg(a),
                    b: reg(b),
                },
                Instr::Unary { op, dst, a } => TapeInstr {
                    op: Op::Un(op),
                    dst: reg(Slot::Temp(dst)),
                    a: reg(a),
                    b: 0,
                },
                Instr::SinCos { sin, cos, a } => TapeInstr {
                    op: Op::SinCos,
                    dst: reg(Slot::Temp(sin)),
                    a: reg(a),
                    b: reg(Slot::Temp(cos)),
                },
            })
            .collect();
        let outputs = program.outputs.iter().flatten().map(|&s| reg(s)).collect();
        let mut regs = vec![0.0; temp_base + program.temps];
        regs[n_inputs..temp_base].copy_from_slice(&consts);
        Self {
            instrs,
            regs,
            n_inputs,
            outputs,
        }
    }

    /// Number of inputs read (all input arrays, flattened in order).
    pub fn n_inputs(&self) -> usize {
        self.n_inputs
    }

    /// Number of outputs written (all output arrays, flattened in order).
    pub fn n_outputs(&self) -> usize {
        self.outputs.len()
    }

    /// Number of instructions.
    pub fn len(&self) -> usize {
        self.instrs.len()
    }

    /// Whether the tape has no instructions.
    pub fn is_empty(&self) -> bool {
        self.instrs.is_empty()
    }

    /// Evaluates the function: `input` holds the input arrays concatenated,
    /// `output` receives the output arrays concatenated. Allocates nothing.
    pub fn eval(&mut self, input: &[f64], output: &mut [f64]) -> Result<(), LengthMismatch> {
        if input.len() != self.n_inputs || output.len() != self.outputs.len() {
            return Err(LengthMismatch {
                expected_input: self.n_inputs,
                expected_output: self.outputs.len(),
                input: input.len(),
                output: output.len(),
            });
        }
        let r = &mut self.regs;
        r[..input.len()].copy_from_slice(input);
        for i in &self.instrs {
            let a = r[i.a as usize];
            let value = match i.op {
                Op::Bin(op) => {
                    let b = r[i.b as usize];
                    match op {
                        BinOp::Add => a + b,
                        BinOp::Sub => a - b,
                        BinOp::Mul => a * b,
                        BinOp::Div => a / b,
                    }
                }
                Op::Un(op) => match op {
                    UnOp::Neg => -a,
                    UnOp::Sin => a.sin(),
                    UnOp::Cos => a.cos(),
                    UnOp::Tan => a.tan(),
                    UnOp::Sqrt => a.sqrt(),
                    UnOp::Exp => a.exp(),
                    UnOp::Ln => a.ln(),
                    UnOp::Abs => a.abs(),
                    UnOp::Signum => a.signum(),
                },
                Op::SinCos => {
                    let (s, c) = a.sin_cos();
                    r[i.b as usize] = c;
                    s
                }
            };
            r[i.dst as usize] = value;
        }
        for (o, &reg) in output.iter_mut().zip(&self.outputs) {
            *o = r[reg as usize];
        }
        Ok(())
    }
}

/// The operand slots of an instruction.
fn instr_slots(instr: &Instr) -> impl Iterator<Item = Slot> {
    let (a, b) = match *instr {
        Instr::Binary { a, b, .. } => (a, Some(b)),
        Instr::Unary { a, .. } | Instr::SinCos { a, .. } => (a, None),
    };
    std::iter::once(a).chain(b)
}
