//! The Rust source of a chain's functions (feature `emit`).

use codegen::{f64_tokens, Function, Graph};
use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};

use crate::chain::ChainDef;
use crate::error::Error;
use crate::functions::{functions, leg_functions, LegFunctions};
use crate::legs::HexapodGeometry;
use crate::stage::DofKind;
use crate::variant::Variant;
use cuegen_runtime::HexapodLimits;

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
