//! Chains evaluated at run time through the tape interpreter, for chains
//! that exist only at run time (a configuration file given to the CLI).

use codegen::{Graph, SparsityPattern, Tape};
use cuegen_runtime::{LegOutputs, Outputs};

use crate::chain::ChainDef;
use crate::error::Error;
use crate::functions::{functions, leg_functions, N_OUTPUTS};
use crate::variant::Variant;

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
    chain: ChainDef,
    variant: Variant,
    outputs: Tape,
    y_jac: Tape,
    mrp_y_jac: Tape,
    pattern: SparsityPattern,
    mrp_pattern: SparsityPattern,
    legs: Option<LegTapes>,
    input: Vec<f64>,
    out: Vec<f64>,
}

/// The leg functions of a chain with a hexapod geometry, as tapes.
#[derive(Clone, Debug)]
struct LegTapes {
    lengths: Tape,
    eval: Tape,
    pattern: SparsityPattern,
}

impl TapeChain {
    /// Derives `chain` in `variant` and compiles it.
    pub fn new(chain: &ChainDef, variant: Variant) -> Result<Self, Error> {
        let g = Graph::new();
        let f = functions(&g, chain, variant);
        let n = chain.dofs().len();
        let nnz = f.pattern.nnz().max(f.mrp_pattern.nnz());
        let lg = Graph::new();
        let legs = leg_functions(&lg, chain)
            .map(|l| -> Result<_, Error> {
                Ok(LegTapes {
                    lengths: l.lengths.to_tape()?,
                    eval: l.eval.to_tape()?,
                    pattern: l.pattern,
                })
            })
            .transpose()?;
        let leg_outputs = legs.as_ref().map_or(0, |l| 18 + l.pattern.nnz());
        Ok(Self {
            chain: chain.clone(),
            variant,
            outputs: f.outputs.to_tape()?,
            y_jac: f.y_jac.to_tape()?,
            mrp_y_jac: f.mrp_y_jac.to_tape()?,
            pattern: f.pattern,
            mrp_pattern: f.mrp_pattern,
            legs,
            input: vec![0.0; 3 * n],
            out: vec![0.0; (6 + nnz).max(N_OUTPUTS).max(leg_outputs)],
        })
    }

    /// The chain.
    pub fn chain(&self) -> &ChainDef {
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

    /// Pattern of the leg Jacobian `∂l/∂q` (6 × dof), if the chain has a
    /// hexapod geometry.
    pub fn leg_pattern(&self) -> Option<&SparsityPattern> {
        self.legs.as_ref().map(|l| &l.pattern)
    }

    /// The leg lengths at `q`. Returns `false` (and writes NaN) if the
    /// chain has no hexapod geometry or `q` has the wrong length. Allocates
    /// nothing.
    pub fn leg_lengths(&mut self, q: &[f64], length: &mut [f64; 6]) -> bool {
        let ok = match &mut self.legs {
            Some(l) if q.len() == self.chain.dofs().len() => l.lengths.eval(q, length).is_ok(),
            _ => false,
        };
        if !ok {
            length.fill(f64::NAN);
        }
        ok
    }

    /// Leg lengths, velocities, accelerations and the nonzeros of `∂l/∂q`
    /// (in the order of [`TapeChain::leg_pattern`]), as the generated
    /// `eval_legs`. Returns `false` (and writes NaN) if the chain has no
    /// hexapod geometry or a slice has the wrong length. Allocates nothing.
    pub fn eval_legs(
        &mut self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        legs: &mut LegOutputs,
        jac: &mut [f64],
    ) -> bool {
        let loaded = self.load(q, qd, qdd);
        let ok = match &mut self.legs {
            Some(l) if loaded && jac.len() == l.pattern.nnz() => {
                let out = &mut self.out[..18 + jac.len()];
                let ok = l.eval.eval(&self.input, out).is_ok();
                legs.length.copy_from_slice(&out[..6]);
                legs.velocity.copy_from_slice(&out[6..12]);
                legs.acceleration.copy_from_slice(&out[12..18]);
                jac.copy_from_slice(&out[18..]);
                ok
            }
            _ => false,
        };
        if !ok {
            let nan = [f64::NAN; 6];
            *legs = LegOutputs {
                length: nan,
                velocity: nan,
                acceleration: nan,
            };
            jac.fill(f64::NAN);
        }
        ok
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
        Outputs::from_array(o)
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
