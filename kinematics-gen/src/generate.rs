//! The functions generated for a chain, as Rust tokens or as tapes.

use codegen::{f64_tokens, Function, Graph, JacobianMode, SparsityPattern};
use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};

use crate::chain::Chain;
use crate::derive::{derive, Symbols};
use crate::error::Error;
use crate::stage::DofKind;
use crate::variant::Variant;

/// Number of values written by the `eval_outputs` function:
/// `f_crp`, `f_mrp`, `omega`, `omega_dot`.
pub(crate) const N_OUTPUTS: usize = 12;

/// The functions of one chain in one variant over one graph.
pub(crate) struct Functions<'g> {
    /// `(q, qd, qdd) -> out[12]`.
    pub(crate) outputs: Function<'g>,
    /// `(q, qd, qdd) -> y[6]`.
    pub(crate) y: Function<'g>,
    /// `(q, qd, qdd) -> y[6], jac[nnz]`.
    pub(crate) y_jac: Function<'g>,
    /// Pattern of `jac`: 6 rows, `3·dof` columns.
    pub(crate) pattern: SparsityPattern,
    /// `(q, qd, qdd) -> y_mrp[6], jac[nnz]` for `[f_mrp, omega]`.
    pub(crate) mrp_y_jac: Function<'g>,
    /// Pattern of the MRP Jacobian.
    pub(crate) mrp_pattern: SparsityPattern,
    /// `q -> p[3], r_ib[9]` (row-major).
    pub(crate) pose: Function<'g>,
}

/// Derives `chain` in `variant` and defines its functions over `g`.
pub(crate) fn functions<'g>(g: &'g Graph, chain: &Chain, variant: Variant) -> Functions<'g> {
    let s = Symbols::new(g, chain.dofs().len());
    let k = derive(g, chain, variant, &s);
    let state = |f: Function<'g>| f.input("q", &s.q).input("qd", &s.qd).input("qdd", &s.qdd);
    let all = s.all();
    let y = k.y();
    let y_mrp = k.y_mrp();
    let jac = g.jacobian(&y, &all, JacobianMode::Auto);
    let mrp_jac = g.jacobian(&y_mrp, &all, JacobianMode::Auto);
    let outputs: Vec<_> = [k.f_crp, k.f_mrp, k.omega, k.omega_dot].concat();
    let r: Vec<_> = k.r_ib.concat();
    Functions {
        outputs: state(Function::new(g, "eval_outputs"))
            .doc(" `[f_crp, f_mrp, omega, omega_dot]` (body frame) at state `(q, qd, qdd)`.")
            .output("out", &outputs),
        y: state(Function::new(g, "eval_y"))
            .doc(" Cueing outputs `y = [f_crp, omega]` (body frame).")
            .output("y", &y),
        y_jac: state(Function::new(g, "eval_with_jacobian"))
            .doc(" `y = [f_crp, omega]` and the nonzeros of `∂y/∂[q, qd, qdd]` in the order of `JAC_ROWS`/`JAC_COLS` (CSC).")
            .output("y", &y)
            .output("jac", jac.values()),
        pattern: jac.pattern().clone(),
        mrp_y_jac: state(Function::new(g, "eval_mrp_with_jacobian"))
            .doc(" MRP outputs `[f_mrp, omega]` and the nonzeros of their Jacobian in the order of `MRP_JAC_ROWS`/`MRP_JAC_COLS`.")
            .output("y", &y_mrp)
            .output("jac", mrp_jac.values()),
        mrp_pattern: mrp_jac.pattern().clone(),
        pose: Function::new(g, "pose")
            .doc(" MRP position `p` (inertial frame) and `r_ib` (body to inertial, row-major) at `q`.")
            .input("q", &s.q)
            .output("p", &k.position)
            .output("r_ib", &r),
    }
}

