//! Chains that exist only at run time (a configuration file), evaluated by
//! the tape interpreter, as [`Chain`]s.

use std::cell::RefCell;

use kinematics_gen::{Chain as ChainDef, TapeChain, Variant};

use crate::chain::{Chain, Limits};

/// A chain compiled to tapes at run time, as a [`Chain`]; it gives the same
/// results as the generated code of the same chain, bit for bit.
///
/// # Example
/// ```
/// use kinematics_gen::{Preset, Variant};
/// use mpc::{Chain, RuntimeChain};
/// let chain = RuntimeChain::new(&Preset::Hexapod.chain(), Variant::Exact).unwrap();
/// let mut y = [0.0; 6];
/// chain.eval(&[0.0; 6], &[0.0; 6], &[0.0; 6], &mut y);
/// assert_eq!(y, [0.0, 0.0, 9.81, 0.0, 0.0, 0.0]);
/// ```
#[derive(Debug)]
pub struct RuntimeChain {
    names: Vec<String>,
    name_refs: Vec<&'static str>,
    limits: Limits,
    rows: Vec<usize>,
    cols: Vec<usize>,
    /// Tapes keep registers, so evaluation needs `&mut`; a chain is used
    /// from one thread and never re-entrantly, so the borrow cannot fail.
    tape: RefCell<TapeChain>,
    mrp: Option<Box<RuntimeChain>>,
}

impl RuntimeChain {
    /// Compiles `chain` in `variant`, with its MRP outputs for
    /// [`Chain::mrp`].
    pub fn new(chain: &ChainDef, variant: Variant) -> Result<Self, kinematics_gen::Error> {
        let mut c = Self::outputs_at_crp(chain, variant)?;
        c.mrp = Some(Box::new(Self::outputs_at_crp(
            &chain.with_crp_offset([0.0; 3]),
            variant,
        )?));
        Ok(c)
    }

    fn outputs_at_crp(chain: &ChainDef, variant: Variant) -> Result<Self, kinematics_gen::Error> {
        let tape = TapeChain::new(chain, variant)?;
        let names: Vec<String> = chain.dofs().iter().map(|d| d.name.clone()).collect();
        // DoF names live as long as the process: a chain is built once.
        let name_refs = names
            .iter()
            .map(|n| &*Box::leak(n.clone().into_boxed_str()))
            .collect();
        let d = chain.dofs();
        let get =
            |f: fn(&kinematics_gen::DofLimits) -> f64| d.iter().map(|d| f(&d.limits)).collect();
        Ok(Self {
            limits: Limits {
                q_min: get(|l| l.position.min),
                q_max: get(|l| l.position.max),
                qd_min: get(|l| l.velocity.min),
                qd_max: get(|l| l.velocity.max),
                qdd_min: get(|l| l.acceleration.min),
                qdd_max: get(|l| l.acceleration.max),
            },
            rows: tape.pattern().row_idx().to_vec(),
            cols: tape.pattern().col_idx(),
            names,
            name_refs,
            tape: RefCell::new(tape),
            mrp: None,
        })
    }

    /// DoF names.
    pub fn names(&self) -> &[String] {
        &self.names
    }
}

impl Chain for RuntimeChain {
    fn dof(&self) -> usize {
        self.names.len()
    }
    fn dof_names(&self) -> &[&str] {
        &self.name_refs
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
    fn mrp(&self) -> Option<&dyn Chain> {
        self.mrp.as_deref().map(|c| c as &dyn Chain)
    }
}
