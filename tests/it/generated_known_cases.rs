//! Hand-derived closed forms through the generated preset chains
//! (`presets`, via the module table in `generated/`), and the MRP as
//! the CRP of a zero offset (`Chain::with_crp_offset`).
//!
//! Tolerance `VALUE = 1e-12` absolute on O(10) outputs: both sides are a few
//! flops on values ≤ 10 (round-off ~1e-15).

use crate::reference;

use crate::generated;

use generated::{kind, module, Module};
use kinematics_gen::{Preset, TapeChain, Variant};
use nalgebra::{Matrix3, Vector3};
use reference::{assert_close, rot, Axis, Rng};

const VALUE: f64 = 1e-12;

struct Out {
    f_crp: Vector3<f64>,
    f_mrp: Vector3<f64>,
    omega: Vector3<f64>,
    omega_dot: Vector3<f64>,
    p: Vector3<f64>,
    r_ib: Matrix3<f64>,
}

fn run(m: &Module, q: &[f64], qd: &[f64], qdd: &[f64]) -> Out {
    let o = (m.eval)(q, qd, qdd);
    let v = |i: usize| Vector3::new(o[i], o[i + 1], o[i + 2]);
    let (p, r) = (m.pose)(q);
    Out {
        f_crp: v(0),
        f_mrp: v(3),
        omega: v(6),
        omega_dot: v(9),
        p: Vector3::from(p),
        r_ib: Matrix3::from_row_slice(&r),
    }
}

/// A state vector of `m` that is zero except for the named DoFs.
fn state(m: &Module, values: &[(&str, f64)]) -> Vec<f64> {
    let mut x = vec![0.0; m.dof()];
    for (name, v) in values {
        let i = m.dof_names.iter().position(|n| n == name).unwrap();
        x[i] = *v;
    }
    x
}

fn exact(preset: Preset) -> Module {
    module(preset, Variant::Exact)
}

/// Tilt at rest: `R_IB = Ry(θ)`, `f = Ry(θ)ᵀ [0, 0, g] = g [−sin θ, 0, cos θ]`
/// at MRP and CRP alike (no rates). Positive pitch is nose down; the felt
/// force points backwards, as when braking (tilt coordination). The
/// small-angle variant gives `g [−θ, 0, 1]`.
#[test]
fn pitch_at_rest_tilts_gravity_backwards() {
    for &preset in Preset::ALL {
        for theta in [-0.3, 0.1, 0.3] {
            let (e, s) = (exact(preset), module(preset, Variant::SmallAngle));
            let q = state(&e, &[("theta", theta)]);
            let zero = vec![0.0; e.dof()];
            let g = e.gravity;
            let out = run(&e, &q, &zero, &zero);
            let want = g * Vector3::new(-theta.sin(), 0.0, theta.cos());
            assert_close("f_mrp", &out.f_mrp, &want, VALUE);
            assert_close("f_crp", &out.f_crp, &want, VALUE);
            assert_close("omega", &out.omega, &Vector3::zeros(), VALUE);
            assert_close("omega_dot", &out.omega_dot, &Vector3::zeros(), VALUE);
            assert_close("R_IB", &out.r_ib, &rot(Axis::Y, theta), VALUE);
            let small = run(&s, &q, &zero, &zero);
            let want = g * Vector3::new(-theta, 0.0, 1.0);
            assert_close("small-angle f_crp", &small.f_crp, &want, VALUE);
        }
    }
}

/// Roll at rest: `f = Rx(φ)ᵀ [0, 0, g] = g [0, sin φ, cos φ]`; positive roll
/// lifts the left side, the felt force points left.
#[test]
fn roll_at_rest_tilts_gravity_left() {
    for &preset in Preset::ALL {
        for phi in [-0.3, 0.1, 0.3] {
            let e = exact(preset);
            let q = state(&e, &[("phi", phi)]);
            let zero = vec![0.0; e.dof()];
            let out = run(&e, &q, &zero, &zero);
            let want = e.gravity * Vector3::new(0.0, phi.sin(), phi.cos());
            assert_close("f_mrp", &out.f_mrp, &want, VALUE);
            assert_close("f_crp", &out.f_crp, &want, VALUE);
            assert_close("R_IB", &out.r_ib, &rot(Axis::X, phi), VALUE);
        }
    }
}

/// Yaw at a constant rate Ω about a vertical axis, everything else at rest,
/// roll and pitch zero: `R_IB = Rz(ψ_tot(t))`, `ω = [0, 0, Ω]`, `ω̇ = 0`. A
/// point at body coordinates `b` from the yaw axis has
/// `p̈ = R̈z b = −Ω² Rz [b_x, b_y, 0]`, so in the BODY frame
/// `f = Rzᵀ (p̈ + g e_z) = [−Ω² b_x, −Ω² b_y, g]`: centripetal, pointing from
/// the point to the axis, constant in the body frame (it rotates in the
/// inertial one). Ruby Space (yaw-drive below): the axis is the tripod's,
/// `b_MRP = p_h`, `b_CRP = p_h + r`. Sapphire Space (yaw-drive above) and the
/// hexapod's own yaw: the axis passes through the MRP, `b_MRP = 0`,
/// `b_CRP = r`.
#[test]
fn constant_rate_yaw_gives_body_frame_centripetal_force() {
    let p_h = [0.2, -0.15, 0.1];
    let cases = [
        (Preset::RubySpace, "psi_d", 0.5, true),
        (Preset::SapphireSpace, "psi_d", 1.0, false),
        (Preset::Hexapod, "psi", 0.5, false),
    ];
    for (preset, yaw, rate, axis_below) in cases {
        let e = exact(preset);
        let r = Vector3::from(e.crp_offset);
        let g = e.gravity;
        for angle in [-0.3, 0.0, 0.25] {
            let mut at = vec![
                (yaw, angle),
                ("x_h", p_h[0]),
                ("y_h", p_h[1]),
                ("z_h", p_h[2]),
            ];
            if e.has_drive() {
                at.extend([("x_d", 0.4), ("y_d", -0.3)]);
            }
            let q = state(&e, &at);
            let qd = state(&e, &[(yaw, rate)]);
            let qdd = vec![0.0; e.dof()];
            let out = run(&e, &q, &qd, &qdd);
            let b_mrp = if axis_below {
                Vector3::from(p_h)
            } else {
                Vector3::zeros()
            };
            let centripetal =
                |b: Vector3<f64>| Vector3::new(-rate * rate * b.x, -rate * rate * b.y, g);
            assert_close("omega", &out.omega, &Vector3::new(0.0, 0.0, rate), VALUE);
            assert_close("omega_dot", &out.omega_dot, &Vector3::zeros(), VALUE);
            assert_close("f_mrp", &out.f_mrp, &centripetal(b_mrp), VALUE);
            assert_close("f_crp", &out.f_crp, &centripetal(b_mrp + r), VALUE);
            assert_close("R_IB", &out.r_ib, &rot(Axis::Z, angle), VALUE);
        }
    }
}

