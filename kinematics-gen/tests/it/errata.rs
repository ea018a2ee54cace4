//! The paper's printed equations, implemented literally, against the
//! hand-written reference (tests/reference) at generic states: one test per
//! misprint, each showing that the printed form differs and that the
//! corrected form (docs/ERRATA.md) matches.
//!
//! Notation: the paper writes `(A B C)ᵀ` for the body-from-inertial
//! rotation. With the usual meaning, `(A B C)ᵀ = Cᵀ Bᵀ Aᵀ`. The paper's own
//! numbers are reproduced only by reading it as `Aᵀ Bᵀ Cᵀ` (each factor
//! transposed in place), which is `(C B A)ᵀ`; the tests call that reading
//! `in_place`.
//!
//! Tolerances: `EXACT = 1e-12` for algebraically equal forms (a few dozen
//! flops on values ≲ 20, round-off ~1e-14); `GAP = 1e-2` as the least
//! difference that counts as "differs" — the misprints change results by
//! O(0.1–10) at the generic states, so this is far from both.

use crate::reference;

use nalgebra::{Matrix3, SMatrix, Vector3};
use reference::{
    assert_close, assert_differ, exact, f_crp_moving_offset, generic_state, rot, rotation, skew,
    vee, Axis, ChainKind, PointTrajectory,
};

const G: f64 = 9.81;
const EXACT: f64 = 1e-12;
const GAP: f64 = 1e-2;
const SEEDS: std::ops::Range<u64> = 0..10;

fn r_paper() -> Vector3<f64> {
    Vector3::new(-0.185, 0.40, 1.4)
}
fn rx(a: f64) -> Matrix3<f64> {
    rot(Axis::X, a)
}
fn ry(a: f64) -> Matrix3<f64> {
    rot(Axis::Y, a)
}
fn rz(a: f64) -> Matrix3<f64> {
    rot(Axis::Z, a)
}
fn gravity() -> Vector3<f64> {
    Vector3::new(0.0, 0.0, G)
}

/// Eq. (3): f = (Rx(φ) Ry(θ) Rz(ψ))ᵀ (a + g e_z). Literally this is
/// Rzᵀ Ryᵀ Rxᵀ, the inverse of an x-y'-z'' sequence; the paper's stated
/// z-y'-x'' sequence needs (Rz Ry Rx)ᵀ = Rxᵀ Ryᵀ Rzᵀ.
#[test]
fn eq3_printed_rotation_order() {
    for seed in SEEDS {
        let (q, qd, qdd) = generic_state(ChainKind::Hexapod, seed);
        let out = exact(ChainKind::Hexapod, &q, &qd, &qdd, r_paper(), G);
        let (phi, theta, psi) = (q[3], q[4], q[5]);
        let a = Vector3::new(qdd[0], qdd[1], qdd[2]) + gravity();
        let printed = (rx(phi) * ry(theta) * rz(psi)).transpose() * a;
        let in_place = rx(phi).transpose() * ry(theta).transpose() * rz(psi).transpose() * a;
        let corrected = (rz(psi) * ry(theta) * rx(phi)).transpose() * a;
        assert_differ("eq. (3) printed", &printed, &out.f_mrp, GAP);
        assert_close("eq. (3) in place", &in_place, &out.f_mrp, EXACT);
        assert_close("eq. (3) corrected", &corrected, &out.f_mrp, EXACT);
    }
}

/// The printed Euler-rate matrix of eqs. (4) and (6): its third column
/// [−cφ sθ, sφ, cφ cθ] is (Rx Ry)ᵀ e_z taken literally (Ryᵀ Rxᵀ e_z).
fn printed_rate_matrix(phi: f64, theta: f64) -> Matrix3<f64> {
    let (sp, cp) = phi.sin_cos();
    let (st, ct) = theta.sin_cos();
    Matrix3::new(1.0, 0.0, -cp * st, 0.0, cp, sp, 0.0, -sp, cp * ct)
}

