//! The preset chains generated at build time (`build.rs`), wrapped as
//! [`Chain`]s.

use kinematics_gen::{Outputs, Preset, Variant};

use crate::chain::{Chain, Limits};

/// The generated modules: `presets::sapphire_space::exact::eval_with_jacobian`
/// and so on, one module per preset and variant.
pub mod presets {
    include!(concat!(env!("OUT_DIR"), "/presets.rs"));
}

type EvalY = fn(&[f64], &[f64], &[f64], &mut [f64; 6]);
type EvalJac = fn(&[f64], &[f64], &[f64], &mut [f64; 6], &mut [f64]);
type EvalAll = fn(&[f64], &[f64], &[f64]) -> Option<Outputs>;

/// Outputs of one generated function: `[f, omega]` and their Jacobian.
#[derive(Clone, Debug)]
pub struct GeneratedOutputs {
    rows: &'static [usize],
    cols: &'static [usize],
    eval_y: EvalY,
    eval_jac: EvalJac,
}

/// A generated preset chain in one variant, as a [`Chain`].
///
/// # Example
/// ```
/// use kinematics_gen::{Preset, Variant};
/// use mpc::{Chain, GeneratedChain};
/// let chain = GeneratedChain::new(Preset::SapphireSpace, Variant::Exact);
/// let mut y = [0.0; 6];
/// chain.eval(&[0.0; 9], &[0.0; 9], &[0.0; 9], &mut y);
/// assert_eq!(y, [0.0, 0.0, 9.81, 0.0, 0.0, 0.0]);
/// ```
#[derive(Clone, Debug)]
pub struct GeneratedChain {
    preset: Preset,
    variant: Variant,
    names: &'static [&'static str],
    limits: Limits,
    outputs: GeneratedOutputs,
    /// The same chain with outputs at the MRP (`None` on that chain itself).
    mrp: Option<Box<GeneratedChain>>,
    all: EvalAll,
}

/// Converts slices to the arrays the generated functions take, or writes NaN
/// if a length is wrong.
macro_rules! adapt {
    ($m:path) => {{
        use $m as m;
        fn y(q: &[f64], qd: &[f64], qdd: &[f64], out: &mut [f64; 6]) {
            match (q.try_into(), qd.try_into(), qdd.try_into()) {
                (Ok(q), Ok(qd), Ok(qdd)) => m::eval_y(q, qd, qdd, out),
                _ => out.fill(f64::NAN),
            }
        }
        fn jac(q: &[f64], qd: &[f64], qdd: &[f64], out: &mut [f64; 6], j: &mut [f64]) {
            match (q.try_into(), qd.try_into(), qdd.try_into(), j.try_into()) {
                (Ok(q), Ok(qd), Ok(qdd), Ok(j)) => m::eval_with_jacobian(q, qd, qdd, out, j),
                _ => {
                    out.fill(f64::NAN);
                    j.fill(f64::NAN);
                }
            }
        }
        fn all(q: &[f64], qd: &[f64], qdd: &[f64]) -> Option<Outputs> {
            match (q.try_into(), qd.try_into(), qdd.try_into()) {
                (Ok(q), Ok(qd), Ok(qdd)) => {
                    let o = m::eval(q, qd, qdd);
                    Some(Outputs {
                        f_crp: o.f_crp,
                        f_mrp: o.f_mrp,
                        omega: o.omega,
                        omega_dot: o.omega_dot,
                    })
                }
                _ => None,
            }
        }
        fn mrp_y(q: &[f64], qd: &[f64], qdd: &[f64], out: &mut [f64; 6]) {
            let mut j = [0.0; m::MRP_JAC_NNZ];
            mrp_jac(q, qd, qdd, out, &mut j);
        }
        fn mrp_jac(q: &[f64], qd: &[f64], qdd: &[f64], out: &mut [f64; 6], j: &mut [f64]) {
            match (q.try_into(), qd.try_into(), qdd.try_into(), j.try_into()) {
                (Ok(q), Ok(qd), Ok(qdd), Ok(j)) => m::eval_mrp_with_jacobian(q, qd, qdd, out, j),
                _ => {
                    out.fill(f64::NAN);
                    j.fill(f64::NAN);
                }
            }
        }
        let limits = Limits {
            q_min: m::Q_MIN.to_vec(),
            q_max: m::Q_MAX.to_vec(),
            qd_min: m::QD_MIN.to_vec(),
            qd_max: m::QD_MAX.to_vec(),
            qdd_min: m::QDD_MIN.to_vec(),
            qdd_max: m::QDD_MAX.to_vec(),
        };
        let crp = GeneratedOutputs {
            rows: &m::JAC_ROWS,
            cols: &m::JAC_COLS,
            eval_y: y,
            eval_jac: jac,
        };
        let mrp = GeneratedOutputs {
            rows: &m::MRP_JAC_ROWS,
            cols: &m::MRP_JAC_COLS,
            eval_y: mrp_y,
            eval_jac: mrp_jac,
        };
        (&m::DOF_NAMES[..], limits, crp, mrp, all as EvalAll)
    }};
}

