//! The generated preset modules (`presets`, every preset × variant)
//! against the tape interpreter (bit for bit), against the hand-written
//! reference (values and Jacobians), and their sparsity patterns.
//!
//! States: `STATES` per module, uniform within the module's own position,
//! velocity and acceleration limits (seeded splitmix64).
//!
//! Tolerances (absolute):
//! - `VALUE = 1e-12` for generated vs reference outputs. Specific forces are
//!   O(10) m/s² (g plus accelerations ≤ 6 m/s² and CRP terms), rates O(1);
//!   positions ≤ 11 m. Both sides do O(100) flops, so round-off is
//!   ≲ 100 · 2.2e-16 · 10 ≈ 2e-13; the measured maximum is printed.
//! - `DUAL = 1e-12` for the Jacobian vs dual numbers through the reference:
//!   two exact derivatives, entries O(10), the same round-off argument.
//! - `FD = 1e-7` for the Jacobian vs central differences of the reference,
//!   `h = 1e-5`: truncation `h²/6·|f'''|` with `|f'''| ≲ 100` is ≲ 2e-9,
//!   round-off `2.2e-16·|f|/h` with `|f| ≲ 30` is ≲ 7e-10; margin ≥ 30.
//! - `ABSENT = 1e-14` for dual derivatives outside the pattern. They vanish
//!   identically, and are exactly 0 where the variable never enters the
//!   reference; where it enters and cancels (the reference's `ω` is
//!   `vee(RᵀṘ)`, sums of O(1) products), round-off leaves ≲ 10 ulp of O(1),
//!   i.e. ≲ 2e-15. A real dependence would be ≳ 1e-3 at generic states.

use crate::reference;

use crate::generated;

use generated::{kind, model, Module, Pattern};
use kinematics_gen::{Preset, TapeChain};
use nalgebra::{Matrix3, Vector3};
use reference::derivatives::{central_difference, dual_jacobian, Cueing};
use reference::Rng;

const STATES: u64 = 300;
const VALUE: f64 = 1e-12;
const DUAL: f64 = 1e-12;
const FD: f64 = 1e-7;
const ABSENT: f64 = 1e-14;
const JACOBIAN_STATES: u64 = 200;
const H: f64 = 1e-5;

fn bits<const N: usize>(x: &[f64; N]) -> [u64; N] {
    x.map(f64::to_bits)
}

fn bits_vec(x: &[f64]) -> Vec<u64> {
    x.iter().map(|v| v.to_bits()).collect()
}

/// The generated constants describe the chain of the preset, and the DoF
/// order is the reference's (`[x_h, …, psi]`, `[x_d, y_d, psi_d, x_h, …]`).
#[test]
fn constants_match_the_chain_and_the_reference_order() {
    for m in generated::all() {
        let chain = m.preset.chain();
        assert_eq!(m.name, m.preset.name());
        assert_eq!(m.variant_name, m.variant.name());
        let names: Vec<&str> = chain.dofs().iter().map(|d| d.name.as_str()).collect();
        assert_eq!(m.dof_names, &names[..], "{}", m.label());
        let want: &[&str] = match m.preset {
            Preset::Hexapod | Preset::MoogClass => &["x_h", "y_h", "z_h", "phi", "theta", "psi"],
            _ => &[
                "x_d", "y_d", "psi_d", "x_h", "y_h", "z_h", "phi", "theta", "psi",
            ],
        };
        assert_eq!(m.dof_names, want);
        assert_eq!(m.dof(), kind(m.preset).dof());
        for (i, d) in chain.dofs().iter().enumerate() {
            let l = d.limits;
            let lims = [
                l.position.min,
                l.position.max,
                l.velocity.min,
                l.velocity.max,
                l.acceleration.min,
                l.acceleration.max,
            ];
            for (k, v) in lims.into_iter().enumerate() {
                assert_eq!(
                    m.limits[k][i].to_bits(),
                    v.to_bits(),
                    "{} {}",
                    m.label(),
                    d.name
                );
            }
            let rotational = d.kind == kinematics_gen::DofKind::Rotational;
            assert_eq!(m.rotational[i], rotational);
        }
        assert_eq!(m.crp_offset, chain.crp_offset());
        assert_eq!(m.gravity, chain.gravity());
    }
}