/// Corrected: ω = φ̇ e_x + Rxᵀ θ̇ e_y + Rxᵀ Ryᵀ ψ̇ e_z, third column
/// Rxᵀ Ryᵀ e_z = [−sθ, sφ cθ, cφ cθ].
fn corrected_rate_matrix(phi: f64, theta: f64) -> Matrix3<f64> {
    let (sp, cp) = phi.sin_cos();
    let (st, ct) = theta.sin_cos();
    Matrix3::new(1.0, 0.0, -st, 0.0, cp, sp * ct, 0.0, -sp, cp * ct)
}

/// Eq. (4): the printed matrix (and the literal (Rx Ry)ᵀ of the first line,
/// which gives the same matrix) differs from the body rates of Rz Ry Rx;
/// the first line read in place and the corrected matrix match.
#[test]
fn eq4_printed_euler_rate_matrix() {
    for seed in SEEDS {
        let (q, qd, qdd) = generic_state(ChainKind::Hexapod, seed);
        let out = exact(ChainKind::Hexapod, &q, &qd, &qdd, r_paper(), G);
        let (phi, theta) = (q[3], q[4]);
        let rates = Vector3::new(qd[3], qd[4], qd[5]);
        let literal_first_line = Vector3::new(rates.x, 0.0, 0.0)
            + rx(phi).transpose() * Vector3::new(0.0, rates.y, 0.0)
            + (rx(phi) * ry(theta)).transpose() * Vector3::new(0.0, 0.0, rates.z);
        let printed = printed_rate_matrix(phi, theta) * rates;
        assert_close(
            "eq. (4) literal = printed",
            &literal_first_line,
            &printed,
            EXACT,
        );
        assert_differ("eq. (4) printed", &printed, &out.omega, GAP);
        let in_place = Vector3::new(rates.x, 0.0, 0.0)
            + rx(phi).transpose() * Vector3::new(0.0, rates.y, 0.0)
            + rx(phi).transpose() * ry(theta).transpose() * Vector3::new(0.0, 0.0, rates.z);
        assert_close("eq. (4) in place", &in_place, &out.omega, EXACT);
        let corrected = corrected_rate_matrix(phi, theta) * rates;
        assert_close("eq. (4) corrected", &corrected, &out.omega, EXACT);
    }
}

/// Eq. (5), yaw-drive below, has eq. (3)'s order misprint: (Rx Ry Rz(ψ))ᵀ.
/// Shown with a non-rotating tripod (ψ̇_d = ψ̈_d = 0), where eq. (5) with the
/// corrected order is exact (the rotating-frame terms it omits are zero).
#[test]
fn eq5_printed_rotation_order() {
    for seed in SEEDS {
        let (q, mut qd, mut qdd) = generic_state(ChainKind::YawBelow, seed);
        (qd[2], qdd[2]) = (0.0, 0.0);
        let out = exact(ChainKind::YawBelow, &q, &qd, &qdd, r_paper(), G);
        let (psi_d, phi, theta, psi) = (q[2], q[6], q[7], q[8]);
        let inner = Vector3::new(qdd[3], qdd[4], qdd[5])
            + rz(psi_d).transpose() * (Vector3::new(qdd[0], qdd[1], 0.0) + gravity());
        let printed = (rx(phi) * ry(theta) * rz(psi)).transpose() * inner;
        assert_differ("eq. (5) printed", &printed, &out.f_mrp, GAP);
        let paper = reference::paper_f_mrp_yaw_below(&q, &qd, &qdd, G);
        assert_close("eq. (5) corrected", &paper, &out.f_mrp, EXACT);
    }
}

