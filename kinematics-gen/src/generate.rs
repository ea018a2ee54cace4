//! The functions generated for a chain, as Rust tokens or as tapes.

use codegen::{f64_tokens, Function, Graph, JacobianMode, SparsityPattern};
use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};

use crate::chain::ChainDef;
use crate::derive::{derive, derive_legs, Symbols};
use crate::error::Error;
use crate::legs::HexapodGeometry;
use crate::stage::DofKind;
use crate::variant::Variant;
use cuegen_runtime::HexapodLimits;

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
    let r: Vec<_> = k.r_ib.concat();
    Functions {
        outputs: state(Function::new(g, "eval_outputs"))
            .doc(" `[f_crp, f_mrp, omega, omega_dot]` (body frame) at state `(q, qd, qdd)`.")
            .output("out", &outputs),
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

fn f64_array(values: impl IntoIterator<Item = f64>) -> TokenStream {
    let items = values.into_iter().map(f64_tokens);
    quote!([#(#items),*])
}

/// The items of the generated module of `chain` in `variant` (without the
/// enclosing `mod`).
pub(crate) fn module_tokens(chain: &ChainDef, variant: Variant) -> Result<TokenStream, Error> {
    let g = Graph::new();
    let f = functions(&g, chain, variant);
    let dofs = chain.dofs();
    let n = Literal::usize_unsuffixed(dofs.len());
    let names = dofs.iter().map(|d| d.name.as_str());
    let rotational = dofs.iter().map(|d| d.kind == DofKind::Rotational);
    let limits = chain.limits();
    let lim = |values: &[f64]| f64_array(values.iter().copied());
    let (q_min, q_max) = (lim(&limits.q_min), lim(&limits.q_max));
    let (qd_min, qd_max) = (lim(&limits.qd_min), lim(&limits.qd_max));
    let (qdd_min, qdd_max) = (lim(&limits.qdd_min), lim(&limits.qdd_max));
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
    let lg = Graph::new();
    let legs = match (leg_functions(&lg, chain), chain.hexapod_geometry()) {
        (Some(l), Some(geometry)) => Some(leg_tokens(&l, geometry, chain.hexapod_limits())?),
        _ => None,
    };
    let chains = chain_impls(legs.is_some());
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

        /// Evaluates all kinematic outputs at state `(q, qd, qdd)`.
        #[inline]
        pub fn eval(q: &[f64; DOF], qd: &[f64; DOF], qdd: &[f64; DOF]) -> ::cuegen_runtime::Outputs {
            let mut o = [0.0; 12];
            eval_outputs(q, qd, qdd, &mut o);
            ::cuegen_runtime::Outputs::from_array(o)
        }

        #(#fns)*

        #legs

        #chains
    })
}

/// The constants and functions of the legs.
fn leg_tokens(
    l: &LegFunctions<'_>,
    geometry: &HexapodGeometry,
    hexapod_limits: HexapodLimits,
) -> Result<TokenStream, Error> {
    let points = |joints: &[[f64; 3]; 6]| {
        let rows = joints.iter().map(|p| f64_array(*p));
        quote!([#(#rows),*])
    };
    let (base, platform) = (
        points(&geometry.base_joints),
        points(&geometry.platform_joints),
    );
    let height = f64_tokens(geometry.neutral_height);
    let (min, max) = (
        f64_tokens(geometry.leg_length.min),
        f64_tokens(geometry.leg_length.max),
    );
    let velocity = f64_tokens(geometry.leg_velocity);
    let acceleration = f64_tokens(geometry.leg_acceleration);
    let mode = match hexapod_limits {
        HexapodLimits::Box => quote!(Box),
        HexapodLimits::Legs => quote!(Legs),
    };
    let pattern = l.pattern.to_tokens("LEG_JAC");
    let lengths = l.lengths.to_tokens()?;
    let eval = l.eval.to_tokens()?;
    Ok(quote! {
        /// Base joint of each leg, m, in the hexapod's base frame (origin at
        /// the base centre, `NEUTRAL_HEIGHT` below the MRP at `q = 0`).
        pub const BASE_JOINTS: [[f64; 3]; 6] = #base;
        /// Platform joint of each leg, m, in the hexapod's platform (MRP) frame.
        pub const PLATFORM_JOINTS: [[f64; 3]; 6] = #platform;
        /// Height of the MRP above the base origin at `q = 0`, m.
        pub const NEUTRAL_HEIGHT: f64 = #height;
        /// Shortest leg length, m.
        pub const LEG_LENGTH_MIN: f64 = #min;
        /// Longest leg length, m.
        pub const LEG_LENGTH_MAX: f64 = #max;
        /// Largest leg speed, m/s.
        pub const LEG_VELOCITY_MAX: f64 = #velocity;
        /// Largest leg acceleration, m/s².
        pub const LEG_ACCELERATION_MAX: f64 = #acceleration;
        /// What bounds the hexapod's positions (`Legs`: the legs alone, the
        /// position boxes of its DoFs are no limits).
        pub const HEXAPOD_LIMITS: ::cuegen_runtime::HexapodLimits = ::cuegen_runtime::HexapodLimits::#mode;
        #pattern

        #lengths

        #eval
    })
}

/// The unit structs `CrpChain` and `MrpChain`, their statics `CHAIN` and
/// `MRP_CHAIN` and their `cuegen_runtime::Chain` implementations over the
/// module's functions and constants; with `legs`, also `HexapodLegs` and its
/// static `LEGS`, the `cuegen_runtime::Legs` of both chains. The limits are
/// built once, on first use (`Limits` owns its vectors).
fn chain_impls(legs: bool) -> TokenStream {
    let rt = quote!(::cuegen_runtime);
    let (legs_impl, legs_fn) = if legs {
        (
            leg_impl(),
            quote! {
                fn legs(&self) -> Option<&dyn #rt::Legs> {
                    Some(&LEGS)
                }
            },
        )
    } else {
        (TokenStream::new(), TokenStream::new())
    };
    let signatures = quote! {
        fn dof(&self) -> usize {
            DOF
        }
        fn dof_names(&self) -> &[&str] {
            &DOF_NAMES
        }
        fn limits(&self) -> &#rt::Limits {
            &LIMITS
        }
    };
    let with_jacobian = |eval_jac: TokenStream| {
        quote! {
            fn eval_with_jacobian(&self, q: &[f64], qd: &[f64], qdd: &[f64], y: &mut [f64; 6], jac: &mut [f64]) {
                match (#rt::state_arrays(q, qd, qdd), jac.try_into()) {
                    (Some((q, qd, qdd)), Ok(jac)) => #eval_jac(q, qd, qdd, y, jac),
                    _ => {
                        y.fill(f64::NAN);
                        jac.fill(f64::NAN);
                    }
                }
            }
        }
    };
    let crp_jacobian = with_jacobian(quote!(eval_with_jacobian));
    let mrp_jacobian = with_jacobian(quote!(eval_mrp_with_jacobian));
    quote! {
        /// This chain as a `cuegen_runtime::Chain`: `y = [f_crp, omega]`,
        /// the Jacobian pattern `JAC_ROW_IDX`/`JAC_COLS`, all outputs, and
        /// [`MrpChain`] as its MRP sibling.
        #[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
        pub struct CrpChain;

        /// The chain (`CrpChain`), ready for `&CHAIN` wherever a
        /// `cuegen_runtime::Chain` is taken.
        pub static CHAIN: CrpChain = CrpChain;

        /// The same chain with its outputs at the MRP: `y = [f_mrp, omega]`
        /// with the pattern `MRP_JAC_ROW_IDX`/`MRP_JAC_COLS`.
        #[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
        pub struct MrpChain;

        /// The chain with its outputs at the MRP (`MrpChain`), `CHAIN.mrp()`.
        pub static MRP_CHAIN: MrpChain = MrpChain;

        static LIMITS: ::std::sync::LazyLock<#rt::Limits> = ::std::sync::LazyLock::new(|| {
            #rt::Limits::from_slices(&Q_MIN, &Q_MAX, &QD_MIN, &QD_MAX, &QDD_MIN, &QDD_MAX)
        });

        impl #rt::Chain for CrpChain {
            #signatures
            fn jacobian_rows(&self) -> &[usize] {
                &JAC_ROW_IDX
            }
            fn jacobian_cols(&self) -> &[usize] {
                &JAC_COLS
            }
            fn eval(&self, q: &[f64], qd: &[f64], qdd: &[f64], y: &mut [f64; 6]) {
                match #rt::state_arrays(q, qd, qdd) {
                    Some((q, qd, qdd)) => eval_y(q, qd, qdd, y),
                    None => y.fill(f64::NAN),
                }
            }
            #crp_jacobian
            fn outputs(&self, q: &[f64], qd: &[f64], qdd: &[f64]) -> Option<#rt::Outputs> {
                Some(match #rt::state_arrays(q, qd, qdd) {
                    Some((q, qd, qdd)) => eval(q, qd, qdd),
                    None => #rt::Outputs::from_array([f64::NAN; 12]),
                })
            }
            fn mrp(&self) -> Option<&dyn #rt::Chain> {
                Some(&MRP_CHAIN)
            }
            #legs_fn
        }

        impl #rt::Chain for MrpChain {
            #signatures
            fn jacobian_rows(&self) -> &[usize] {
                &MRP_JAC_ROW_IDX
            }
            fn jacobian_cols(&self) -> &[usize] {
                &MRP_JAC_COLS
            }
            fn eval(&self, q: &[f64], qd: &[f64], qdd: &[f64], y: &mut [f64; 6]) {
                let mut jac = [0.0; MRP_JAC_NNZ];
                #rt::Chain::eval_with_jacobian(self, q, qd, qdd, y, &mut jac);
            }
            #mrp_jacobian
            /// The outputs of `CHAIN` with `f_crp` taken at the MRP.
            fn outputs(&self, q: &[f64], qd: &[f64], qdd: &[f64]) -> Option<#rt::Outputs> {
                let mut o = #rt::Chain::outputs(&CHAIN, q, qd, qdd)?;
                o.f_crp = o.f_mrp;
                Some(o)
            }
            #legs_fn
        }

        #legs_impl
    }
}

