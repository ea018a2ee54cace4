//! Chains that exist only at run time (a configuration file), evaluated by
//! the tape interpreter, as [`Chain`]s: the adapter of [`TapeChain`] to the
//! chain trait of `cuegen-runtime` that the MPC takes.

use std::cell::RefCell;

use cuegen_runtime::{Chain, HexapodLimits, LegLimits, LegOutputs, Legs, Limits, Outputs};

use crate::chain::ChainDef;
use crate::error::Error;
use crate::tape_chain::TapeChain;
use crate::variant::Variant;

type NameRefs<'a> = Vec<&'a str>;

self_cell::self_cell!(
    /// The DoF names, owned, and borrowed as the `&[&str]` of
    /// [`Chain::dof_names`].
    struct DofNames {
        owner: Vec<String>,
        #[covariant]
        dependent: NameRefs,
    }
    impl {Debug}
);

/// A chain compiled to tapes at run time, as a [`Chain`]; it gives the same
/// results as the generated code of the same chain, bit for bit, and with a
/// hexapod geometry it is also the chain's [`Legs`] ([`Chain::legs`]). It
/// is `Send` (a pipelined MPC, `mpc::Pipelined`, can own it) but not `Sync`: clone
/// it for another thread.
///
/// # Example
/// ```
/// use cuegen_runtime::Chain;
/// use kinematics_gen::{Preset, RuntimeChain, Variant};
/// let chain = RuntimeChain::new(&Preset::Hexapod.chain(), Variant::Exact).unwrap();
/// let mut y = [0.0; 6];
/// chain.eval(&[0.0; 6], &[0.0; 6], &[0.0; 6], &mut y);
/// assert_eq!(y, [0.0, 0.0, 9.81, 0.0, 0.0, 0.0]);
/// assert_eq!(chain.dof_names(), ["x_h", "y_h", "z_h", "phi", "theta", "psi"]);
/// ```
#[derive(Debug)]
pub struct RuntimeChain {
    names: DofNames,
    limits: Limits,
    rows: Vec<usize>,
    cols: Vec<usize>,
    /// Limits and pattern `(rows, cols)` of the legs, with a hexapod
    /// geometry.
    legs: Option<(LegLimits, Vec<usize>, Vec<usize>)>,
    /// What bounds the hexapod's positions.
    hexapod_limits: HexapodLimits,
    /// Tapes keep registers, so evaluation needs `&mut`; a chain is used
    /// from one thread and never re-entrantly, so the borrow cannot fail.
    tape: RefCell<TapeChain>,
    mrp: Option<Box<RuntimeChain>>,
}

impl RuntimeChain {
    /// Compiles `chain` in `variant`, with its MRP outputs for
    /// [`Chain::mrp`].
    pub fn new(chain: &ChainDef, variant: Variant) -> Result<Self, Error> {
        let mut c = Self::outputs_at_crp(chain, variant)?;
        c.mrp = Some(Box::new(Self::outputs_at_crp(
            &chain.with_crp_offset([0.0; 3]),
            variant,
        )?));
        Ok(c)
    }

    fn outputs_at_crp(chain: &ChainDef, variant: Variant) -> Result<Self, Error> {
        let tape = TapeChain::new(chain, variant)?;
        let d = chain.dofs();
        let names = d.iter().map(|d| d.name.clone()).collect();
        Ok(Self {
            names: dof_names(names),
            limits: chain.limits(),
            rows: tape.pattern().row_idx().to_vec(),
            cols: tape.pattern().col_idx(),
            legs: chain
                .hexapod_geometry()
                .zip(tape.leg_pattern())
                .map(|(g, p)| {
                    let limits = LegLimits {
                        length_min: g.leg_length.min,
                        length_max: g.leg_length.max,
                        velocity_max: g.leg_velocity,
                        acceleration_max: g.leg_acceleration,
                    };
                    (limits, p.row_idx().to_vec(), p.col_idx())
                }),
            hexapod_limits: chain.hexapod_limits(),
            tape: RefCell::new(tape),
            mrp: None,
        })
    }

    /// DoF names.
    pub fn names(&self) -> &[String] {
        self.names.borrow_owner()
    }
}

fn dof_names(names: Vec<String>) -> DofNames {
    DofNames::new(names, |names| names.iter().map(String::as_str).collect())
}

/// A copy with its own tape registers (so each thread can have one).
impl Clone for RuntimeChain {
    fn clone(&self) -> Self {
        RuntimeChain {
            names: dof_names(self.names().to_vec()),
            limits: self.limits.clone(),
            rows: self.rows.clone(),
            cols: self.cols.clone(),
            legs: self.legs.clone(),
            hexapod_limits: self.hexapod_limits,
            tape: RefCell::new(self.tape.borrow().clone()),
            mrp: self.mrp.clone(),
        }
    }
}

impl Chain for RuntimeChain {
    fn dof(&self) -> usize {
        self.names().len()
    }
    fn dof_names(&self) -> &[&str] {
        self.names.borrow_dependent()
    }
    fn limits(&self) -> &Limits {
        &self.limits
    }
    fn jacobian_rows(&self) -> &[usize] {
        &self.rows
    }
    fn jacobian_cols(&self) -> &[usize] {
        &self.cols
    }
    fn eval(&self, q: &[f64], qd: &[f64], qdd: &[f64], y: &mut [f64; 6]) {
        let o = self.tape.borrow_mut().eval(q, qd, qdd);
        y[..3].copy_from_slice(&o.f_crp);
        y[3..].copy_from_slice(&o.omega);
    }
    fn eval_with_jacobian(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        y: &mut [f64; 6],
        jac: &mut [f64],
    ) {
        self.tape
            .borrow_mut()
            .eval_with_jacobian(q, qd, qdd, y, jac);
    }
    fn outputs(&self, q: &[f64], qd: &[f64], qdd: &[f64]) -> Option<Outputs> {
        Some(self.tape.borrow_mut().eval(q, qd, qdd))
    }
    fn mrp(&self) -> Option<&dyn Chain> {
        self.mrp.as_deref().map(|c| c as &dyn Chain)
    }
    fn legs(&self) -> Option<&dyn Legs> {
        self.legs.is_some().then_some(self as &dyn Legs)
    }
}

/// Leg limits of a chain without a hexapod geometry.
const NO_LEGS: LegLimits = LegLimits {
    length_min: f64::NAN,
    length_max: f64::NAN,
    velocity_max: f64::NAN,
    acceleration_max: f64::NAN,
};

/// The legs through the tapes (what [`Chain::legs`] returns). Without a
/// hexapod geometry, where `legs()` is `None`, the limits are NaN, the
/// pattern is empty and evaluation writes NaN.
impl Legs for RuntimeChain {
    fn leg_limits(&self) -> &LegLimits {
        self.legs.as_ref().map_or(&NO_LEGS, |l| &l.0)
    }
    fn leg_jacobian_rows(&self) -> &[usize] {
        self.legs.as_ref().map_or(&[], |l| &l.1)
    }
    fn leg_jacobian_cols(&self) -> &[usize] {
        self.legs.as_ref().map_or(&[], |l| &l.2)
    }
    fn hexapod_limits(&self) -> HexapodLimits {
        self.hexapod_limits
    }
    fn leg_lengths(&self, q: &[f64], length: &mut [f64; 6]) {
        self.tape.borrow_mut().leg_lengths(q, length);
    }
    fn eval_legs(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        legs: &mut LegOutputs,
        jac: &mut [f64],
    ) {
        self.tape.borrow_mut().eval_legs(q, qd, qdd, legs, jac);
    }
}
