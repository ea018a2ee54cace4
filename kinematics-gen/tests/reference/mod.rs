//! Independent, hand-written reference kinematics of the paper's three motion
//! systems (Kolff et al., Section II), for testing the symbolic generator.
//!
//! Nothing here uses a symbolic engine. Every rotation is a product of the
//! elementary matrices of eq. (2); its first and second time derivatives are
//! written out by hand (derivative matrices of `Rx`, `Ry`, `Rz` with respect
//! to their angle, combined with the product rule including the cross terms).
//!
//! Conventions (docs/CONVENTIONS.md, DESIGN.md): x forward, y left, z up,
//! angles counter-clockwise positive, `R_IB` maps body to inertial
//! coordinates, `S(omega) = R_IBᵀ Ṙ_IB` (body rates),
//! `f = R_IBᵀ (p̈ + [0, 0, g])` (specific force in the body frame).
//!
//! Degree-of-freedom order of `q`, `qd`, `qdd`:
//! - [`ChainKind::Hexapod`]: `[x_h, y_h, z_h, phi, theta, psi]`
//! - [`ChainKind::YawBelow`], [`ChainKind::YawAbove`]:
//!   `[x_d, y_d, psi_d, x_h, y_h, z_h, phi, theta, psi]`

// Each test binary that includes this support module uses a different subset.
#![allow(dead_code)]

use nalgebra::{Matrix3, Vector3};

/// The three kinematic chains of the paper.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ChainKind {
    /// Six-DoF hexapod: `p = [x_h, y_h, z_h]`, `R_IB = Rz(psi) Ry(theta) Rx(phi)`.
    Hexapod,
    /// Ruby Space: xy-drive and yaw-drive (tripod) below the hexapod;
    /// `p = [x_d, y_d, 0] + Rz(psi_d) [x_h, y_h, z_h]`,
    /// `R_IB = Rz(psi_d) Rz(psi) Ry(theta) Rx(phi)`.
    YawBelow,
    /// Sapphire Space: xy-drive below, yaw-drive on top of the hexapod;
    /// `p = [x_d, y_d, 0] + [x_h, y_h, z_h]`,
    /// `R_IB = Rz(psi) Ry(theta) Rx(phi) Rz(psi_d)`.
    YawAbove,
}

impl ChainKind {
    /// Number of degrees of freedom of the chain.
    pub fn dof(self) -> usize {
        match self {
            ChainKind::Hexapod => 6,
            ChainKind::YawBelow | ChainKind::YawAbove => 9,
        }
    }

    /// Index of `x_h` in the state; the hexapod's six DoF follow contiguously.
    pub fn hexapod_offset(self) -> usize {
        match self {
            ChainKind::Hexapod => 0,
            ChainKind::YawBelow | ChainKind::YawAbove => 3,
        }
    }
}

/// Exact kinematic outputs of a chain at one state.
#[derive(Clone, Copy, Debug)]
pub struct Outputs {
    /// Position of the MRP in the inertial frame (m).
    pub p_mrp: Vector3<f64>,
    /// Attitude: body-to-inertial rotation `R_IB`.
    pub r_ib: Matrix3<f64>,
    /// Body rates, `S(omega) = R_IBᵀ Ṙ_IB` (rad/s, body frame).
    pub omega: Vector3<f64>,
    /// Time derivative of `omega` (rad/s², body frame).
    pub omega_dot: Vector3<f64>,
    /// Specific force at the MRP, body frame (m/s²).
    pub f_mrp: Vector3<f64>,
    /// Specific force at the CRP `p + R_IB r`, body frame (m/s²).
    pub f_crp: Vector3<f64>,
}

/// A point's position, velocity and acceleration (inertial frame unless
/// stated otherwise).
#[derive(Clone, Copy, Debug)]
pub struct PointTrajectory {
    /// Position.
    pub p: Vector3<f64>,
    /// First time derivative.
    pub v: Vector3<f64>,
    /// Second time derivative.
    pub a: Vector3<f64>,
}

/// A rotation matrix with its first and second time derivatives.
#[derive(Clone, Copy, Debug)]
pub struct RotationTrajectory {
    /// The rotation `R`.
    pub r: Matrix3<f64>,
    /// `Ṙ`.
    pub r_dot: Matrix3<f64>,
    /// `R̈`.
    pub r_ddot: Matrix3<f64>,
}

/// Coordinate axis of an elementary rotation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Axis {
    /// Rotation about x (roll).
    X,
    /// Rotation about y (pitch).
    Y,
    /// Rotation about z (yaw).
    Z,
}