/// Generated code and tape come from the same instruction list: identical
/// patterns and bit-identical values of every function at every state.
#[test]
fn generated_code_equals_tape_bit_for_bit() {
    for m in generated::all() {
        let mut tape = TapeChain::new(&m.preset.chain(), m.variant).unwrap();
        for (ours, theirs) in [(&m.jac, tape.pattern()), (&m.mrp_jac, tape.mrp_pattern())] {
            assert_eq!(ours.col_ptr, theirs.col_ptr(), "{}", m.label());
            assert_eq!(ours.row_idx, theirs.row_idx(), "{}", m.label());
        }
        let mut rng = Rng::new(10);
        for _ in 0..STATES {
            let [q, qd, qdd] = m.state(&mut rng);
            let out = (m.eval)(&q, &qd, &qdd);
            let t = tape.eval(&q, &qd, &qdd);
            let t_out = [t.f_crp, t.f_mrp, t.omega, t.omega_dot].concat();
            assert_eq!(bits(&out).to_vec(), bits_vec(&t_out), "{} eval", m.label());
            let y = (m.eval_y)(&q, &qd, &qdd);
            let y_from_eval = [&out[..3], &out[6..9]].concat();
            assert_eq!(
                bits(&y).to_vec(),
                bits_vec(&y_from_eval),
                "{} eval_y",
                m.label()
            );
            for at_mrp in [false, true] {
                let (f, nnz) = if at_mrp {
                    (m.eval_mrp_with_jacobian, m.mrp_jac.nnz)
                } else {
                    (m.eval_with_jacobian, m.jac.nnz)
                };
                let (y, jac) = f(&q, &qd, &qdd);
                let (mut ty, mut tjac) = ([0.0; 6], vec![0.0; nnz]);
                let ok = if at_mrp {
                    tape.eval_mrp_with_jacobian(&q, &qd, &qdd, &mut ty, &mut tjac)
                } else {
                    tape.eval_with_jacobian(&q, &qd, &qdd, &mut ty, &mut tjac)
                };
                assert!(ok);
                assert_eq!(bits(&y), bits(&ty), "{} y (mrp: {at_mrp})", m.label());
                assert_eq!(bits_vec(&jac), bits_vec(&tjac), "{} jac", m.label());
                let y_eval = if at_mrp { &out[3..6] } else { &out[..3] };
                assert_eq!(bits_vec(&y[..3]), bits_vec(y_eval), "{}", m.label());
                assert_eq!(bits_vec(&y[3..]), bits_vec(&out[6..9]), "{}", m.label());
            }
        }
    }
}

/// Largest errors of one module against the reference, per quantity.
#[derive(Default, Debug)]
struct Errors {
    f_crp: f64,
    f_mrp: f64,
    omega: f64,
    omega_dot: f64,
    p: f64,
    r_ib: f64,
}

/// Every module against the hand-written reference of its variant
/// (`reference::model`: exact; paper = eq. (5) literally with eq. (16) for
/// the Ruby Space, exact for the other two; small-angle), including the
/// pose `p`, `R_IB`.
#[test]
fn generated_matches_reference() {
    for m in generated::all() {
        let k = kind(m.preset);
        let r = Vector3::from(m.crp_offset);
        let mut e = Errors::default();
        let mut rng = Rng::new(20);
        for _ in 0..STATES {
            let [q, qd, qdd] = m.state(&mut rng);
            let want = reference::model(k, model(m.variant), &q, &qd, &qdd, r, m.gravity);
            let out = (m.eval)(&q, &qd, &qdd);
            let v = |i: usize| Vector3::new(out[i], out[i + 1], out[i + 2]);
            let (p, r_ib) = (m.pose)(&q);
            let r_ib = Matrix3::from_row_slice(&r_ib);
            for (worst, got, want) in [
                (&mut e.f_crp, v(0), want.f_crp),
                (&mut e.f_mrp, v(3), want.f_mrp),
                (&mut e.omega, v(6), want.omega),
                (&mut e.omega_dot, v(9), want.omega_dot),
                (&mut e.p, Vector3::from(p), want.p_mrp),
            ] {
                *worst = worst.max((got - want).amax());
            }
            e.r_ib = e.r_ib.max((r_ib - want.r_ib).amax());
        }
        println!("{}: max |generated - reference| {e:?}", m.label());
        let worst = [e.f_crp, e.f_mrp, e.omega, e.omega_dot, e.p, e.r_ib];
        assert!(worst.iter().all(|&x| x <= VALUE), "{}: {e:?}", m.label());
    }
}