fn f64_array(values: impl IntoIterator<Item = f64>) -> TokenStream {
    let items = values.into_iter().map(f64_tokens);
    quote!([#(#items),*])
}

/// The items of the generated module of `chain` in `variant` (without the
/// enclosing `mod`).
pub(crate) fn module_tokens(chain: &Chain, variant: Variant) -> Result<TokenStream, Error> {
    let g = Graph::new();
    let f = functions(&g, chain, variant);
    let dofs = chain.dofs();
    let n = Literal::usize_unsuffixed(dofs.len());
    let names = dofs.iter().map(|d| d.name.as_str());
    let rotational = dofs.iter().map(|d| d.kind == DofKind::Rotational);
    let lim =
        |get: fn(&crate::chain::DofLimits) -> f64| f64_array(dofs.iter().map(|d| get(&d.limits)));
    let (q_min, q_max) = (lim(|l| l.position.min), lim(|l| l.position.max));
    let (qd_min, qd_max) = (lim(|l| l.velocity.min), lim(|l| l.velocity.max));
    let (qdd_min, qdd_max) = (lim(|l| l.acceleration.min), lim(|l| l.acceleration.max));
    let crp = f64_array(chain.crp_offset());
    let gravity = f64_tokens(chain.gravity());
    let chain_name = chain.name();
    let variant_name = variant.name();
    let jac_consts = f.pattern.to_tokens("JAC");
    let mrp_consts = f.mrp_pattern.to_tokens("MRP_JAC");
    let fns = [&f.outputs, &f.y, &f.y_jac, &f.mrp_y_jac, &f.pose]
        .into_iter()
        .map(Function::to_tokens)
        .collect::<Result<Vec<_>, _>>()?;
    Ok(quote! {
        /// Chain name.
        pub const NAME: &str = #chain_name;
        /// Kinematic variant.
        pub const VARIANT: &str = #variant_name;
        /// Number of degrees of freedom.
        pub const DOF: usize = #n;
        /// DoF names, in the order of `q`.
        pub const DOF_NAMES: [&str; DOF] = [#(#names),*];
        /// Whether each DoF is a rotation (rad) rather than a translation (m).
        pub const ROTATIONAL: [bool; DOF] = [#(#rotational),*];
        /// Lower position limits (m or rad).
        pub const Q_MIN: [f64; DOF] = #q_min;
        /// Upper position limits (m or rad).
        pub const Q_MAX: [f64; DOF] = #q_max;
        /// Lower velocity limits (m/s or rad/s).
        pub const QD_MIN: [f64; DOF] = #qd_min;
        /// Upper velocity limits (m/s or rad/s).
        pub const QD_MAX: [f64; DOF] = #qd_max;
        /// Lower acceleration limits (m/s² or rad/s²).
        pub const QDD_MIN: [f64; DOF] = #qdd_min;
        /// Upper acceleration limits (m/s² or rad/s²).
        pub const QDD_MAX: [f64; DOF] = #qdd_max;
        /// Offset from MRP to CRP in the body frame, m.
        pub const CRP_OFFSET: [f64; 3] = #crp;
        /// Gravitational acceleration, m/s².
        pub const GRAVITY: f64 = #gravity;
        #jac_consts
        #mrp_consts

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

        /// Evaluates all kinematic outputs at state `(q, qd, qdd)`.
        #[inline]
        pub fn eval(q: &[f64; DOF], qd: &[f64; DOF], qdd: &[f64; DOF]) -> Outputs {
            let mut o = [0.0; 12];
            eval_outputs(q, qd, qdd, &mut o);
            Outputs {
                f_crp: [o[0], o[1], o[2]],
                f_mrp: [o[3], o[4], o[5]],
                omega: [o[6], o[7], o[8]],
                omega_dot: [o[9], o[10], o[11]],
            }
        }

        #(#fns)*
    })
}

/// The generated Rust source of `chain` in `variant`: a formatted file of
/// constants (DoF names, limits, Jacobian patterns) and functions.
///
/// # Example
/// ```
/// use kinematics_gen::{generate_source, Preset, Variant};
/// let src = generate_source(&Preset::Hexapod.chain(), Variant::Exact).unwrap();
/// assert!(src.contains("pub fn eval_with_jacobian("));
/// assert!(src.contains(r#"pub const DOF_NAMES: [&str; DOF] = ["x_h", "y_h", "z_h", "phi", "theta", "psi"];"#));
/// ```
pub fn generate_source(chain: &Chain, variant: Variant) -> Result<String, Error> {
    Ok(codegen::format_file(module_tokens(chain, variant)?)?)
}

/// Rust module name of a chain (`sapphire-space` → `sapphire_space`).
pub(crate) fn module_ident(name: &str) -> proc_macro2::Ident {
    let mut s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '_'
            }
        })
        .collect();
    if s.is_empty() || s.starts_with(|c: char| c.is_ascii_digit()) {
        s.insert(0, '_');
    }
    format_ident!("{}", s)
}