impl GeneratedChain {
    /// The generated code of `preset` in `variant`.
    pub fn new(preset: Preset, variant: Variant) -> Self {
        use presets::*;
        let (names, limits, crp, mrp, all) = match (preset, variant) {
            (Preset::Hexapod, Variant::Exact) => adapt!(hexapod::exact),
            (Preset::Hexapod, Variant::Paper) => adapt!(hexapod::paper),
            (Preset::Hexapod, Variant::SmallAngle) => adapt!(hexapod::small_angle),
            (Preset::RubySpace, Variant::Exact) => adapt!(ruby_space::exact),
            (Preset::RubySpace, Variant::Paper) => adapt!(ruby_space::paper),
            (Preset::RubySpace, Variant::SmallAngle) => adapt!(ruby_space::small_angle),
            (Preset::SapphireSpace, Variant::Exact) => adapt!(sapphire_space::exact),
            (Preset::SapphireSpace, Variant::Paper) => adapt!(sapphire_space::paper),
            (Preset::SapphireSpace, Variant::SmallAngle) => adapt!(sapphire_space::small_angle),
        };
        let at_mrp = Self {
            preset,
            variant,
            names,
            limits: limits.clone(),
            outputs: mrp,
            mrp: None,
            all,
        };
        Self {
            outputs: crp,
            mrp: Some(Box::new(at_mrp.clone())),
            ..at_mrp
        }
    }

    /// All kinematic outputs (`f_crp`, `f_mrp`, `omega`, `omega_dot`), or
    /// `None` if a slice does not have one entry per DoF.
    pub fn outputs(&self, q: &[f64], qd: &[f64], qdd: &[f64]) -> Option<Outputs> {
        (self.all)(q, qd, qdd)
    }

    /// The preset.
    pub fn preset(&self) -> Preset {
        self.preset
    }

    /// The variant.
    pub fn variant(&self) -> Variant {
        self.variant
    }
}

impl Chain for GeneratedChain {
    fn dof(&self) -> usize {
        self.names.len()
    }
    fn dof_names(&self) -> &[&str] {
        self.names
    }
    fn limits(&self) -> &Limits {
        &self.limits
    }
    fn jacobian_rows(&self) -> &[usize] {
        self.outputs.rows
    }
    fn jacobian_cols(&self) -> &[usize] {
        self.outputs.cols
    }
    fn eval(&self, q: &[f64], qd: &[f64], qdd: &[f64], y: &mut [f64; 6]) {
        (self.outputs.eval_y)(q, qd, qdd, y)
    }
    fn eval_with_jacobian(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        y: &mut [f64; 6],
        jac: &mut [f64],
    ) {
        (self.outputs.eval_jac)(q, qd, qdd, y, jac)
    }
    fn mrp(&self) -> Option<&dyn Chain> {
        self.mrp.as_deref().map(|c| c as &dyn Chain)
    }
}
