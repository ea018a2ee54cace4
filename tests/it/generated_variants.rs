//! How the generated variants relate to each other and to the paper
//! (docs/CONVENTIONS.md, "Variants"). Each variant is also checked against
//! its own hand-written reference model in
//! `generated_chains::generated_matches_reference` (the small-angle one
//! against `reference::small_angle`).
//!
//! Tolerance `VALUE = 1e-12` absolute on O(10) outputs, as in
//! `generated_chains.rs` (round-off ≲ 2e-13).

use crate::reference;

use crate::generated;

use generated::{kind, module, Module};
use kinematics_gen::{Preset, Variant};
use nalgebra::{DMatrix, Vector3};
use reference::{assert_close, exact, paper_f_mrp_yaw_below, rot, Axis, ChainKind, Rng};

const STATES: u64 = 300;
const VALUE: f64 = 1e-12;

fn outputs(m: &Module, q: &[f64], qd: &[f64], qdd: &[f64]) -> [Vector3<f64>; 4] {
    let o = (m.eval)(q, qd, qdd);
    [0, 3, 6, 9].map(|i| Vector3::new(o[i], o[i + 1], o[i + 2]))
}

/// Without a translation stage on a rotating one, the paper's equations are
/// the exact chain: the generated paper and exact modules of the hexapod and
/// the Sapphire Space are the same functions, bit for bit, with the same
/// Jacobian patterns.
#[test]
fn paper_equals_exact_for_hexapod_and_sapphire_space() {
    for preset in [Preset::Hexapod, Preset::SapphireSpace] {
        let (e, p) = (
            module(preset, Variant::Exact),
            module(preset, Variant::Paper),
        );
        assert_eq!(
            (e.jac.col_ptr, e.jac.row_idx),
            (p.jac.col_ptr, p.jac.row_idx)
        );
        assert_eq!(
            (e.mrp_jac.col_ptr, e.mrp_jac.row_idx),
            (p.mrp_jac.col_ptr, p.mrp_jac.row_idx)
        );
        let mut rng = Rng::new(50);
        for _ in 0..STATES {
            let [q, qd, qdd] = e.state(&mut rng);
            let bits = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
            assert_eq!(
                bits(&(e.eval)(&q, &qd, &qdd)),
                bits(&(p.eval)(&q, &qd, &qdd))
            );
            let (ey, ej) = (e.eval_with_jacobian)(&q, &qd, &qdd);
            let (py, pj) = (p.eval_with_jacobian)(&q, &qd, &qdd);
            assert_eq!((bits(&ey), bits(&ej)), (bits(&py), bits(&pj)), "{preset}");
            let (ey, ej) = (e.eval_mrp_with_jacobian)(&q, &qd, &qdd);
            let (py, pj) = (p.eval_mrp_with_jacobian)(&q, &qd, &qdd);
            assert_eq!((bits(&ey), bits(&ej)), (bits(&py), bits(&pj)), "{preset}");
            assert_eq!((e.pose)(&q), (p.pose)(&q));
        }
    }
}

/// The Ruby Space's paper variant is eq. (5) taken literally
/// (`reference::paper_f_mrp_yaw_below`) at the MRP, and eq. (16) with the
/// exact `ω`, `ω̇` at the CRP; its rates are the exact ones.
#[test]
fn ruby_space_paper_is_eq5_with_eq16() {
    let m = module(Preset::RubySpace, Variant::Paper);
    let r = Vector3::from(m.crp_offset);
    let mut worst: f64 = 0.0;
    let mut rng = Rng::new(51);
    for _ in 0..STATES {
        let [q, qd, qdd] = m.state(&mut rng);
        let [f_crp, f_mrp, omega, omega_dot] = outputs(&m, &q, &qd, &qdd);
        let ex = exact(ChainKind::YawBelow, &q, &qd, &qdd, r, m.gravity);
        let eq5 = paper_f_mrp_yaw_below(&q, &qd, &qdd, m.gravity);
        let eq16 = eq5 + ex.omega_dot.cross(&r) + ex.omega.cross(&ex.omega.cross(&r));
        for (what, got, want) in [
            ("f_mrp", f_mrp, eq5),
            ("f_crp", f_crp, eq16),
            ("omega", omega, ex.omega),
            ("omega_dot", omega_dot, ex.omega_dot),
        ] {
            assert_close(what, &got, &want, VALUE);
            worst = worst.max((got - want).amax());
        }
    }
    println!("ruby-space paper vs eq. (5) + eq. (16): max error {worst:e}");
}