/// Eq. (6), yaw-drive below: the same matrix misprint as eq. (4), applied to
/// [φ̇, θ̇, ψ̇ + ψ̇_d]; R_IB = Rz(ψ_d + ψ) Ry Rx, so the corrected eq. (4)
/// matrix with ψ̇ + ψ̇_d matches.
#[test]
fn eq6_printed_euler_rate_matrix() {
    for seed in SEEDS {
        let (q, mut qd, qdd) = generic_state(ChainKind::YawBelow, seed);
        // Same sign for both yaw rates, so that ψ̇ + ψ̇_d is not near zero.
        qd[2] = qd[2].abs() * qd[8].signum();
        let out = exact(ChainKind::YawBelow, &q, &qd, &qdd, r_paper(), G);
        let (phi, theta) = (q[6], q[7]);
        let rates = Vector3::new(qd[6], qd[7], qd[8] + qd[2]);
        let printed = printed_rate_matrix(phi, theta) * rates;
        assert_differ("eq. (6) printed", &printed, &out.omega, GAP);
        let corrected = corrected_rate_matrix(phi, theta) * rates;
        assert_close("eq. (6) corrected", &corrected, &out.omega, EXACT);
    }
}

/// Eq. (7), yaw-drive above: f = (Rz(ψ_d) Rx Ry Rz(ψ))ᵀ (a_xy + a_hex + g).
/// Literally Rz(ψ)ᵀ Ryᵀ Rxᵀ Rz(ψ_d)ᵀ, i.e. the yaw-drive applied first
/// (below); R_IB = Rz(ψ) Ry Rx Rz(ψ_d) needs Rz(ψ_d)ᵀ Rxᵀ Ryᵀ Rz(ψ)ᵀ.
#[test]
fn eq7_printed_rotation_order() {
    for seed in SEEDS {
        let (q, qd, qdd) = generic_state(ChainKind::YawAbove, seed);
        let out = exact(ChainKind::YawAbove, &q, &qd, &qdd, r_paper(), G);
        let (psi_d, phi, theta, psi) = (q[2], q[6], q[7], q[8]);
        let a =
            Vector3::new(qdd[0], qdd[1], 0.0) + Vector3::new(qdd[3], qdd[4], qdd[5]) + gravity();
        let printed = (rz(psi_d) * rx(phi) * ry(theta) * rz(psi)).transpose() * a;
        let in_place = rz(psi_d).transpose()
            * rx(phi).transpose()
            * ry(theta).transpose()
            * rz(psi).transpose()
            * a;
        assert_differ("eq. (7) printed", &printed, &out.f_mrp, GAP);
        assert_close("eq. (7) in place", &in_place, &out.f_mrp, EXACT);
    }
}

/// First line of eq. (8), with a choice of the last Euler-rate vector and
/// of the transposition reading.
fn eq8_first_line(q: &[f64], qd: &[f64], last: Vector3<f64>, in_place: bool) -> Vector3<f64> {
    let (psi_d, phi, theta) = (q[2], q[6], q[7]);
    let t = |m: Vec<Matrix3<f64>>| {
        if in_place {
            m.iter()
                .fold(Matrix3::identity(), |acc, f| acc * f.transpose())
        } else {
            m.iter()
                .fold(Matrix3::identity(), |acc, f| acc * f)
                .transpose()
        }
    };
    Vector3::new(0.0, 0.0, qd[2])
        + rz(psi_d).transpose() * Vector3::new(qd[6], 0.0, 0.0)
        + t(vec![rz(psi_d), rx(phi)]) * Vector3::new(0.0, qd[7], 0.0)
        + t(vec![rz(psi_d), rx(phi), ry(theta)]) * last
}