/// The Jacobian of `[f_crp, ω]` (or `[f_mrp, ω]`), scattered through its
/// pattern, against dual numbers and central differences of the reference
/// model. Every entry outside the pattern is zero in the dual numbers (to
/// `ABSENT`), and the pattern is tight: each of its entries is nonzero at
/// some state.
fn check_jacobian(m: &Module, at_mrp: bool) {
    let (pattern, eval) = if at_mrp {
        (&m.mrp_jac, m.eval_mrp_with_jacobian)
    } else {
        (&m.jac, m.eval_with_jacobian)
    };
    let f = Cueing {
        kind: kind(m.preset),
        model: model(m.variant),
        r: m.crp_offset,
        g: m.gravity,
        at_mrp,
    };
    let (mut worst_dual, mut worst_fd): (f64, f64) = (0.0, 0.0);
    let mut worst_absent: f64 = 0.0;
    let mut ever_nonzero = vec![false; pattern.nnz];
    let mut rng = Rng::new(30);
    for _ in 0..JACOBIAN_STATES {
        let [q, qd, qdd] = m.state(&mut rng);
        let (_, values) = eval(&q, &qd, &qdd);
        let jac = pattern.scatter(&values);
        let dual = dual_jacobian(&f, &q, &qd, &qdd);
        let fd = central_difference(&f, &q, &qd, &qdd, H);
        worst_dual = worst_dual.max((&jac - &dual).amax());
        worst_fd = worst_fd.max((&jac - &fd).amax());
        for i in 0..pattern.nrows {
            for j in 0..pattern.ncols {
                if !pattern.contains(i, j) {
                    worst_absent = worst_absent.max(dual[(i, j)].abs());
                }
            }
        }
        for (k, v) in values.iter().enumerate() {
            ever_nonzero[k] |= *v != 0.0;
        }
    }
    println!(
        "{} {}: nnz {}, max |jac - dual| {worst_dual:e}, max |jac - fd| {worst_fd:e}, \
         max |dual| outside the pattern {worst_absent:e}",
        m.label(),
        if at_mrp { "MRP" } else { "CRP" },
        pattern.nnz
    );
    assert!(worst_dual <= DUAL, "{}: dual {worst_dual:e}", m.label());
    assert!(worst_fd <= FD, "{}: fd {worst_fd:e}", m.label());
    assert!(
        worst_absent <= ABSENT,
        "{}: absent {worst_absent:e}",
        m.label()
    );
    let always_zero: Vec<(usize, usize)> = (0..pattern.nnz)
        .filter(|&k| !ever_nonzero[k])
        .map(|k| (pattern.row_idx[k], pattern.cols[k]))
        .collect();
    assert!(
        always_zero.is_empty(),
        "{}: zero entries in the pattern {always_zero:?}",
        m.label()
    );
}

#[test]
fn crp_jacobians_match_dual_numbers_and_central_differences() {
    for m in generated::all() {
        check_jacobian(&m, false);
    }
}

#[test]
fn mrp_jacobians_match_dual_numbers_and_central_differences() {
    for m in generated::all() {
        check_jacobian(&m, true);
    }
}

/// CSC consistency: `COL_PTR` starts at 0, ends at `NNZ`, never decreases;
/// within each column the rows are strictly increasing and in range;
/// `COLS` expands `COL_PTR`.
fn check_csc(label: &str, p: &Pattern, dof: usize) {
    assert_eq!((p.nrows, p.ncols), (6, 3 * dof), "{label}");
    assert_eq!(p.col_ptr.len(), p.ncols + 1, "{label}");
    assert_eq!((p.col_ptr[0], p.col_ptr[p.ncols]), (0, p.nnz), "{label}");
    assert_eq!((p.row_idx.len(), p.cols.len()), (p.nnz, p.nnz));
    for c in 0..p.ncols {
        let (lo, hi) = (p.col_ptr[c], p.col_ptr[c + 1]);
        assert!(lo <= hi, "{label}: COL_PTR decreases at {c}");
        assert!(
            p.cols[lo..hi].iter().all(|&x| x == c),
            "{label}: COLS at {c}"
        );
        let rows = &p.row_idx[lo..hi];
        assert!(rows.windows(2).all(|w| w[0] < w[1]), "{label}: rows of {c}");
        assert!(rows.iter().all(|&r| r < p.nrows), "{label}: row range");
    }
}

#[test]
fn patterns_are_consistent_csc() {
    for m in generated::all() {
        check_csc(&format!("{} JAC", m.label()), &m.jac, m.dof());
        check_csc(&format!("{} MRP_JAC", m.label()), &m.mrp_jac, m.dof());
    }
}

