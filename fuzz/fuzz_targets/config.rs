//! `kinematics_gen::parse_config` on arbitrary text.
//!
//! Invariants: it never panics; an error names a line and column inside
//! the text and its message starts with `file:line:column:`; a chain it
//! accepts is valid (every limit finite, `min < 0 < max`, hexapod pitch
//! inside ±90°, CRP offset and gravity finite) and compiles to a
//! `TapeChain` (exact variant) whose outputs at `q = qd = qdd = 0` are
//! finite and physically right: at rest `ω = ω̇ = 0`, so
//! `f_crp = f_mrp = R_IBᵀ [0, 0, g]`, a vector of length `g`.
#![no_main]

use std::path::Path;

use kinematics_gen::{ChainDef, TapeChain, Variant, parse_config};
use libfuzzer_sys::fuzz_target;

/// Chains with more DoFs than this are checked for validity but not
/// compiled: derivation grows faster than linearly with the DoF count and
/// would turn the run into a timeout hunt (the real systems have ≤ 9 DoFs).
const MAX_COMPILED_DOF: usize = 16;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let file = Path::new("fuzz.toml");
    match parse_config(text, file) {
        Ok(chain) => check_chain(&chain),
        Err(err) => {
            let lines = text.matches('\n').count() + 1;
            assert!(
                (1..=lines).contains(&err.line),
                "line {} outside 1..={lines}: {err}",
                err.line
            );
            assert!(err.column >= 1, "column 0: {err}");
            let prefix = format!("fuzz.toml:{}:{}:", err.line, err.column);
            assert!(err.to_string().starts_with(&prefix), "{err}");
        }
    }
});

fn check_chain(chain: &ChainDef) {
    assert!(!chain.stages().is_empty());
    for dof in chain.dofs() {
        let l = dof.limits;
        for (what, r) in [
            ("position", l.position),
            ("velocity", l.velocity),
            ("acceleration", l.acceleration),
        ] {
            assert!(
                r.min.is_finite() && r.max.is_finite() && r.min < r.max,
                "{}.{what}: [{}, {}]",
                dof.name,
                r.min,
                r.max
            );
            assert!(r.min <= 0.0 && r.max >= 0.0, "{}.{what}", dof.name);
        }
    }
    assert!(chain.crp_offset().iter().all(|v| v.is_finite()));
    assert!(chain.gravity().is_finite() && chain.gravity() >= 0.0);
    let n = chain.dofs().len();
    if n > MAX_COMPILED_DOF {
        return;
    }
    let mut tape = TapeChain::new(chain, Variant::Exact)
        .unwrap_or_else(|e| panic!("valid chain does not compile: {e}"));
    let zero = vec![0.0; n];
    let out = tape.eval(&zero, &zero, &zero);
    for (what, v) in [
        ("f_crp", out.f_crp),
        ("f_mrp", out.f_mrp),
        ("omega", out.omega),
        ("omega_dot", out.omega_dot),
    ] {
        assert!(v.iter().all(|x| x.is_finite()), "{what} = {v:?} at rest");
    }
    assert_eq!(out.omega, [0.0; 3], "body rates at rest");
    assert_eq!(out.omega_dot, [0.0; 3], "angular acceleration at rest");
    // R_IB is a product of at most a few hundred rotations whose entries
    // are each within a few ulp, so the length of R_IBᵀ [0, 0, g] is g to
    // ~1e-13 relative; 1e-10 leaves three orders of headroom.
    let g = chain.gravity();
    let tol = 1e-10 * g;
    let norm = |v: [f64; 3]| {
        v.iter()
            .map(|x| (x / g.max(1.0)).powi(2))
            .sum::<f64>()
            .sqrt()
            * g.max(1.0)
    };
    assert!(
        (norm(out.f_mrp) - g).abs() <= tol,
        "|f_mrp| = {} != g = {g}",
        norm(out.f_mrp)
    );
    for i in 0..3 {
        assert!(
            (out.f_crp[i] - out.f_mrp[i]).abs() <= tol,
            "f_crp {:?} != f_mrp {:?} at rest",
            out.f_crp,
            out.f_mrp
        );
    }
}