/// Elementary rotation of eq. (2), counter-clockwise positive.
pub fn rot(axis: Axis, a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    match axis {
        Axis::X => Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c),
        Axis::Y => Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c),
        Axis::Z => Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0),
    }
}

/// `dR/da` of the elementary rotation, each entry differentiated by hand.
fn rot_da(axis: Axis, a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    match axis {
        Axis::X => Matrix3::new(0.0, 0.0, 0.0, 0.0, -s, -c, 0.0, c, -s),
        Axis::Y => Matrix3::new(-s, 0.0, c, 0.0, 0.0, 0.0, -c, 0.0, -s),
        Axis::Z => Matrix3::new(-s, -c, 0.0, c, -s, 0.0, 0.0, 0.0, 0.0),
    }
}

/// `d²R/da²` of the elementary rotation, each entry differentiated by hand.
fn rot_da2(axis: Axis, a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    match axis {
        Axis::X => Matrix3::new(0.0, 0.0, 0.0, 0.0, -c, s, 0.0, -s, -c),
        Axis::Y => Matrix3::new(-c, 0.0, -s, 0.0, 0.0, 0.0, s, 0.0, -c),
        Axis::Z => Matrix3::new(-c, s, 0.0, -s, -c, 0.0, 0.0, 0.0, 0.0),
    }
}

impl RotationTrajectory {
    /// Elementary rotation about `axis` by an angle `a(t)` with rate `ad`
    /// and acceleration `add`: `Ṙ = R'(a) ȧ`, `R̈ = R''(a) ȧ² + R'(a) ä`.
    pub fn elementary(axis: Axis, a: f64, ad: f64, add: f64) -> Self {
        let d1 = rot_da(axis, a);
        RotationTrajectory {
            r: rot(axis, a),
            r_dot: d1 * ad,
            r_ddot: rot_da2(axis, a) * (ad * ad) + d1 * add,
        }
    }

    /// The product `self · inner` with the product rule:
    /// `(AB)˙ = ȦB + AḂ`, `(AB)¨ = ÄB + 2ȦḂ + AB̈`.
    pub fn then(self, inner: Self) -> Self {
        RotationTrajectory {
            r: self.r * inner.r,
            r_dot: self.r_dot * inner.r + self.r * inner.r_dot,
            r_ddot: self.r_ddot * inner.r + 2.0 * self.r_dot * inner.r_dot + self.r * inner.r_ddot,
        }
    }
}

/// Skew-symmetric matrix `S(w)` with `S(w) x = w × x` (eq. 13).
pub fn skew(w: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -w.z, w.y, w.z, 0.0, -w.x, -w.y, w.x, 0.0)
}

/// Vector of the skew-symmetric part of `m` (the inverse of [`skew`] on
/// skew-symmetric matrices).
pub fn vee(m: &Matrix3<f64>) -> Vector3<f64> {
    0.5 * Vector3::new(
        m[(2, 1)] - m[(1, 2)],
        m[(0, 2)] - m[(2, 0)],
        m[(1, 0)] - m[(0, 1)],
    )
}

fn check_len(kind: ChainKind, q: &[f64], qd: &[f64], qdd: &[f64]) {
    let n = kind.dof();
    assert!(
        q.len() == n && qd.len() == n && qdd.len() == n,
        "{kind:?} needs {n} DoF"
    );
}

/// Hexapod attitude `Rz(psi) Ry(theta) Rx(phi)` from the hexapod's six DoF.
fn hexapod_rotation(q: &[f64], qd: &[f64], qdd: &[f64]) -> RotationTrajectory {
    let e = |axis, i: usize| RotationTrajectory::elementary(axis, q[i], qd[i], qdd[i]);
    e(Axis::Z, 5).then(e(Axis::Y, 4)).then(e(Axis::X, 3))
}

/// Attitude `R_IB` of the chain with its time derivatives.
pub fn rotation(kind: ChainKind, q: &[f64], qd: &[f64], qdd: &[f64]) -> RotationTrajectory {
    check_len(kind, q, qd, qdd);
    let o = kind.hexapod_offset();
    let hex = hexapod_rotation(&q[o..], &qd[o..], &qdd[o..]);
    let yaw_drive = || RotationTrajectory::elementary(Axis::Z, q[2], qd[2], qdd[2]);
    match kind {
        ChainKind::Hexapod => hex,
        ChainKind::YawBelow => yaw_drive().then(hex),
        ChainKind::YawAbove => hex.then(yaw_drive()),
    }
}