/// Eq. (8), first line: the last Euler-rate vector is printed [0, ψ̇, ψ̇];
/// it must be [0, 0, ψ̇]. With that fix the line is right in the in-place
/// reading of ᵀ and wrong in the literal one.
#[test]
fn eq8_printed_euler_rate_vector() {
    for seed in SEEDS {
        let (q, qd, qdd) = generic_state(ChainKind::YawAbove, seed);
        let out = exact(ChainKind::YawAbove, &q, &qd, &qdd, r_paper(), G);
        let psi_dot = qd[8];
        let printed_vec = Vector3::new(0.0, psi_dot, psi_dot);
        let fixed_vec = Vector3::new(0.0, 0.0, psi_dot);
        let printed = eq8_first_line(&q, &qd, printed_vec, true);
        assert_differ("eq. (8) [0, ψ̇, ψ̇]", &printed, &out.omega, GAP);
        let literal = eq8_first_line(&q, &qd, fixed_vec, false);
        assert_differ("eq. (8) literal ᵀ", &literal, &out.omega, GAP);
        let corrected = eq8_first_line(&q, &qd, fixed_vec, true);
        assert_close("eq. (8) corrected", &corrected, &out.omega, EXACT);
    }
}

/// Eq. (8), the printed 3×4 matrix acting on [ψ̇_d, φ̇, θ̇, ψ̇], against the
/// corrected matrix derived from R_IB = Rz(ψ) Ry Rx Rz(ψ_d):
/// ω = ψ̇_d e_z + Rz(ψ_d)ᵀ(φ̇ e_x + Rxᵀ θ̇ e_y + Rxᵀ Ryᵀ ψ̇ e_z), i.e.
/// columns e_z, [cψ_d, −sψ_d, 0], [sψ_d cφ, cψ_d cφ, −sφ],
/// [−cψ_d sθ + sψ_d sφ cθ, sψ_d sθ + cψ_d sφ cθ, cφ cθ].
#[test]
fn eq8_printed_euler_rate_matrix() {
    for seed in SEEDS {
        let (q, qd, qdd) = generic_state(ChainKind::YawAbove, seed);
        let out = exact(ChainKind::YawAbove, &q, &qd, &qdd, r_paper(), G);
        let (sd, cd) = q[2].sin_cos();
        let (sp, cp) = q[6].sin_cos();
        let (st, ct) = q[7].sin_cos();
        let rates = nalgebra::Vector4::new(qd[2], qd[6], qd[7], qd[8]);
        #[rustfmt::skip]
        let printed = SMatrix::<f64, 3, 4>::new(
            0.0, cd, sd, -cp * st,
            0.0, -sd, cd * cp, sp,
            1.0, 0.0, -cd * sp, cp * ct,
        );
        #[rustfmt::skip]
        let corrected = SMatrix::<f64, 3, 4>::new(
            0.0, cd, sd * cp, -cd * st + sd * sp * ct,
            0.0, -sd, cd * cp, sd * st + cd * sp * ct,
            1.0, 0.0, -sp, cp * ct,
        );
        assert_differ("eq. (8) printed", &(printed * rates), &out.omega, GAP);
        assert_close("eq. (8) corrected", &(corrected * rates), &out.omega, EXACT);
    }
}

/// Section II-D, the T_BI list: hexapod (Rx Ry Rz(ψ))ᵀ, Ruby Space
/// (Rx Ry Rz(ψ + ψ_d))ᵀ, Sapphire Space (Rz(ψ_d) Rx Ry Rz(ψ))ᵀ. Each is
/// wrong read literally and right read in place, against R_IBᵀ.
#[test]
fn tbi_list_printed_order() {
    for seed in SEEDS {
        for kind in [ChainKind::Hexapod, ChainKind::YawBelow, ChainKind::YawAbove] {
            let (q, qd, qdd) = generic_state(kind, seed);
            let o = kind.hexapod_offset();
            let (phi, theta, psi) = (q[o + 3], q[o + 4], q[o + 5]);
            let factors = match kind {
                ChainKind::Hexapod => vec![rx(phi), ry(theta), rz(psi)],
                ChainKind::YawBelow => vec![rx(phi), ry(theta), rz(psi + q[2])],
                ChainKind::YawAbove => vec![rz(q[2]), rx(phi), ry(theta), rz(psi)],
            };
            let literal = factors
                .iter()
                .fold(Matrix3::identity(), |acc, f| acc * f)
                .transpose();
            let in_place = factors
                .iter()
                .fold(Matrix3::identity(), |acc, f| acc * f.transpose());
            let t_bi = rotation(kind, &q, &qd, &qdd).r.transpose();
            assert_differ(&format!("{kind:?} T_BI literal"), &literal, &t_bi, GAP);
            assert_close(&format!("{kind:?} T_BI in place"), &in_place, &t_bi, EXACT);
        }
    }
}

