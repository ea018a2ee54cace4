//! The functions of a chain: what is emitted as Rust (`generate.rs`,
//! feature `emit`) and what is compiled to tapes (`tape_chain.rs`).

use codegen::{Function, Graph, JacobianMode, SparsityPattern};

use crate::chain::ChainDef;
use crate::derive::{derive, derive_legs, Symbols};
use crate::variant::Variant;

/// Number of values written by the `eval_outputs` function:
/// `f_crp`, `f_mrp`, `omega`, `omega_dot`.
pub(crate) const N_OUTPUTS: usize = 12;

/// The functions of one chain in one variant over one graph.
pub(crate) struct Functions<'g> {
    /// `(q, qd, qdd) -> out[12]`.
    pub(crate) outputs: Function<'g>,
    /// `(q, qd, qdd) -> y[6]` (emitted only: a tape takes `y_jac`).
    #[cfg(feature = "emit")]
    pub(crate) y: Function<'g>,
    /// `(q, qd, qdd) -> y[6], jac[nnz]`.
    pub(crate) y_jac: Function<'g>,
    /// Pattern of `jac`: 6 rows, `3·dof` columns.
    pub(crate) pattern: SparsityPattern,
    /// `(q, qd, qdd) -> y_mrp[6], jac[nnz]` for `[f_mrp, omega]`.
    pub(crate) mrp_y_jac: Function<'g>,
    /// Pattern of the MRP Jacobian.
    pub(crate) mrp_pattern: SparsityPattern,
    /// `q -> p[3], r_ib[9]` (row-major; emitted only).
    #[cfg(feature = "emit")]
    pub(crate) pose: Function<'g>,
}

/// Derives `chain` in `variant` and defines its functions over `g`.
pub(crate) fn functions<'g>(g: &'g Graph, chain: &ChainDef, variant: Variant) -> Functions<'g> {
    let s = Symbols::new(g, chain.dofs().len());
    let k = derive(g, chain, variant, &s);
    let state = |f: Function<'g>| f.input("q", &s.q).input("qd", &s.qd).input("qdd", &s.qdd);
    let all = s.all();
    let y = k.y();
    let y_mrp = k.y_mrp();
    let jac = g.jacobian(&y, &all, JacobianMode::Auto);
    let mrp_jac = g.jacobian(&y_mrp, &all, JacobianMode::Auto);
    let outputs: Vec<_> = [k.f_crp, k.f_mrp, k.omega, k.omega_dot].concat();
    #[cfg(feature = "emit")]
    let r: Vec<_> = k.r_ib.concat();
    Functions {
        outputs: state(Function::new(g, "eval_outputs"))
            .doc(" `[f_crp, f_mrp, omega, omega_dot]` (body frame) at state `(q, qd, qdd)`.")
            .output("out", &outputs),
        #[cfg(feature = "emit")]
        y: state(Function::new(g, "eval_y"))
            .doc(" Cueing outputs `y = [f_crp, omega]` (body frame).")
            .output("y", &y),
        y_jac: state(Function::new(g, "eval_with_jacobian"))
            .doc(" `y = [f_crp, omega]` and the nonzeros of `∂y/∂[q, qd, qdd]` in the order of `JAC_ROW_IDX`/`JAC_COLS` (CSC).")
            .output("y", &y)
            .output("jac", jac.values()),
        pattern: jac.pattern().clone(),
        mrp_y_jac: state(Function::new(g, "eval_mrp_with_jacobian"))
            .doc(" MRP outputs `[f_mrp, omega]` and the nonzeros of their Jacobian in the order of `MRP_JAC_ROW_IDX`/`MRP_JAC_COLS`.")
            .output("y", &y_mrp)
            .output("jac", mrp_jac.values()),
        mrp_pattern: mrp_jac.pattern().clone(),
        #[cfg(feature = "emit")]
        pose: Function::new(g, "pose")
            .doc(" MRP position `p` (inertial frame) and `r_ib` (body to inertial, row-major) at `q`.")
            .input("q", &s.q)
            .output("p", &k.position)
            .output("r_ib", &r),
    }
}

/// The leg functions of a chain with a hexapod geometry.
pub(crate) struct LegFunctions<'g> {
    /// `q -> length[6]`.
    pub(crate) lengths: Function<'g>,
    /// `(q, qd, qdd) -> length[6], velocity[6], acceleration[6], jac[nnz]`.
    pub(crate) eval: Function<'g>,
    /// Pattern of `jac = ∂l/∂q`: 6 rows, `dof` columns.
    pub(crate) pattern: SparsityPattern,
}

/// The leg functions of `chain` over `g`, or `None` without a hexapod
/// geometry. They do not depend on the variant; built in a graph of their
/// own, they are the same code in every variant.
pub(crate) fn leg_functions<'g>(g: &'g Graph, chain: &ChainDef) -> Option<LegFunctions<'g>> {
    let s = Symbols::new(g, chain.dofs().len());
    let legs = derive_legs(g, chain, &s)?;
    let jac = g.jacobian(&legs.length, &s.q, JacobianMode::Auto);
    Some(LegFunctions {
        lengths: Function::new(g, "leg_lengths")
            .doc(" Leg lengths `l` (m) at `q`: leg `i` joins `BASE_JOINTS[i]` to `PLATFORM_JOINTS[i]`.")
            .input("q", &s.q)
            .output("length", &legs.length),
        eval: Function::new(g, "eval_legs")
            .doc(" Leg lengths `l`, velocities `l̇ = J q̇`, accelerations `l̈ = J q̈ + J̇ q̇` and the nonzeros of `J = ∂l/∂q` in the order of `LEG_JAC_ROW_IDX`/`LEG_JAC_COLS` (CSC).")
            .input("q", &s.q)
            .input("qd", &s.qd)
            .input("qdd", &s.qdd)
            .output("length", &legs.length)
            .output("velocity", &legs.velocity)
            .output("acceleration", &legs.acceleration)
            .output("jac", jac.values()),
        pattern: jac.pattern().clone(),
    })
}