/// Position of the MRP in the inertial frame with its time derivatives.
///
/// For [`ChainKind::YawBelow`] the hexapod translation `p_h` is expressed in
/// the rotating tripod frame, so
/// `p̈ = a_d + R̈z(psi_d) p_h + 2 Ṙz(psi_d) ṗ_h + Rz(psi_d) p̈_h`
/// (centripetal, tangential and Coriolis terms of the rotating frame).
pub fn mrp(kind: ChainKind, q: &[f64], qd: &[f64], qdd: &[f64]) -> PointTrajectory {
    check_len(kind, q, qd, qdd);
    let o = kind.hexapod_offset();
    let v3 = |x: &[f64]| Vector3::new(x[o], x[o + 1], x[o + 2]);
    let hex = PointTrajectory {
        p: v3(q),
        v: v3(qd),
        a: v3(qdd),
    };
    let drive = PointTrajectory {
        p: Vector3::new(q[0], q[1], 0.0),
        v: Vector3::new(qd[0], qd[1], 0.0),
        a: Vector3::new(qdd[0], qdd[1], 0.0),
    };
    match kind {
        ChainKind::Hexapod => hex,
        ChainKind::YawAbove => PointTrajectory {
            p: drive.p + hex.p,
            v: drive.v + hex.v,
            a: drive.a + hex.a,
        },
        ChainKind::YawBelow => {
            let rz = RotationTrajectory::elementary(Axis::Z, q[2], qd[2], qdd[2]);
            PointTrajectory {
                p: drive.p + rz.r * hex.p,
                v: drive.v + rz.r_dot * hex.p + rz.r * hex.v,
                a: drive.a + rz.r_ddot * hex.p + 2.0 * rz.r_dot * hex.v + rz.r * hex.a,
            }
        }
    }
}

fn gravity(g: f64) -> Vector3<f64> {
    Vector3::new(0.0, 0.0, g)
}

/// Exact rigid-body kinematics. q, qd, qdd in the chain's DoF order. r = CRP offset in body frame, g gravity.
///
/// The CRP specific force is computed directly from the CRP's inertial
/// acceleration, `p_C = p + R_IB r`, `f_C = R_IBᵀ (p̈ + R̈_IB r + [0, 0, g])`,
/// independently of eq. (16). `omega_dot` is the vee of the skew part of
/// `d/dt(RᵀṘ) = ṘᵀṘ + RᵀR̈`.
pub fn exact(
    kind: ChainKind,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    r: Vector3<f64>,
    g: f64,
) -> Outputs {
    let rt = rotation(kind, q, qd, qdd);
    let m = mrp(kind, q, qd, qdd);
    let rt_t = rt.r.transpose();
    Outputs {
        p_mrp: m.p,
        r_ib: rt.r,
        omega: vee(&(rt_t * rt.r_dot)),
        omega_dot: vee(&(rt.r_dot.transpose() * rt.r_dot + rt_t * rt.r_ddot)),
        f_mrp: rt_t * (m.a + gravity(g)),
        f_crp: rt_t * (m.a + rt.r_ddot * r + gravity(g)),
    }
}

/// Specific force at a CRP whose body-frame offset `r` moves
/// (`r.p`, `r.v`, `r.a` = offset and its body-frame time derivatives):
/// `p_C = p + R r`, `p̈_C = p̈ + R̈ r + 2 Ṙ ṙ + R r̈`, `f_C = Rᵀ (p̈_C + [0, 0, g])`.
pub fn f_crp_moving_offset(
    kind: ChainKind,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    r: PointTrajectory,
    g: f64,
) -> Vector3<f64> {
    let rt = rotation(kind, q, qd, qdd);
    let m = mrp(kind, q, qd, qdd);
    let a_c = m.a + rt.r_ddot * r.p + 2.0 * rt.r_dot * r.v + rt.r * r.a;
    rt.r.transpose() * (a_c + gravity(g))
}

