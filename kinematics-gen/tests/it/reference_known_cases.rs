//! The hand-written reference (tests/reference) against closed forms derived
//! by hand, against itself by independent routes (eq. 16 vs the direct CRP
//! acceleration), and against finite differences along smooth trajectories.
//!
//! Round-off tolerance: the reference does a few dozen flops on values of
//! order 10 (g = 9.81), so algebraically equal results agree to ~1e-14;
//! `EXACT = 1e-12` leaves a margin of 100 and is still ~1e10 below every
//! effect the tests distinguish.

use crate::reference;

use nalgebra::{Matrix3, Vector3};
use reference::{
    assert_close, assert_differ, exact, generic_state, paper_f_mrp_yaw_below, rot, sinusoid_state,
    skew, Axis, ChainKind, Outputs,
};

const G: f64 = 9.81;
const EXACT: f64 = 1e-12;
const CHAINS: [ChainKind; 3] = [ChainKind::Hexapod, ChainKind::YawBelow, ChainKind::YawAbove];
/// The paper's CRP offset (Section II-B).
fn r_paper() -> Vector3<f64> {
    Vector3::new(-0.185, 0.40, 1.4)
}
fn ez() -> Vector3<f64> {
    Vector3::z()
}

fn at_rest(kind: ChainKind, q: &[f64]) -> Outputs {
    let zero = vec![0.0; kind.dof()];
    exact(kind, q, &zero, &zero, r_paper(), G)
}

/// Pitch at rest: R_IB = Ry(θ), Ry(θ)ᵀ = [[c,0,−s],[0,1,0],[s,0,c]], so
/// f = Ry(θ)ᵀ [0,0,g] = g [−sin θ, 0, cos θ]. Positive θ turns x (forward)
/// towards −z (nose down), and the felt specific force points backwards, as
/// under braking: tilt coordination. No rates, so f_C = f_M and ω = ω̇ = 0.
#[test]
fn pitch_at_rest_tilts_gravity_into_minus_x() {
    for theta in [-0.4, 0.1, 0.3, 1.0] {
        let out = at_rest(ChainKind::Hexapod, &[0.0, 0.0, 0.0, 0.0, theta, 0.0]);
        let want = G * Vector3::new(-theta.sin(), 0.0, theta.cos());
        assert_close("f_mrp", &out.f_mrp, &want, EXACT);
        assert_close("f_crp", &out.f_crp, &want, EXACT);
        assert_close("omega", &out.omega, &Vector3::zeros(), EXACT);
        assert_close("omega_dot", &out.omega_dot, &Vector3::zeros(), EXACT);
    }
}

/// Roll at rest: Rx(φ)ᵀ = [[1,0,0],[0,c,s],[0,−s,c]], so
/// f = Rx(φ)ᵀ [0,0,g] = g [0, sin φ, cos φ]. Positive φ lifts y (left) up,
/// and the felt specific force points left.
#[test]
fn roll_at_rest_tilts_gravity_into_plus_y() {
    for phi in [-0.4, 0.1, 0.3, 1.0] {
        let out = at_rest(ChainKind::Hexapod, &[0.0, 0.0, 0.0, phi, 0.0, 0.0]);
        let want = G * Vector3::new(0.0, phi.sin(), phi.cos());
        assert_close("f_mrp", &out.f_mrp, &want, EXACT);
        assert_close("f_crp", &out.f_crp, &want, EXACT);
    }
}

/// Yaw at rest does not tilt gravity: Rz(ψ)ᵀ e_z = e_z, in every chain and
/// for both yaw angles, with the hexapod displaced anywhere.
#[test]
fn yaw_at_rest_leaves_gravity_vertical() {
    let want = G * ez();
    for psi in [-2.0, 0.5, 3.0] {
        let hex = at_rest(ChainKind::Hexapod, &[0.1, -0.2, 0.3, 0.0, 0.0, psi]);
        assert_close("hexapod f", &hex.f_crp, &want, EXACT);
        for kind in [ChainKind::YawBelow, ChainKind::YawAbove] {
            let out = at_rest(kind, &[1.0, -2.0, psi, 0.1, -0.2, 0.3, 0.0, 0.0, -psi]);
            assert_close("f_mrp", &out.f_mrp, &want, EXACT);
            assert_close("f_crp", &out.f_crp, &want, EXACT);
        }
    }
}