/// The terms the paper's eq. (5) leaves out, in the body frame:
/// `R_hexᵀ (ψ̇_d² e_z×(e_z×p_h) + ψ̈_d e_z×p_h + 2 ψ̇_d e_z×ṗ_h)`
/// (centripetal, tangential, Coriolis of the rotating tripod frame).
fn rotating_frame_terms(q: &[f64], qd: &[f64], qdd: &[f64]) -> Vector3<f64> {
    let r_hex = rot(Axis::Z, q[8]) * rot(Axis::Y, q[7]) * rot(Axis::X, q[6]);
    let ez = Vector3::z();
    let p_h = Vector3::new(q[3], q[4], q[5]);
    let v_h = Vector3::new(qd[3], qd[4], qd[5]);
    let (w, wd) = (qd[2], qdd[2]);
    r_hex.transpose()
        * (w * w * ez.cross(&ez.cross(&p_h)) + wd * ez.cross(&p_h) + 2.0 * w * ez.cross(&v_h))
}

/// Ruby Space exact − paper is exactly the rotating-frame terms (at MRP and
/// CRP alike, since eq. (16) adds the same rate terms to both), so the two
/// differ whenever the tripod turns (ψ̇_d or ψ̈_d ≠ 0) while the hexapod is
/// displaced or moving horizontally, and agree otherwise.
#[test]
fn ruby_space_paper_differs_from_exact_by_the_rotating_frame_terms() {
    let e = module(Preset::RubySpace, Variant::Exact);
    let p = module(Preset::RubySpace, Variant::Paper);
    let gap = |q: &[f64], qd: &[f64], qdd: &[f64]| {
        let [ec, em, ..] = outputs(&e, q, qd, qdd);
        let [pc, pm, ..] = outputs(&p, q, qd, qdd);
        (ec - pc, em - pm)
    };
    let mut rng = Rng::new(52);
    for _ in 0..STATES {
        let [q, qd, qdd] = e.state(&mut rng);
        let want = rotating_frame_terms(&q, &qd, &qdd);
        let (at_crp, at_mrp) = gap(&q, &qd, &qdd);
        assert_close("exact − paper at the CRP", &at_crp, &want, VALUE);
        assert_close("exact − paper at the MRP", &at_mrp, &want, VALUE);
        assert!(want.norm() > 1e-4, "random states turn and displace");
    }
    // One term at a time, from a state at rest with the hexapod displaced.
    let q = [0.3, -0.2, 0.1, 0.2, -0.15, 0.1, 0.05, -0.1, 0.2];
    let rest = [0.0; 9];
    let with = |i: usize, v: f64| {
        let mut x = rest;
        x[i] = v;
        x
    };
    for (what, qd, qdd, nonzero) in [
        ("centripetal", with(2, 0.4), rest, true),
        ("tangential", rest, with(2, 2.0), true),
        ("no tripod rotation", with(3, 0.4), with(4, 3.0), false),
    ] {
        let (at_crp, _) = gap(&q, &qd, &qdd);
        let want = rotating_frame_terms(&q, &qd, &qdd);
        assert_close(what, &at_crp, &want, VALUE);
        assert_eq!(want.norm() > 1e-3, nonzero, "{what}: {want}");
    }
    // Coriolis alone: the hexapod moves at its centre of the tripod.
    let centred = [0.3, -0.2, 0.1, 0.0, 0.0, 0.1, 0.05, -0.1, 0.2];
    let (qd, qdd) = ([0.0, 0.0, 0.4, 0.3, -0.2, 0.0, 0.0, 0.0, 0.0], rest);
    let want = rotating_frame_terms(&centred, &qd, &qdd);
    let coriolis = 2.0 * 0.4 * Vector3::z().cross(&Vector3::new(0.3, -0.2, 0.0));
    let r_hex = rot(Axis::Z, 0.2) * rot(Axis::Y, -0.1) * rot(Axis::X, 0.05);
    assert_close(
        "Coriolis term",
        &want,
        &(r_hex.transpose() * coriolis),
        VALUE,
    );
    assert_close("Coriolis gap", &gap(&centred, &qd, &qdd).0, &want, VALUE);
    // A turning tripod with the hexapod on its axis and moving vertically:
    // e_z × p_h = e_z × ṗ_h = 0, no difference.
    let (qd, qdd) = (
        [0.1, 0.2, 0.4, 0.0, 0.0, 0.3, 0.2, 0.1, 0.3],
        [0.5, 0.5, 2.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0],
    );
    let (at_crp, at_mrp) = gap(&centred, &qd, &qdd);
    assert_close("on the axis, CRP", &at_crp, &Vector3::zeros(), VALUE);
    assert_close("on the axis, MRP", &at_mrp, &Vector3::zeros(), VALUE);
}