/// Every module's `CHAIN` (and `MRP_CHAIN`), looked up by preset and
/// variant, is a `cuegen_runtime::Chain` over the module's constants and
/// functions, and the tape chain (`kinematics_gen::RuntimeChain`) of the same preset
/// gives the same names, limits, pattern and values through the trait.
#[test]
fn chain_impls_wrap_the_module_and_equal_the_tape() {
    use kinematics_gen::RuntimeChain;
    use mpc::{Chain, Limits};
    for m in generated::all() {
        let chain = presets::chain(m.preset.name(), m.variant.name()).expect("a generated preset");
        let tape = RuntimeChain::new(&m.preset.chain(), m.variant).unwrap();
        let [q_min, q_max, qd_min, qd_max, qdd_min, qdd_max] = m.limits;
        let limits = Limits::from_slices(q_min, q_max, qd_min, qd_max, qdd_min, qdd_max);
        let mrp = chain.mrp().expect("generated chains offer the MRP outputs");
        let tape_mrp = tape.mrp().expect("tape chains offer the MRP outputs");
        for c in [chain as &dyn Chain, mrp, &tape, tape_mrp] {
            assert_eq!(c.dof(), m.dof(), "{}", m.label());
            assert_eq!(c.dof_names(), m.dof_names, "{}", m.label());
            assert_eq!(c.limits(), &limits, "{}", m.label());
        }
        assert!(mrp.mrp().is_none());
        for (c, p) in [(chain as &dyn Chain, &m.jac), (mrp, &m.mrp_jac)] {
            assert_eq!(c.jacobian_rows(), p.row_idx, "{}", m.label());
            assert_eq!(c.jacobian_cols(), p.cols, "{}", m.label());
        }
        assert_eq!(tape.jacobian_rows(), m.jac.row_idx);
        assert_eq!(tape.jacobian_cols(), m.jac.cols);
        assert_eq!(tape_mrp.jacobian_rows(), m.mrp_jac.row_idx);
        let mut rng = Rng::new(40);
        for _ in 0..20 {
            let [q, qd, qdd] = m.state(&mut rng);
            let (want_y, want_jac) = (m.eval_with_jacobian)(&q, &qd, &qdd);
            let (want_mrp_y, want_mrp_jac) = (m.eval_mrp_with_jacobian)(&q, &qd, &qdd);
            let checks = [
                (chain as &dyn Chain, &tape as &dyn Chain, &want_y, &want_jac),
                (mrp, tape_mrp, &want_mrp_y, &want_mrp_jac),
            ];
            for (generated, taped, want_y, want_jac) in checks {
                for c in [generated, taped] {
                    let (mut y, mut jac) = ([0.0; 6], vec![0.0; want_jac.len()]);
                    c.eval_with_jacobian(&q, &qd, &qdd, &mut y, &mut jac);
                    assert_eq!((&y, &jac), (want_y, want_jac), "{}", m.label());
                    c.eval(&q, &qd, &qdd, &mut y);
                    assert_eq!(&y, want_y, "{}", m.label());
                }
                let o = generated.outputs(&q, &qd, &qdd).unwrap();
                assert_eq!(Some(o), taped.outputs(&q, &qd, &qdd), "{}", m.label());
                assert_eq!([o.f_crp, o.omega].concat(), want_y, "{}", m.label());
            }
            let all = (m.eval)(&q, &qd, &qdd);
            let o = chain.outputs(&q, &qd, &qdd).unwrap();
            assert_eq!([o.f_crp, o.f_mrp, o.omega, o.omega_dot].concat(), all);
        }
    }
}

/// A state of the wrong length gives NaN, not a panic.
#[test]
fn chain_impls_write_nan_on_a_wrong_length() {
    for m in generated::all() {
        let chain = presets::chain(m.preset.name(), m.variant.name()).expect("a generated preset");
        let short = vec![0.0; m.dof() - 1];
        let ok = vec![0.0; m.dof()];
        let (mut y, mut jac) = ([0.0; 6], vec![0.0; m.jac.nnz]);
        chain.eval(&short, &ok, &ok, &mut y);
        assert!(y.iter().all(|v| v.is_nan()), "{}", m.label());
        chain.eval_with_jacobian(&ok, &ok, &ok, &mut y, &mut jac[1..]);
        assert!(y.iter().chain(&jac[1..]).all(|v| v.is_nan()));
        let o = chain.outputs(&ok, &ok, &short).unwrap();
        assert!(o.f_crp.iter().chain(&o.omega_dot).all(|v| v.is_nan()));
    }
}
