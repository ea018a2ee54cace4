//! Chains evaluated at run time through the tape interpreter, for chains
//! that exist only at run time (a configuration file given to the CLI).

use codegen::{Graph, SparsityPattern, Tape};

use crate::chain::Chain;
use crate::error::Error;
use crate::generate::{functions, N_OUTPUTS};
use crate::variant::Variant;

/// Kinematic outputs at one state, body frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Outputs {
    /// Specific force at the CRP, m/s².
    pub f_crp: [f64; 3],
    /// Specific force at the MRP, m/s².
    pub f_mrp: [f64; 3],
    /// Body rates, rad/s.
    pub omega: [f64; 3],
    /// Angular acceleration, rad/s².
    pub omega_dot: [f64; 3],
}

/// A chain compiled to tapes: the same functions as the generated code,
/// interpreted, with bit-identical results.
///
/// # Example
/// ```
/// use kinematics_gen::{Preset, TapeChain, Variant};
/// let mut chain = TapeChain::new(&Preset::Hexapod.chain(), Variant::Exact).unwrap();
/// let zero = [0.0; 6];
/// let out = chain.eval(&zero, &zero, &zero);
/// assert_eq!(out.f_crp, [0.0, 0.0, 9.81]);
/// ```
#[derive(Clone, Debug)]
pub struct TapeChain {
    chain: Chain,
    variant: Variant,
    outputs: Tape,
    y_jac: Tape,
    mrp_y_jac: Tape,
    pattern: SparsityPattern,
    mrp_pattern: SparsityPattern,
    input: Vec<f64>,
    out: Vec<f64>,
}

impl TapeChain {
    /// Derives `chain` in `variant` and compiles it.
    pub fn new(chain: &Chain, variant: Variant) -> Result<Self, Error> {
        let g = Graph::new();
        let f = functions(&g, chain, variant);
        let n = chain.dofs().len();
        let nnz = f.pattern.nnz().max(f.mrp_pattern.nnz());
        Ok(Self {
            chain: chain.clone(),
            variant,
            outputs: f.outputs.to_tape()?,
            y_jac: f.y_jac.to_tape()?,
            mrp_y_jac: f.mrp_y_jac.to_tape()?,
            pattern: f.pattern,
            mrp_pattern: f.mrp_pattern,
            input: vec![0.0; 3 * n],
            out: vec![0.0; (6 + nnz).max(N_OUTPUTS)],
        })
    }

    /// The chain.
    pub fn chain(&self) -> &Chain {
        &self.chain
    }

    /// The variant.
    pub fn variant(&self) -> Variant {
        self.variant
    }

    /// Pattern of the Jacobian of `y = [f_crp, omega]` (6 × 3·dof).
    pub fn pattern(&self) -> &SparsityPattern {
        &self.pattern
    }

    /// Pattern of the Jacobian of `[f_mrp, omega]`.
    pub fn mrp_pattern(&self) -> &SparsityPattern {
        &self.mrp_pattern
    }

    fn load(&mut self, q: &[f64], qd: &[f64], qdd: &[f64]) -> bool {
        let n = self.chain.dofs().len();
        if q.len() != n || qd.len() != n || qdd.len() != n {
            return false;
        }
        self.input[..n].copy_from_slice(q);
        self.input[n..2 * n].copy_from_slice(qd);
        self.input[2 * n..].copy_from_slice(qdd);
        true
    }

    /// All outputs at `(q, qd, qdd)`; NaN everywhere if a slice does not
    /// have one entry per DoF.
    pub fn eval(&mut self, q: &[f64], qd: &[f64], qdd: &[f64]) -> Outputs {
        let mut o = [f64::NAN; N_OUTPUTS];
        if self.load(q, qd, qdd) && self.outputs.eval(&self.input, &mut o).is_err() {
            o = [f64::NAN; N_OUTPUTS];
        }
        Outputs {
            f_crp: [o[0], o[1], o[2]],
            f_mrp: [o[3], o[4], o[5]],
            omega: [o[6], o[7], o[8]],
            omega_dot: [o[9], o[10], o[11]],
        }
    }

    fn eval_tape(
        tape: &mut Tape,
        input: &[f64],
        out: &mut [f64],
        y: &mut [f64; 6],
        jac: &mut [f64],
    ) -> bool {
        let total = 6 + jac.len();
        if tape.n_outputs() != total || tape.eval(input, &mut out[..total]).is_err() {
            return false;
        }
        y.copy_from_slice(&out[..6]);
        jac.copy_from_slice(&out[6..total]);
        true
    }

    /// Evaluates `tape` (one of the Jacobian tapes) at the state, writing
    /// NaN on a wrong-sized slice.
    fn eval_jacobian_tape(
        &mut self,
        which: JacobianTape,
        (q, qd, qdd): (&[f64], &[f64], &[f64]),
        y: &mut [f64; 6],
        jac: &mut [f64],
    ) -> bool {
        let loaded = self.load(q, qd, qdd);
        let tape = match which {
            JacobianTape::Crp => &mut self.y_jac,
            JacobianTape::Mrp => &mut self.mrp_y_jac,
        };
        let ok = loaded && Self::eval_tape(tape, &self.input, &mut self.out, y, jac);
        if !ok {
            y.fill(f64::NAN);
            jac.fill(f64::NAN);
        }
        ok
    }

    /// `y = [f_crp, omega]` and the Jacobian nonzeros (in the order of
    /// [`TapeChain::pattern`]). Returns `false` (and writes NaN) if a slice
    /// has the wrong length. Allocates nothing.
    pub fn eval_with_jacobian(
        &mut self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        y: &mut [f64; 6],
        jac: &mut [f64],
    ) -> bool {
        self.eval_jacobian_tape(JacobianTape::Crp, (q, qd, qdd), y, jac)
    }

    /// `[f_mrp, omega]` and its Jacobian nonzeros (in the order of
    /// [`TapeChain::mrp_pattern`]), as [`TapeChain::eval_with_jacobian`].
    pub fn eval_mrp_with_jacobian(
        &mut self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        y: &mut [f64; 6],
        jac: &mut [f64],
    ) -> bool {
        self.eval_jacobian_tape(JacobianTape::Mrp, (q, qd, qdd), y, jac)
    }
}

/// Which Jacobian tape to evaluate.
#[derive(Clone, Copy)]
enum JacobianTape {
    Crp,
    Mrp,
}
