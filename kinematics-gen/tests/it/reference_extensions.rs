//! The parts of the hand-written reference that the generator tests lean on
//! beyond the paper's chains: the scalar-generic code on dual numbers, the
//! Rodrigues rotation about an arbitrary axis, and the small-angle model.
//!
//! Tolerances: `EXACT = 1e-12` for algebraically equal results (a few dozen
//! flops on values of order 10 give ~1e-14; margin 100). Central differences
//! with `h = 1e-5`: truncation `h²/6·|f'''|` with `|f'''| ≲ 100` at generic
//! states (angles ≤ 1.2 rad, rates ≤ 1.5, products of three factors) is
//! ≲ 2e-9, round-off `1e-16·|f|/h` with `|f| ≲ 30` is ≲ 3e-10; `FD = 1e-7`
//! leaves a margin of 30.

use crate::reference;

use nalgebra::{Matrix3, Vector3};
use num_dual::Dual64;
use reference::derivatives::{central_difference, dual_jacobian, Cueing, StateFn};
use reference::{
    assert_close, exact, generic_state, model, rot, small_angle, Axis, ChainKind, Model,
    RotationTrajectory,
};

const G: f64 = 9.81;
const EXACT: f64 = 1e-12;
const FD: f64 = 1e-7;
const H: f64 = 1e-5;
const CHAINS: [ChainKind; 3] = [ChainKind::Hexapod, ChainKind::YawBelow, ChainKind::YawAbove];
const MODELS: [Model; 3] = [Model::Exact, Model::Paper, Model::SmallAngle];

fn r_paper() -> Vector3<f64> {
    Vector3::new(-0.185, 0.40, 1.4)
}

/// Dual numbers carry the same real arithmetic as `f64`, so their real parts
/// are bit-identical to the `f64` run.
#[test]
fn dual_real_parts_are_the_f64_results() {
    for kind in CHAINS {
        for m in MODELS {
            for seed in 0..20 {
                let (q, qd, qdd) = generic_state(kind, seed);
                let dual =
                    |x: &[f64]| -> Vec<Dual64> { x.iter().map(|&v| Dual64::new(v, 0.5)).collect() };
                let r = r_paper();
                let want = model(kind, m, &q, &qd, &qdd, r, G);
                let got = model(
                    kind,
                    m,
                    &dual(&q),
                    &dual(&qd),
                    &dual(&qdd),
                    r.map(Dual64::from),
                    Dual64::from(G),
                );
                let pairs = [
                    (got.f_crp, want.f_crp),
                    (got.f_mrp, want.f_mrp),
                    (got.omega, want.omega),
                    (got.omega_dot, want.omega_dot),
                    (got.p_mrp, want.p_mrp),
                ];
                for (g, w) in pairs {
                    for k in 0..3 {
                        assert_eq!(g[k].re.to_bits(), w[k].to_bits(), "{kind:?} {m:?}");
                    }
                }
                for k in 0..9 {
                    assert_eq!(got.r_ib[k].re.to_bits(), want.r_ib[k].to_bits());
                }
            }
        }
    }
}

/// Dual-number Jacobians of `[f_crp, ω]` and `[f_mrp, ω]` against central
/// differences, every chain and model.
#[test]
fn dual_jacobians_match_central_differences() {
    let mut worst: f64 = 0.0;
    for kind in CHAINS {
        for m in MODELS {
            for at_mrp in [false, true] {
                let f = Cueing {
                    kind,
                    model: m,
                    r: [-0.185, 0.40, 1.4],
                    g: G,
                    at_mrp,
                };
                for seed in 0..20 {
                    let (q, qd, qdd) = generic_state(kind, seed);
                    let dual = dual_jacobian(&f, &q, &qd, &qdd);
                    let fd = central_difference(&f, &q, &qd, &qdd, H);
                    let err = (&dual - &fd).amax();
                    worst = worst.max(err);
                    assert!(err <= FD, "{kind:?} {m:?} seed {seed}: {err:e}");
                }
            }
        }
    }
    println!("max |dual - central difference| = {worst:e}");
}