/// With roll = pitch = 0 the small-angle forms `sin x → x`, `cos x → 1` are
/// exact, and so are their first derivatives (`d sin x/dx = 1`,
/// `d cos x/dx = 0` at 0): outputs and Jacobians equal the exact variant's.
#[test]
fn small_angle_equals_exact_without_roll_and_pitch() {
    for &preset in Preset::ALL {
        let e = module(preset, Variant::Exact);
        let s = module(preset, Variant::SmallAngle);
        let o = kind(preset).hexapod_offset();
        let mut rng = Rng::new(53);
        for _ in 0..STATES {
            let [mut q, qd, qdd] = e.state(&mut rng);
            (q[o + 3], q[o + 4]) = (0.0, 0.0);
            for (a, b) in outputs(&e, &q, &qd, &qdd)
                .iter()
                .zip(&outputs(&s, &q, &qd, &qdd))
            {
                assert_close("outputs", a, b, VALUE);
            }
            let (_, ej) = (e.eval_with_jacobian)(&q, &qd, &qdd);
            let (_, sj) = (s.eval_with_jacobian)(&q, &qd, &qdd);
            let dense = |m: &Module, v: &[f64]| -> DMatrix<f64> { m.jac.scatter(v) };
            let err = (dense(&e, &ej) - dense(&s, &sj)).amax();
            assert!(err <= VALUE, "{preset}: Jacobians differ by {err:e}");
        }
    }
}

/// Otherwise the small-angle variant differs from the exact one at second
/// order in the roll and pitch angles: with (φ, θ) = ε (a, b) and everything
/// else fixed, `d(ε) = max |small-angle − exact|` over all outputs satisfies
/// `d(ε) / d(ε/2) → 4`. The leading terms are `(cos x − 1) ≈ −x²/2` and
/// products of two angles; the next order changes the ratio by O(ε) relative,
/// so at ε = 0.01 it lies within 4 ± 0.2.
#[test]
fn small_angle_differs_from_exact_at_second_order() {
    for &preset in Preset::ALL {
        let e = module(preset, Variant::Exact);
        let s = module(preset, Variant::SmallAngle);
        let o = kind(preset).hexapod_offset();
        let mut rng = Rng::new(54);
        let mut at_limits: f64 = 0.0;
        for _ in 0..STATES {
            let [q, qd, qdd] = e.state(&mut rng);
            let d = |eps: f64| {
                let mut q = q.clone();
                (q[o + 3], q[o + 4]) = (eps * q[o + 3], eps * q[o + 4]);
                let (a, b) = (outputs(&e, &q, &qd, &qdd), outputs(&s, &q, &qd, &qdd));
                a.iter()
                    .zip(&b)
                    .map(|(x, y)| (x - y).amax())
                    .fold(0.0, f64::max)
            };
            at_limits = at_limits.max(d(1.0));
            let (full, half) = (d(0.01), d(0.005));
            assert!(full > 1e-9, "{preset}: the variants differ ({full:e})");
            let ratio = full / half;
            assert!((3.8..=4.2).contains(&ratio), "{preset}: ratio {ratio}");
        }
        println!("{preset}: max |small-angle − exact| within the limits {at_limits:e}");
    }
}

/// The small-angle attitude is not a rotation: `R_IBᵀ R_IB − I` is of second
/// order (e.g. `(1 + θ²)` on the diagonal), as documented.
#[test]
fn small_angle_attitude_is_first_order_only() {
    let s = module(Preset::Hexapod, Variant::SmallAngle);
    let theta = 0.2;
    let (_, r) = (s.pose)(&[0.0, 0.0, 0.0, 0.0, theta, 0.0]);
    let r = nalgebra::Matrix3::from_row_slice(&r);
    let want = nalgebra::Matrix3::new(1.0, 0.0, theta, 0.0, 1.0, 0.0, -theta, 0.0, 1.0);
    assert_close("R_IB = I + θ S(e_y)", &r, &want, VALUE);
    let gram = r.transpose() * r;
    assert_close(
        "RᵀR",
        &gram,
        &nalgebra::Matrix3::from_diagonal(&Vector3::new(
            1.0 + theta * theta,
            1.0,
            1.0 + theta * theta,
        )),
        VALUE,
    );
}
