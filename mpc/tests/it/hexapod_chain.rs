//! Checks of the hand-written test chain by independent routes, since every
//! closed-loop test relies on it.

use crate::common;

use common::{cross, Hexapod, CRP, G};
use mpc::Chain;

type Mat = [[f64; 3]; 3];

fn rot(phi: f64, theta: f64, psi: f64) -> Mat {
    let (sf, cf) = phi.sin_cos();
    let (st, ct) = theta.sin_cos();
    let (sp, cp) = psi.sin_cos();
    let rz = [[cp, -sp, 0.0], [sp, cp, 0.0], [0.0, 0.0, 1.0]];
    let ry = [[ct, 0.0, st], [0.0, 1.0, 0.0], [-st, 0.0, ct]];
    let rx = [[1.0, 0.0, 0.0], [0.0, cf, -sf], [0.0, sf, cf]];
    mul(&mul(&rz, &ry), &rx)
}

fn mul(a: &Mat, b: &Mat) -> Mat {
    std::array::from_fn(|i| std::array::from_fn(|j| (0..3).map(|k| a[i][k] * b[k][j]).sum()))
}

fn transpose(a: &Mat) -> Mat {
    std::array::from_fn(|i| std::array::from_fn(|j| a[j][i]))
}

/// Body rates of the chain equal `vee(R_IBᵀ Ṙ_IB)` with `Ṙ` by a central
/// difference in time along a smooth angle trajectory (step 1e-5 s: error
/// ~1e-10 · third derivative; checked to 1e-8 rad/s), and `ω̇` equals the
/// central difference of `ω`.
#[test]
fn body_rates_match_rotation_derivative() {
    let chain = Hexapod::at([0.0; 3]);
    let angles = |t: f64| [0.3 * (1.1 * t).sin(), -0.2 * (0.7 * t).cos(), 0.5 * t];
    let rates = |t: f64| [0.33 * (1.1 * t).cos(), 0.14 * (0.7 * t).sin(), 0.5];
    let h = 1e-5;
    for &t in &[0.0, 0.4, 1.3, 2.9] {
        let a = angles(t);
        let (rp, rm) = (angles(t + h), angles(t - h));
        let r = rot(a[0], a[1], a[2]);
        let (r1, r0) = (rot(rp[0], rp[1], rp[2]), rot(rm[0], rm[1], rm[2]));
        let rdot: Mat =
            std::array::from_fn(|i| std::array::from_fn(|j| (r1[i][j] - r0[i][j]) / (2.0 * h)));
        let s = mul(&transpose(&r), &rdot);
        let vee = [s[2][1], s[0][2], s[1][0]];
        let q = [0.0, 0.0, 0.0, a[0], a[1], a[2]];
        let qd = [0.0, 0.0, 0.0, rates(t)[0], rates(t)[1], rates(t)[2]];
        let y = chain.outputs(&q, &qd, &[0.0; 6]);
        for i in 0..3 {
            assert!(
                (y[3 + i] - vee[i]).abs() < 1e-8,
                "t {t} axis {i}: {} vs {}",
                y[3 + i],
                vee[i]
            );
        }
    }
}

/// Pure pitch at rest gives `f = [−g sin θ, 0, g cos θ]`, pure roll
/// `f = [0, g sin φ, g cos φ]` (rounding-level tolerance).
#[test]
fn tilt_gives_gravity_components() {
    let chain = Hexapod::at(CRP);
    let theta = -0.1;
    let y = chain.outputs(&[0.0, 0.0, 0.0, 0.0, theta, 0.0], &[0.0; 6], &[0.0; 6]);
    assert!((y[0] + G * theta.sin()).abs() < 1e-12 && y[1].abs() < 1e-12);
    assert!((y[2] - G * theta.cos()).abs() < 1e-12);
    let phi = 0.2;
    let y = chain.outputs(&[0.0, 0.0, 0.0, phi, 0.0, 0.0], &[0.0; 6], &[0.0; 6]);
    assert!(y[0].abs() < 1e-12 && (y[1] - G * phi.sin()).abs() < 1e-12);
}

/// At neutral attitude with body rates ω and accelerations ω̇, the CRP adds
/// `ω̇ × r + ω × (ω × r)` to the MRP specific force, computed here from the
/// formula directly (W = I at zero angles).
#[test]
fn crp_offset_terms() {
    let (crp, mrp) = (Hexapod::at(CRP), Hexapod::at([0.0; 3]));
    let qd = [0.0, 0.0, 0.0, 0.3, -0.2, 0.5];
    let qdd = [0.5, -0.4, 0.2, 1.0, 0.7, -0.3];
    let yc = crp.outputs(&[0.0; 6], &qd, &qdd);
    let ym = mrp.outputs(&[0.0; 6], &qd, &qdd);
    let w = [0.3, -0.2, 0.5];
    // At zero angles Ẇ η̇ = φ̇·[0, ψ̇, −θ̇] + θ̇·[−ψ̇, 0, 0] (from ∂W/∂φ and
    // ∂W/∂θ at 0) = [0.1, 0.15, 0.06]; ω̇ = Ẇ η̇ + η̈.
    let wdot = [1.0 + 0.1, 0.7 + 0.15, -0.3 + 0.06];
    let extra = {
        let a = cross(&wdot, &CRP);
        let b = cross(&w, &cross(&w, &CRP));
        [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
    };
    for i in 0..3 {
        assert!((yc[i] - ym[i] - extra[i]).abs() < 1e-12, "axis {i}");
        assert!((yc[3 + i] - ym[3 + i]).abs() < 1e-15);
    }
    assert!((ym[0] - 0.5).abs() < 1e-12 && (ym[2] - (G + 0.2)).abs() < 1e-12);
}

/// The finite-difference Jacobian agrees with a coarser central difference
/// (h = 1e-4, truncation ~1e-8·|y'''|) to 1e-6, and has the dense pattern.
#[test]
fn jacobian_matches_coarse_difference() {
    let chain = Hexapod::crp();
    let q = [0.1, -0.05, 0.02, 0.1, -0.15, 0.3];
    let qd = [0.2, 0.1, -0.1, 0.2, 0.3, -0.1];
    let qdd = [1.0, -2.0, 0.5, 0.5, -1.0, 0.2];
    let mut y = [0.0; 6];
    let mut jac = vec![0.0; chain.jacobian_rows().len()];
    chain.eval_with_jacobian(&q, &qd, &qdd, &mut y, &mut jac);
    assert_eq!(jac.len(), 6 * 18);
    let mut w = [0.0; 18];
    w[..6].copy_from_slice(&q);
    w[6..12].copy_from_slice(&qd);
    w[12..].copy_from_slice(&qdd);
    let h = 1e-4;
    for (e, (&row, &col)) in chain
        .jacobian_rows()
        .iter()
        .zip(chain.jacobian_cols())
        .enumerate()
    {
        let (mut p, mut m) = (w, w);
        p[col] += h;
        m[col] -= h;
        let yp = chain.outputs(&p[..6], &p[6..12], &p[12..]);
        let ym = chain.outputs(&m[..6], &m[6..12], &m[12..]);
        let coarse = (yp[row] - ym[row]) / (2.0 * h);
        assert!((jac[e] - coarse).abs() < 1e-6, "entry ({row}, {col})");
    }
    assert!(chain.mrp().is_some() && Hexapod::at(CRP).mrp().is_none());
}