/// About a coordinate axis, Rodrigues' formula is the elementary rotation of
/// eq. (2), with the same derivatives.
#[test]
fn rodrigues_about_coordinate_axes_is_elementary() {
    for (axis, u) in [
        (Axis::X, Vector3::x()),
        (Axis::Y, Vector3::y()),
        (Axis::Z, Vector3::z()),
    ] {
        for (a, ad, add) in [(0.3, -0.7, 1.1), (-1.2, 0.4, -2.0), (2.9, 1.5, 0.2)] {
            let e = RotationTrajectory::elementary(axis, a, ad, add);
            let r = RotationTrajectory::about(u, a, ad, add);
            assert_close("R", &r.r, &e.r, EXACT);
            assert_close("Ṙ", &r.r_dot, &e.r_dot, EXACT);
            assert_close("R̈", &r.r_ddot, &e.r_ddot, EXACT);
        }
    }
}

/// About a generic unit axis: a rotation that leaves the axis fixed, with
/// `RᵀṘ = S(u) ȧ` and `Ṙ`, `R̈` matching differences along `a(t) = sin(t)`.
#[test]
fn rodrigues_about_generic_axis_is_a_consistent_rotation() {
    let u = Vector3::new(1.0, -2.0, 2.0) / 3.0;
    let h = 1e-4;
    let at = |t: f64| RotationTrajectory::about(u, t.sin(), t.cos(), -t.sin());
    for t in [0.2, 1.0, 2.5, 4.0] {
        let r = at(t);
        assert_close("RᵀR", &(r.r.transpose() * r.r), &Matrix3::identity(), EXACT);
        assert!((r.r.determinant() - 1.0).abs() < EXACT);
        assert_close("R u", &(r.r * u), &u, EXACT);
        let s = r.r.transpose() * r.r_dot;
        assert_close("RᵀṘ", &s, &(reference::skew(&u) * t.cos()), EXACT);
        // h = 1e-4: truncation h²/6·|R'''| ≲ 2e-9, round-off 1e-16/h² ≲ 1e-8.
        let (before, after) = (at(t - h), at(t + h));
        let r_dot = (after.r - before.r) / (2.0 * h);
        let r_ddot = (after.r - 2.0 * r.r + before.r) / (h * h);
        assert_close("Ṙ", &r.r_dot, &r_dot, 1e-7);
        assert_close("R̈", &r.r_ddot, &r_ddot, 1e-6);
    }
}

/// Hexapod closed forms of the small-angle model, derived by hand from the
/// joint products (docs/CONVENTIONS.md): with `A_y = I + θ S(e_y)`,
/// `A_x = I + φ S(e_x)`,
/// `R_IB = Rz(ψ) [[1, θφ, θ], [0, 1, −φ], [−θ, φ, 1]]`,
/// `ω = [φ̇ − θψ̇, θ̇ + φψ̇, ψ̇ − φθ̇]` (the corrected eq. (4) matrix with
/// `sin → angle`, `cos → 1`), and
/// `ω̇ = [φ̈ − θψ̈ − θ̇ψ̇, θ̈ + φψ̈ + φ̇ψ̇ − φθθ̇ψ̇ − φφ̇θ̇, ψ̈ − φθ̈ − φ̇θ̇ − φφ̇ψ̇ − θθ̇ψ̇]`.
/// With the yaw-drive below, `Rz(ψ_d) Rz(ψ) = Rz(ψ_d + ψ)` and the yaw rates
/// add: the same forms with `ψ̇ + ψ̇_d`, `ψ̈ + ψ̈_d`.
#[test]
fn small_angle_closed_forms() {
    for kind in [ChainKind::Hexapod, ChainKind::YawBelow] {
        for seed in 0..20 {
            let (q, qd, qdd) = generic_state(kind, seed);
            let o = kind.hexapod_offset();
            let (phi, theta, mut psi) = (q[o + 3], q[o + 4], q[o + 5]);
            let (dphi, dtheta, mut dpsi) = (qd[o + 3], qd[o + 4], qd[o + 5]);
            let (ddphi, ddtheta, mut ddpsi) = (qdd[o + 3], qdd[o + 4], qdd[o + 5]);
            if kind == ChainKind::YawBelow {
                (psi, dpsi, ddpsi) = (psi + q[2], dpsi + qd[2], ddpsi + qdd[2]);
            }
            let out = small_angle(kind, &q, &qd, &qdd, r_paper(), G);
            let tilt = Matrix3::new(1.0, theta * phi, theta, 0.0, 1.0, -phi, -theta, phi, 1.0);
            let r_ib = rot(Axis::Z, psi) * tilt;
            let omega = Vector3::new(
                dphi - theta * dpsi,
                dtheta + phi * dpsi,
                dpsi - phi * dtheta,
            );
            let omega_dot = Vector3::new(
                ddphi - theta * ddpsi - dtheta * dpsi,
                ddtheta + phi * ddpsi + dphi * dpsi
                    - phi * theta * dtheta * dpsi
                    - phi * dphi * dtheta,
                ddpsi - phi * ddtheta - dphi * dtheta - phi * dphi * dpsi - theta * dtheta * dpsi,
            );
            let p_ddot = reference::mrp(kind, &q, &qd, &qdd).a;
            let f_mrp = r_ib.transpose() * (p_ddot + G * Vector3::z());
            assert_close("R_IB", &out.r_ib, &r_ib, EXACT);
            assert_close("omega", &out.omega, &omega, EXACT);
            assert_close("omega_dot", &out.omega_dot, &omega_dot, EXACT);
            assert_close("f_mrp", &out.f_mrp, &f_mrp, EXACT);
        }
    }
}