/// Pure yaw-drive rotation at constant rate Ω: ψ_d = Ω t, everything else
/// constant. R_IB = Rz(Ωt) (hexapod angles zero), ω = [0, 0, Ω], ω̇ = 0.
/// A point fixed in the rotating frame at body coordinates b has
/// p̈ = Ω² Rz''(Ωt) b = −Ω² Rz(Ωt) [b_x, b_y, 0] (Rz'' = −Rz·diag(1,1,0)),
/// so in the BODY frame f = Rzᵀ(p̈ + g e_z) = −Ω² [b_x, b_y, 0] + g e_z:
/// the centripetal term points from the point towards the yaw axis and is
/// constant in the body frame (in the inertial frame it rotates with Ωt).
/// CRP: b = r. MRP: yaw-drive below, b = p_h (the hexapod offset rotates with
/// the tripod); yaw-drive above, the MRP sits on the axis, b = 0.
#[test]
fn constant_rate_yaw_drive_gives_body_fixed_centripetal_force() {
    let omega = 0.7;
    let p_h = Vector3::new(0.3, -0.5, 1.1);
    let r = r_paper();
    let centripetal = |b: Vector3<f64>| -omega * omega * Vector3::new(b.x, b.y, 0.0) + G * ez();
    for t in [0.0, 1.3, 4.0, 9.7] {
        let q = [2.0, -1.0, omega * t, p_h.x, p_h.y, p_h.z, 0.0, 0.0, 0.0];
        let qd = [0.0, 0.0, omega, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        let qdd = [0.0; 9];
        for (kind, b_mrp) in [
            (ChainKind::YawBelow, p_h),
            (ChainKind::YawAbove, Vector3::zeros()),
        ] {
            let out = exact(kind, &q, &qd, &qdd, r, G);
            assert_close("omega", &out.omega, &(omega * ez()), EXACT);
            assert_close("omega_dot", &out.omega_dot, &Vector3::zeros(), EXACT);
            assert_close("f_mrp", &out.f_mrp, &centripetal(b_mrp), EXACT);
            assert_close("f_crp", &out.f_crp, &centripetal(b_mrp + r), EXACT);
        }
        // The paper's eq. (5) ignores the tripod rotation: no centripetal term.
        let paper = paper_f_mrp_yaw_below(&q, &qd, &qdd, G);
        assert_close("paper f_mrp", &paper, &(G * ez()), EXACT);
    }
}

/// Pure translation accelerations with constant attitude: Ṙ = R̈ = 0, so
/// ω = ω̇ = 0, f_C = f_M = R_IBᵀ(p̈ + g e_z). With the hexapod level:
/// hexapod f = a_h + g e_z; yaw-drive above f = Rz(ψ_d)ᵀ(a_d + a_h + g e_z);
/// yaw-drive below p̈ = a_d + Rz(ψ_d) a_h, f = Rz(ψ_d)ᵀ a_d + a_h + g e_z.
#[test]
fn pure_translation_accelerations() {
    let a_d = Vector3::new(0.8, -1.7, 0.0);
    let a_h = Vector3::new(-0.6, 0.9, 1.3);
    let psi_d = 0.4;
    let rzt = rot(Axis::Z, psi_d).transpose();
    let hex = exact(
        ChainKind::Hexapod,
        &[0.1, 0.2, 0.3, 0.0, 0.0, 0.0],
        &[0.5, -0.5, 0.2, 0.0, 0.0, 0.0],
        &[a_h.x, a_h.y, a_h.z, 0.0, 0.0, 0.0],
        r_paper(),
        G,
    );
    let q = [1.0, 2.0, psi_d, 0.1, 0.2, 0.3, 0.0, 0.0, 0.0];
    let qd = [0.3, 0.1, 0.0, 0.5, -0.5, 0.2, 0.0, 0.0, 0.0];
    let qdd = [a_d.x, a_d.y, 0.0, a_h.x, a_h.y, a_h.z, 0.0, 0.0, 0.0];
    let above = exact(ChainKind::YawAbove, &q, &qd, &qdd, r_paper(), G);
    let below = exact(ChainKind::YawBelow, &q, &qd, &qdd, r_paper(), G);
    for (what, out, want) in [
        ("hexapod", hex, a_h + G * ez()),
        ("yaw above", above, rzt * (a_d + a_h + G * ez())),
        ("yaw below", below, rzt * a_d + a_h + G * ez()),
    ] {
        assert_close(what, &out.f_mrp, &want, EXACT);
        assert_close(what, &out.f_crp, &want, EXACT);
        assert_close(what, &out.omega, &Vector3::zeros(), EXACT);
        assert_close(what, &out.omega_dot, &Vector3::zeros(), EXACT);
    }
}

/// With ψ̇_d = ψ̈_d = 0 the tripod frame does not rotate, so eq. (5) is exact:
/// R_IBᵀ p̈ = R_hexᵀ Rz(ψ_d)ᵀ (a_d + Rz(ψ_d) a_h) = R_hexᵀ (a_h + Rz(ψ_d)ᵀ a_d).
#[test]
fn paper_and_exact_yaw_below_agree_for_constant_yaw_drive() {
    for seed in 0..20 {
        let (q, mut qd, mut qdd) = generic_state(ChainKind::YawBelow, seed);
        qd[2] = 0.0;
        qdd[2] = 0.0;
        let out = exact(ChainKind::YawBelow, &q, &qd, &qdd, r_paper(), G);
        let paper = paper_f_mrp_yaw_below(&q, &qd, &qdd, G);
        assert_close("paper vs exact", &paper, &out.f_mrp, EXACT);
    }
}

/// With a rotating tripod, exact − paper = R_IBᵀ(R̈z p_h + 2 Ṙz ṗ_h). Using
/// Rzᵀ Ṙz = ψ̇_d S(e_z) and Rzᵀ R̈z = ψ̇_d² S(e_z)² + ψ̈_d S(e_z), this is
/// R_hexᵀ (ψ̇_d² e_z×(e_z×p_h) + ψ̈_d e_z×p_h + 2 ψ̇_d e_z×ṗ_h):
/// centripetal, tangential and Coriolis terms, here with cross products
/// instead of the reference's matrices.
#[test]
fn paper_and_exact_yaw_below_differ_by_rotating_frame_terms() {
    for seed in 0..20 {
        let (q, qd, qdd) = generic_state(ChainKind::YawBelow, seed);
        let out = exact(ChainKind::YawBelow, &q, &qd, &qdd, r_paper(), G);
        let paper = paper_f_mrp_yaw_below(&q, &qd, &qdd, G);
        let r_hex = rot(Axis::Z, q[8]) * rot(Axis::Y, q[7]) * rot(Axis::X, q[6]);
        let p_h = Vector3::new(q[3], q[4], q[5]);
        let v_h = Vector3::new(qd[3], qd[4], qd[5]);
        let (w, wd) = (qd[2], qdd[2]);
        let terms = w * w * ez().cross(&ez().cross(&p_h))
            + wd * ez().cross(&p_h)
            + 2.0 * w * ez().cross(&v_h);
        let diff = out.f_mrp - paper;
        assert_close("exact - paper", &diff, &(r_hex.transpose() * terms), EXACT);
        assert_differ("exact vs paper", &out.f_mrp, &paper, 1e-3);
    }
}

/// Hexapod outputs plus a non-rotating xy-drive: p += [x_d, y_d, 0], the
/// attitude and rates unchanged, f += R_IBᵀ [ẍ_d, ÿ_d, 0] at MRP and CRP.
fn hexapod_plus_xy(q9: &[f64], qd9: &[f64], qdd9: &[f64]) -> Outputs {
    let hex = exact(
        ChainKind::Hexapod,
        &q9[3..],
        &qd9[3..],
        &qdd9[3..],
        r_paper(),
        G,
    );
    let extra = hex.r_ib.transpose() * Vector3::new(qdd9[0], qdd9[1], 0.0);
    Outputs {
        p_mrp: hex.p_mrp + Vector3::new(q9[0], q9[1], 0.0),
        f_mrp: hex.f_mrp + extra,
        f_crp: hex.f_crp + extra,
        ..hex
    }
}

/// With ψ_d ≡ 0 both nine-DoF chains reduce to a hexapod on an xy-drive:
/// Rz(0) = I removes the yaw-drive from R_IB and from the tripod frame.
#[test]
fn nine_dof_chains_with_zero_yaw_drive_equal_hexapod_plus_xy() {
    for kind in [ChainKind::YawBelow, ChainKind::YawAbove] {
        for seed in 0..20 {
            let (mut q, mut qd, mut qdd) = generic_state(kind, seed);
            (q[2], qd[2], qdd[2]) = (0.0, 0.0, 0.0);
            let out = exact(kind, &q, &qd, &qdd, r_paper(), G);
            let want = hexapod_plus_xy(&q, &qd, &qdd);
            assert_close("p_mrp", &out.p_mrp, &want.p_mrp, EXACT);
            assert_close("r_ib", &out.r_ib, &want.r_ib, EXACT);
            assert_close("omega", &out.omega, &want.omega, EXACT);
            assert_close("omega_dot", &out.omega_dot, &want.omega_dot, EXACT);
            assert_close("f_mrp", &out.f_mrp, &want.f_mrp, EXACT);
            assert_close("f_crp", &out.f_crp, &want.f_crp, EXACT);
        }
    }
}

/// R_IB is a rotation (RᵀR = I, det R = 1) and RᵀṘ is skew-symmetric (the
/// derivative of RᵀR = I), at generic states of every chain.
#[test]
fn attitude_is_orthonormal_and_body_rate_matrix_is_skew() {
    for kind in CHAINS {
        for seed in 0..50 {
            let (q, qd, qdd) = generic_state(kind, seed);
            let rt = reference::rotation(kind, &q, &qd, &qdd);
            let s = rt.r.transpose() * rt.r_dot;
            assert_close(
                "RᵀR",
                &(rt.r.transpose() * rt.r),
                &Matrix3::identity(),
                EXACT,
            );
            assert!((rt.r.determinant() - 1.0).abs() < EXACT, "det R");
            assert_close("S + Sᵀ", &(s + s.transpose()), &Matrix3::zeros(), EXACT);
            let out = exact(kind, &q, &qd, &qdd, r_paper(), G);
            assert_close("S = skew(omega)", &s, &skew(&out.omega), EXACT);
        }
    }
}

/// Eq. (16) with a constant offset, f_C − f_M = ω̇×r + ω×(ω×r), against the
/// reference's direct route f_C = R_IBᵀ(p̈ + R̈ r + g e_z).
#[test]
fn crp_force_matches_eq16() {
    for kind in CHAINS {
        for seed in 0..50 {
            let (q, qd, qdd) = generic_state(kind, seed);
            let r = r_paper();
            let out = exact(kind, &q, &qd, &qdd, r, G);
            let eq16 = out.f_mrp + out.omega_dot.cross(&r) + out.omega.cross(&out.omega.cross(&r));
            assert_close("f_crp vs eq16", &out.f_crp, &eq16, EXACT);
        }
    }
}

/// A smooth generic trajectory: q_i = A_i sin(w_i t + φ_i) with angles up to
/// ~1 rad and frequencies 0.3–1.3 rad/s, so that no term vanishes.
fn trajectory(kind: ChainKind, t: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let n = kind.dof();
    let (amps, _, _) = generic_state(kind, 1000);
    let w: Vec<f64> = (0..n).map(|i| 0.3 + 0.1 * ((i * 7) % 11) as f64).collect();
    let phases: Vec<f64> = (0..n).map(|i| 0.9 * i as f64).collect();
    sinusoid_state(&amps, &w, &phases, t)
}

fn outputs_along(kind: ChainKind, t: f64) -> Outputs {
    let (q, qd, qdd) = trajectory(kind, t);
    exact(kind, &q, &qd, &qdd, r_paper(), G)
}

const TIMES: [f64; 5] = [0.0, 0.7, 2.9, 6.1, 13.3];

/// ω̇ against the central difference (ω(t+h) − ω(t−h)) / 2h, h = 1e-4.
/// Truncation h²/6·|ω'''| with |ω'''| ≲ 10 (rates ~1.5 rad/s, frequencies
/// ≤ 1.3 rad/s) is ≲ 2e-8; round-off 1e-16·|ω|/h ≲ 1e-11. Tolerance 1e-6.
#[test]
fn omega_dot_matches_finite_difference_of_omega() {
    let h = 1e-4;
    for kind in CHAINS {
        for t in TIMES {
            let fd =
                (outputs_along(kind, t + h).omega - outputs_along(kind, t - h).omega) / (2.0 * h);
            assert_close("omega_dot", &outputs_along(kind, t).omega_dot, &fd, 1e-6);
        }
    }
}

/// ω against the attitude alone: S(ω) ≈ Rᵀ (R(t+h) − R(t−h)) / 2h, h = 1e-4,
/// error bound as above. Checks the hand-written Ṙ via positions only.
#[test]
fn omega_matches_finite_difference_of_attitude() {
    let h = 1e-4;
    for kind in CHAINS {
        for t in TIMES {
            let out = outputs_along(kind, t);
            let r_dot =
                (outputs_along(kind, t + h).r_ib - outputs_along(kind, t - h).r_ib) / (2.0 * h);
            assert_close(
                "S(omega)",
                &(out.r_ib.transpose() * r_dot),
                &skew(&out.omega),
                1e-6,
            );
        }
    }
}

/// f_M and f_C against second central differences of the positions p(t) and
/// p_C(t) = p(t) + R_IB(t) r: f ≈ R_IBᵀ((x(t+h) − 2x(t) + x(t−h))/h² + g e_z).
/// h = 1e-3: truncation h²/12·|x''''| with |x''''| ≲ 100 (positions ≲ 4 m,
/// frequencies ≤ 1.3 rad/s, products of several sinusoids) is ≲ 1e-5;
/// round-off 4·1e-16·|x|/h² ≲ 2e-9. Tolerance 1e-5.
#[test]
fn specific_force_matches_second_difference_of_position() {
    let h = 1e-3;
    let r = r_paper();
    for kind in CHAINS {
        for t in TIMES {
            let [before, now, after] = [t - h, t, t + h].map(|s| outputs_along(kind, s));
            let accel = |x: fn(&Outputs, Vector3<f64>) -> Vector3<f64>| {
                (x(&after, r) - 2.0 * x(&now, r) + x(&before, r)) / (h * h)
            };
            let a_m = accel(|o, _| o.p_mrp);
            let a_c = accel(|o, r| o.p_mrp + o.r_ib * r);
            let rt = now.r_ib.transpose();
            assert_close("f_mrp", &now.f_mrp, &(rt * (a_m + G * ez())), 1e-5);
            assert_close("f_crp", &now.f_crp, &(rt * (a_c + G * ez())), 1e-5);
        }
    }
}