/// `HexapodLegs`, `LEGS` and their `cuegen_runtime::Legs` implementation.
fn leg_impl() -> TokenStream {
    let rt = quote!(::cuegen_runtime);
    quote! {
        /// The legs of this chain's hexapod as a `cuegen_runtime::Legs`
        /// (`CHAIN.legs()`): `leg_lengths`, `eval_legs`, the pattern
        /// `LEG_JAC_ROW_IDX`/`LEG_JAC_COLS` and the leg limits.
        #[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
        pub struct HexapodLegs;

        /// The legs of this chain's hexapod (`HexapodLegs`).
        pub static LEGS: HexapodLegs = HexapodLegs;

        static LEG_LIMITS: #rt::LegLimits = #rt::LegLimits {
            length_min: LEG_LENGTH_MIN,
            length_max: LEG_LENGTH_MAX,
            velocity_max: LEG_VELOCITY_MAX,
            acceleration_max: LEG_ACCELERATION_MAX,
        };

        impl #rt::Legs for HexapodLegs {
            fn leg_limits(&self) -> &#rt::LegLimits {
                &LEG_LIMITS
            }
            fn leg_jacobian_rows(&self) -> &[usize] {
                &LEG_JAC_ROW_IDX
            }
            fn leg_jacobian_cols(&self) -> &[usize] {
                &LEG_JAC_COLS
            }
            fn hexapod_limits(&self) -> #rt::HexapodLimits {
                HEXAPOD_LIMITS
            }
            fn leg_lengths(&self, q: &[f64], length: &mut [f64; 6]) {
                match q.try_into() {
                    Ok(q) => leg_lengths(q, length),
                    Err(_) => length.fill(f64::NAN),
                }
            }
            fn eval_legs(&self, q: &[f64], qd: &[f64], qdd: &[f64], legs: &mut #rt::LegOutputs, jac: &mut [f64]) {
                match (#rt::state_arrays(q, qd, qdd), jac.try_into()) {
                    (Some((q, qd, qdd)), Ok(jac)) => eval_legs(
                        q,
                        qd,
                        qdd,
                        &mut legs.length,
                        &mut legs.velocity,
                        &mut legs.acceleration,
                        jac,
                    ),
                    _ => {
                        let nan = [f64::NAN; 6];
                        *legs = #rt::LegOutputs { length: nan, velocity: nan, acceleration: nan };
                        jac.fill(f64::NAN);
                    }
                }
            }
        }
    }
}

/// The generated Rust source of `chain` in `variant`: a formatted file of
/// constants (DoF names, limits, Jacobian patterns), functions, and
/// `pub static CHAIN`, the chain as a `cuegen_runtime::Chain` (so the file
/// uses `::cuegen_runtime`).
///
/// # Example
/// ```
/// use kinematics_gen::{generate_source, Preset, Variant};
/// let src = generate_source(&Preset::Hexapod.chain(), Variant::Exact).unwrap();
/// assert!(src.contains("pub fn eval_with_jacobian("));
/// assert!(src.contains("pub static CHAIN: CrpChain = CrpChain;"));
/// assert!(src.contains(r#"pub const DOF_NAMES: [&str; DOF] = ["x_h", "y_h", "z_h", "phi", "theta", "psi"];"#));
/// ```
pub fn generate_source(chain: &ChainDef, variant: Variant) -> Result<String, Error> {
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