/// With roll = pitch = 0 (any rates) the first-order forms are exact:
/// `I + 0·S(u) = Rot(u, 0)`.
#[test]
fn small_angle_is_exact_without_roll_and_pitch() {
    for kind in CHAINS {
        for seed in 0..20 {
            let (mut q, qd, qdd) = generic_state(kind, seed);
            let o = kind.hexapod_offset();
            (q[o + 3], q[o + 4]) = (0.0, 0.0);
            let sa = small_angle(kind, &q, &qd, &qdd, r_paper(), G);
            let ex = exact(kind, &q, &qd, &qdd, r_paper(), G);
            assert_close("r_ib", &sa.r_ib, &ex.r_ib, EXACT);
            assert_close("omega", &sa.omega, &ex.omega, EXACT);
            assert_close("omega_dot", &sa.omega_dot, &ex.omega_dot, EXACT);
            assert_close("f_mrp", &sa.f_mrp, &ex.f_mrp, EXACT);
            assert_close("f_crp", &sa.f_crp, &ex.f_crp, EXACT);
        }
    }
}

/// The small-angle body rates of a hexapod, as a function of the state.
struct SmallAngleOmega;

impl StateFn for SmallAngleOmega {
    fn eval<T: nalgebra::RealField + Copy>(&self, q: &[T], qd: &[T], qdd: &[T]) -> Vec<T> {
        let r = Vector3::zeros();
        let out = small_angle(ChainKind::Hexapod, q, qd, qdd, r, reference::real(G));
        out.omega.iter().copied().collect()
    }
}

/// A documented property of the model: its `ω̇` is the exact-chain formula
/// with first-order rotations, not the time derivative of its `ω`. From the
/// closed forms above, `d/dt ω − ω̇ = [0, φθ̇(θψ̇ + φ̇), ψ̇(φφ̇ + θθ̇)]`, of order
/// angle · rate²; `d/dt ω = ∂ω/∂q q̇ + ∂ω/∂q̇ q̈` is taken with dual numbers.
#[test]
fn small_angle_omega_dot_is_not_the_derivative_of_its_omega() {
    for seed in 0..20 {
        let (q, qd, qdd) = generic_state(ChainKind::Hexapod, seed);
        let jac = dual_jacobian(&SmallAngleOmega, &q, &qd, &qdd);
        let x_dot = nalgebra::DVector::from_vec([&qd[..], &qdd[..], &[0.0; 6]].concat());
        let d_omega = jac * x_dot;
        let d_omega = Vector3::new(d_omega[0], d_omega[1], d_omega[2]);
        let out = small_angle(ChainKind::Hexapod, &q, &qd, &qdd, r_paper(), G);
        let (phi, theta) = (q[3], q[4]);
        let (dphi, dtheta, dpsi) = (qd[3], qd[4], qd[5]);
        let gap = Vector3::new(
            0.0,
            phi * dtheta * (theta * dpsi + dphi),
            dpsi * (phi * dphi + theta * dtheta),
        );
        assert_close("dω/dt − ω̇", &(d_omega - out.omega_dot), &gap, EXACT);
        assert!(gap.amax() > 1e-3, "seed {seed}: the gap is generic");
    }
}