/// A moving CRP offset (body frame) with non-zero ṙ and r̈, for eq. (11).
fn moving_offset() -> PointTrajectory {
    PointTrajectory {
        p: r_paper(),
        v: Vector3::new(0.3, -0.2, 0.1),
        a: Vector3::new(-0.4, 0.5, 0.7),
    }
}

/// Eq. (11), first line: `d(T_BI ṙ)/dt` must be `d(T_IB ṙ)/dt` (from
/// eq. 10). With T_IB and without the duplicated `T_IB r̈` (next test) the
/// line matches the reference; with T_BI it does not.
#[test]
fn eq11_first_line_differentiates_t_bi() {
    let r = moving_offset();
    for kind in [ChainKind::Hexapod, ChainKind::YawBelow, ChainKind::YawAbove] {
        for seed in SEEDS {
            let (q, qd, qdd) = generic_state(kind, seed);
            let want = f_crp_moving_offset(kind, &q, &qd, &qdd, r, G);
            let t = rotation(kind, &q, &qd, &qdd);
            let a_m = reference::mrp(kind, &q, &qd, &qdd).a;
            let t_bi = t.r.transpose();
            let d_tib_rdot_r = t.r_ddot * r.p + t.r_dot * r.v; // d(Ṫ_IB r)/dt
            let d_tib_rd = t.r_dot * r.v + t.r * r.a; // d(T_IB ṙ)/dt
            let d_tbi_rd = t.r_dot.transpose() * r.v + t_bi * r.a; // d(T_BI ṙ)/dt
            let printed = t_bi * (a_m + d_tib_rdot_r + d_tbi_rd + gravity());
            let corrected = t_bi * (a_m + d_tib_rdot_r + d_tib_rd + gravity());
            assert_differ("eq. (11) line 1, T_BI", &printed, &want, GAP);
            assert_close("eq. (11) line 1, T_IB", &corrected, &want, EXACT);
        }
    }
}

/// Eq. (11), lines 1–2 add `T_IB r̈` a second time (its `d(T ṙ)/dt` already
/// contains it): line 2 reads a_M + T̈ r + 2 Ṫ ṙ + 2 T r̈. The final line,
/// a_M^B + T_BI T̈ r + 2 T_BI Ṫ ṙ + r̈, is right.
#[test]
fn eq11_relative_acceleration_counted_twice() {
    let r = moving_offset();
    for kind in [ChainKind::Hexapod, ChainKind::YawBelow, ChainKind::YawAbove] {
        for seed in SEEDS {
            let (q, qd, qdd) = generic_state(kind, seed);
            let want = f_crp_moving_offset(kind, &q, &qd, &qdd, r, G);
            let t = rotation(kind, &q, &qd, &qdd);
            let out = exact(kind, &q, &qd, &qdd, r.p, G);
            let a_m = reference::mrp(kind, &q, &qd, &qdd).a;
            let t_bi = t.r.transpose();
            let line2 =
                t_bi * (a_m + t.r_ddot * r.p + 2.0 * t.r_dot * r.v + 2.0 * t.r * r.a + gravity());
            assert_differ("eq. (11) line 2", &line2, &want, GAP);
            let last = out.f_mrp + t_bi * t.r_ddot * r.p + 2.0 * t_bi * t.r_dot * r.v + r.a;
            assert_close("eq. (11) last line", &last, &want, EXACT);
        }
    }
}