/// The paper's literal specific force for the yaw-below chain (eq. 5 taken literally, see below).
///
/// `f = R_hexᵀ (a_hex^TIS + Rz(psi_d)ᵀ (a_tri + [0, 0, g]))` with
/// `a_hex^TIS = [ẍ_h, ÿ_h, z̈_h]` and `a_tri = [ẍ_d, ÿ_d, 0]`: the tripod
/// is treated as if it did not rotate, so the centripetal, tangential and
/// Coriolis terms `Rz(psi_d)ᵀ (R̈z p_h + 2 Ṙz ṗ_h)` of the exact chain are
/// missing. It agrees with [`exact`] whenever `psi_d` is constant.
///
/// `R_hex` is taken as `Rz(psi) Ry(theta) Rx(phi)`, the DESIGN convention,
/// not the printed `(Rx Ry Rz)ᵀ`: that product, read with the usual meaning
/// of `ᵀ`, is `Rzᵀ Ryᵀ Rxᵀ`, the inverse of an x-y'-z'' sequence, which
/// contradicts the z-y'-x'' sequence the paper states in Section II-C1 and
/// uses in its rate equations (4), (6). The printed product is consistent
/// only if `ᵀ` is read as transposing each factor in place,
/// `Rxᵀ Ryᵀ Rzᵀ = (Rz Ry Rx)ᵀ` — i.e. the same matrix as chosen here. The
/// errata test `eq5_printed_rotation_order` shows the literal order is
/// wrong (docs/ERRATA.md).
pub fn paper_f_mrp_yaw_below(q: &[f64], qd: &[f64], qdd: &[f64], g: f64) -> Vector3<f64> {
    check_len(ChainKind::YawBelow, q, qd, qdd);
    let r_hex = rot(Axis::Z, q[8]) * rot(Axis::Y, q[7]) * rot(Axis::X, q[6]);
    let a_hex = Vector3::new(qdd[3], qdd[4], qdd[5]);
    let a_tri = Vector3::new(qdd[0], qdd[1], 0.0);
    r_hex.transpose() * (a_hex + rot(Axis::Z, q[2]).transpose() * (a_tri + gravity(g)))
}

/// Position, velocity and acceleration of `A sin(w t + phase)` (eqs. 18–20).
pub fn sinusoid(amplitude: f64, w: f64, phase: f64, t: f64) -> [f64; 3] {
    let (s, c) = (w * t + phase).sin_cos();
    [amplitude * s, w * amplitude * c, -w * w * amplitude * s]
}

/// State `(q, qd, qdd)` of independent sinusoids `A_i sin(w_i t + phase_i)`.
pub fn sinusoid_state(
    amplitudes: &[f64],
    w: &[f64],
    phases: &[f64],
    t: f64,
) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let n = amplitudes.len();
    assert!(w.len() == n && phases.len() == n);
    let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    for i in 0..n {
        [q[i], qd[i], qdd[i]] = sinusoid(amplitudes[i], w[i], phases[i], t);
    }
    (q, qd, qdd)
}

/// A deterministic generic state of `kind`, different for each `seed`: every
/// value has a random sign and a magnitude in [0.4, 1]·scale, so none is
/// near zero and no angle is special. Scales: angles 1.2 rad, positions 2 m,
/// rates 1.5, accelerations 2.
pub fn generic_state(kind: ChainKind, seed: u64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    // splitmix64: a fixed, well-mixed sequence; no external RNG needed.
    let mut s = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15).wrapping_add(1);
    let mut uniform = move |scale: f64| {
        s = s.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = s;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        let u = (z >> 11) as f64 / (1u64 << 53) as f64; // in [0, 1)
        let magnitude = scale * (0.4 + 0.6 * (2.0 * u - 1.0).abs());
        if u < 0.5 {
            -magnitude
        } else {
            magnitude
        }
    };
    let n = kind.dof();
    let o = kind.hexapod_offset();
    let is_angle = |i: usize| (i == 2 && kind != ChainKind::Hexapod) || i >= o + 3;
    let q = (0..n)
        .map(|i| uniform(if is_angle(i) { 1.2 } else { 2.0 }))
        .collect();
    let qd = (0..n).map(|_| uniform(1.5)).collect();
    let qdd = (0..n).map(|_| uniform(2.0)).collect();
    (q, qd, qdd)
}

/// Asserts `‖got − want‖∞ ≤ tol`, naming `what` and both values on failure.
pub fn assert_close<const R: usize, const C: usize>(
    what: &str,
    got: &nalgebra::SMatrix<f64, R, C>,
    want: &nalgebra::SMatrix<f64, R, C>,
    tol: f64,
) {
    let err = (got - want).amax();
    assert!(
        err <= tol,
        "{what}: error {err:e} > {tol:e}\n got  {got}\n want {want}"
    );
}

/// Asserts `‖a − b‖∞ > min_gap`: the two forms really differ.
pub fn assert_differ<const R: usize, const C: usize>(
    what: &str,
    a: &nalgebra::SMatrix<f64, R, C>,
    b: &nalgebra::SMatrix<f64, R, C>,
    min_gap: f64,
) {
    let gap = (a - b).amax();
    assert!(
        gap > min_gap,
        "{what}: expected a difference > {min_gap:e}, got {gap:e}\n a {a}\n b {b}"
    );
}