/// Pure translations (angles constant, hexapod level, no rates of angles):
/// `ω = ω̇ = 0`, `f_C = f_M = R_IBᵀ (p̈ + g e_z)`. Hexapod and Sapphire
/// Space with `ψ_d = 0`: `f = a_d + a_h + g e_z`, `p = p_d + p_h`. Ruby Space
/// with a constant `ψ_d`: `p = p_d + Rz(ψ_d) p_h`, `f = Rz(ψ_d)ᵀ a_d + a_h + g e_z`
/// (the hexapod translates in the tripod frame).
#[test]
fn pure_translations() {
    let (p_d, a_d) = ([0.5, -0.4], [1.5, -2.0]);
    let (p_h, v_h, a_h) = ([0.1, 0.2, -0.1], [0.3, -0.2, 0.1], [-1.0, 2.0, 3.0]);
    for &preset in Preset::ALL {
        let e = exact(preset);
        let psi_d = if preset == Preset::RubySpace {
            0.3
        } else {
            0.0
        };
        let with_drive = |hex: [f64; 3], drive: [f64; 2], yaw: f64| {
            let mut v = vec![("x_h", hex[0]), ("y_h", hex[1]), ("z_h", hex[2])];
            if e.has_drive() {
                v.extend([("x_d", drive[0]), ("y_d", drive[1]), ("psi_d", yaw)]);
            }
            state(&e, &v)
        };
        let q = with_drive(p_h, p_d, psi_d);
        let qd = with_drive(v_h, [0.7, 0.2], 0.0);
        let qdd = with_drive(a_h, a_d, 0.0);
        let out = run(&e, &q, &qd, &qdd);
        let drive = |x: [f64; 2]| {
            if !e.has_drive() {
                Vector3::zeros()
            } else {
                Vector3::new(x[0], x[1], 0.0)
            }
        };
        let rz = rot(Axis::Z, psi_d);
        let f = rz.transpose() * drive(a_d) + Vector3::from(a_h) + e.gravity * Vector3::z();
        let p = drive(p_d) + rz * Vector3::from(p_h);
        assert_close("f_mrp", &out.f_mrp, &f, VALUE);
        assert_close("f_crp", &out.f_crp, &f, VALUE);
        assert_close("omega", &out.omega, &Vector3::zeros(), VALUE);
        assert_close("omega_dot", &out.omega_dot, &Vector3::zeros(), VALUE);
        assert_close("p", &out.p, &p, VALUE);
        assert_close("R_IB", &out.r_ib, &rz, VALUE);
    }
}

/// With a zero CRP offset the CRP is the MRP: `f_crp == f_mrp` bit for bit,
/// and the zero-offset chain's `[f_crp, ω]` and its Jacobian are the
/// generated MRP outputs and MRP Jacobian, bit for bit, in every variant.
#[test]
fn zero_offset_crp_is_the_mrp() {
    for &preset in Preset::ALL {
        for &variant in Variant::ALL {
            let m = module(preset, variant);
            let chain = preset.chain().with_crp_offset([0.0; 3]);
            let mut tape = TapeChain::new(&chain, variant).unwrap();
            assert_eq!(tape.pattern().col_ptr(), m.mrp_jac.col_ptr);
            assert_eq!(tape.pattern().row_idx(), m.mrp_jac.row_idx);
            let mut rng = Rng::new(60);
            for _ in 0..100 {
                let [q, qd, qdd] = m.state(&mut rng);
                let out = tape.eval(&q, &qd, &qdd);
                assert_eq!(out.f_crp.map(f64::to_bits), out.f_mrp.map(f64::to_bits));
                let (mut y, mut jac) = ([0.0; 6], vec![0.0; m.mrp_jac.nnz]);
                assert!(tape.eval_with_jacobian(&q, &qd, &qdd, &mut y, &mut jac));
                let (want_y, want_jac) = (m.eval_mrp_with_jacobian)(&q, &qd, &qdd);
                let bits = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(&y), bits(&want_y), "{preset}/{variant}");
                assert_eq!(bits(&jac), bits(&want_jac), "{preset}/{variant}");
                // And the nonzero offset really moves the CRP.
                let full = (m.eval)(&q, &qd, &qdd);
                assert!((0..3).any(|i| full[i] != full[i + 3]), "{preset}/{variant}");
            }
            assert_eq!(kind(preset).dof(), m.dof());
        }
    }
}