/// Eq. (12): S(ω) = Ṫ_IB T_IBᵀ is the skew matrix of the INERTIAL angular
/// velocity T_IB ω^B, not of the body rates ω^B used in (15)–(17) and
/// defined by (4), (6), (8). Corrected: S(ω^B) = T_IBᵀ Ṫ_IB, Ṫ_IB = T_IB S(ω^B).
#[test]
fn eq12_printed_tensor_is_inertial_rate() {
    for kind in [ChainKind::Hexapod, ChainKind::YawBelow, ChainKind::YawAbove] {
        for seed in SEEDS {
            let (q, qd, qdd) = generic_state(kind, seed);
            let out = exact(kind, &q, &qd, &qdd, r_paper(), G);
            let t = rotation(kind, &q, &qd, &qdd);
            let printed = t.r_dot * t.r.transpose();
            assert_differ("eq. (12) printed", &vee(&printed), &out.omega, GAP);
            assert_close(
                "eq. (12) = inertial",
                &vee(&printed),
                &(t.r * out.omega),
                EXACT,
            );
            assert_close(
                "eq. (12) body",
                &(t.r.transpose() * t.r_dot),
                &skew(&out.omega),
                EXACT,
            );
            assert_close("Ṫ = T S", &t.r_dot, &(t.r * skew(&out.omega)), EXACT);
        }
    }
}

/// Eq. (14): T̈ = Ṡ T + S² T holds for the inertial S of eq. (12) but not
/// for the body rates the paper then uses; with body rates T̈ = T (Ṡ + S²).
#[test]
fn eq14_printed_second_derivative_needs_body_rates_on_the_right() {
    for kind in [ChainKind::Hexapod, ChainKind::YawBelow, ChainKind::YawAbove] {
        for seed in SEEDS {
            let (q, qd, qdd) = generic_state(kind, seed);
            let out = exact(kind, &q, &qd, &qdd, r_paper(), G);
            let t = rotation(kind, &q, &qd, &qdd);
            let (s, s_dot) = (skew(&out.omega), skew(&out.omega_dot));
            let printed = s_dot * t.r + s * s * t.r;
            assert_differ("eq. (14) with body rates", &printed, &t.r_ddot, GAP);
            let corrected = t.r * (s_dot + s * s);
            assert_close("eq. (14) corrected", &corrected, &t.r_ddot, EXACT);
            // Consistency with eq. (12) as printed: inertial rates
            // ω^I = T ω^B, and ω̇^I = T ω̇^B (since ω^B × ω^B = 0).
            let (si, si_dot) = (skew(&(t.r * out.omega)), skew(&(t.r * out.omega_dot)));
            let inertial = si_dot * t.r + si * si * t.r;
            assert_close("eq. (14) inertial", &inertial, &t.r_ddot, EXACT);
        }
    }
}

/// Eqs. (15)–(17) are right with the BODY rates (the paper's ω^B_C), and
/// wrong with the inertial S(ω) that eq. (12) literally defines.
#[test]
fn eq17_holds_with_body_rates_only() {
    for kind in [ChainKind::Hexapod, ChainKind::YawBelow, ChainKind::YawAbove] {
        for seed in SEEDS {
            let (q, qd, qdd) = generic_state(kind, seed);
            let r = r_paper();
            let out = exact(kind, &q, &qd, &qdd, r, G);
            let want = out.f_crp - out.f_mrp;
            let delta = |w: Vector3<f64>, wd: Vector3<f64>| skew(&wd) * r + skew(&w) * skew(&w) * r;
            assert_close(
                "eq. (17) body",
                &delta(out.omega, out.omega_dot),
                &want,
                EXACT,
            );
            let r_ib = out.r_ib;
            let inertial = delta(r_ib * out.omega, r_ib * out.omega_dot);
            assert_differ("eq. (17) inertial", &inertial, &want, GAP);
        }
    }
}
