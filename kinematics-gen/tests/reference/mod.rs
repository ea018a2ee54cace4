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
//! Every function is generic over the scalar `T: RealField + Copy`, so the
//! same code runs on `f64` and on dual numbers (`num_dual::Dual64`) to get
//! exact derivatives; the type parameters default to `f64`.
//!
//! Degree-of-freedom order of `q`, `qd`, `qdd`:
//! - [`ChainKind::Hexapod`]: `[x_h, y_h, z_h, phi, theta, psi]`
//! - [`ChainKind::YawBelow`], [`ChainKind::YawAbove`]:
//!   `[x_d, y_d, psi_d, x_h, y_h, z_h, phi, theta, psi]`

// Each test binary that includes this support module uses a different subset.
#![allow(dead_code)]

pub mod derivatives;
pub mod legs;

use nalgebra::{Matrix3, RealField, Vector3};

/// `x` as the scalar type `T`.
pub fn real<T: RealField + Copy>(x: f64) -> T {
    nalgebra::convert(x)
}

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
pub struct Outputs<T: RealField + Copy = f64> {
    /// Position of the MRP in the inertial frame (m).
    pub p_mrp: Vector3<T>,
    /// Attitude: body-to-inertial rotation `R_IB`.
    pub r_ib: Matrix3<T>,
    /// Body rates, `S(omega) = R_IBᵀ Ṙ_IB` (rad/s, body frame).
    pub omega: Vector3<T>,
    /// Time derivative of `omega` (rad/s², body frame).
    pub omega_dot: Vector3<T>,
    /// Specific force at the MRP, body frame (m/s²).
    pub f_mrp: Vector3<T>,
    /// Specific force at the CRP `p + R_IB r`, body frame (m/s²).
    pub f_crp: Vector3<T>,
}

/// A point's position, velocity and acceleration (inertial frame unless
/// stated otherwise).
#[derive(Clone, Copy, Debug)]
pub struct PointTrajectory<T: RealField + Copy = f64> {
    /// Position.
    pub p: Vector3<T>,
    /// First time derivative.
    pub v: Vector3<T>,
    /// Second time derivative.
    pub a: Vector3<T>,
}

/// A rotation matrix with its first and second time derivatives.
#[derive(Clone, Copy, Debug)]
pub struct RotationTrajectory<T: RealField + Copy = f64> {
    /// The rotation `R`.
    pub r: Matrix3<T>,
    /// `Ṙ`.
    pub r_dot: Matrix3<T>,
    /// `R̈`.
    pub r_ddot: Matrix3<T>,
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

/// The matrix of eq. (2) for an angle with sine `s` and cosine `c`.
pub fn rot_sc<T: RealField + Copy>(axis: Axis, s: T, c: T) -> Matrix3<T> {
    let (o, l) = (T::zero(), T::one());
    match axis {
        Axis::X => Matrix3::new(l, o, o, o, c, -s, o, s, c),
        Axis::Y => Matrix3::new(c, o, s, o, l, o, -s, o, c),
        Axis::Z => Matrix3::new(c, -s, o, s, c, o, o, o, l),
    }
}

/// Elementary rotation of eq. (2), counter-clockwise positive.
pub fn rot<T: RealField + Copy>(axis: Axis, a: T) -> Matrix3<T> {
    let (s, c) = a.sin_cos();
    rot_sc(axis, s, c)
}

/// `dR/da` of the elementary rotation, each entry differentiated by hand.
fn rot_da<T: RealField + Copy>(axis: Axis, a: T) -> Matrix3<T> {
    let (s, c) = a.sin_cos();
    let o = T::zero();
    match axis {
        Axis::X => Matrix3::new(o, o, o, o, -s, -c, o, c, -s),
        Axis::Y => Matrix3::new(-s, o, c, o, o, o, -c, o, -s),
        Axis::Z => Matrix3::new(-s, -c, o, c, -s, o, o, o, o),
    }
}

/// `d²R/da²` of the elementary rotation, each entry differentiated by hand.
fn rot_da2<T: RealField + Copy>(axis: Axis, a: T) -> Matrix3<T> {
    let (s, c) = a.sin_cos();
    let o = T::zero();
    match axis {
        Axis::X => Matrix3::new(o, o, o, o, -c, s, o, -s, -c),
        Axis::Y => Matrix3::new(-c, o, -s, o, o, o, s, o, -c),
        Axis::Z => Matrix3::new(-c, s, o, -s, -c, o, o, o, o),
    }
}

impl<T: RealField + Copy> RotationTrajectory<T> {
    /// Elementary rotation about `axis` by an angle `a(t)` with rate `ad`
    /// and acceleration `add`: `Ṙ = R'(a) ȧ`, `R̈ = R''(a) ȧ² + R'(a) ä`.
    pub fn elementary(axis: Axis, a: T, ad: T, add: T) -> Self {
        let d1 = rot_da(axis, a);
        RotationTrajectory {
            r: rot(axis, a),
            r_dot: d1 * ad,
            r_ddot: rot_da2(axis, a) * (ad * ad) + d1 * add,
        }
    }

    /// Rotation about a unit `axis` `u` by `a(t)` (Rodrigues):
    /// `R = I + sin a K + (1 − cos a) K²` with `K = S(u)`, so
    /// `R' = cos a K + sin a K²`, `R'' = −sin a K + cos a K²`.
    pub fn about(axis: Vector3<T>, a: T, ad: T, add: T) -> Self {
        let k = skew(&axis);
        let k2 = k * k;
        let (s, c) = a.sin_cos();
        let d1 = k * c + k2 * s;
        let d2 = k2 * c - k * s;
        RotationTrajectory {
            r: Matrix3::identity() + k * s + k2 * (T::one() - c),
            r_dot: d1 * ad,
            r_ddot: d2 * (ad * ad) + d1 * add,
        }
    }

    /// A constant rotation.
    pub fn fixed(r: Matrix3<T>) -> Self {
        RotationTrajectory {
            r,
            r_dot: Matrix3::zeros(),
            r_ddot: Matrix3::zeros(),
        }
    }

    /// The product `self · inner` with the product rule:
    /// `(AB)˙ = ȦB + AḂ`, `(AB)¨ = ÄB + 2ȦḂ + AB̈`.
    pub fn then(self, inner: Self) -> Self {
        RotationTrajectory {
            r: self.r * inner.r,
            r_dot: self.r_dot * inner.r + self.r * inner.r_dot,
            r_ddot: self.r_ddot * inner.r
                + self.r_dot * inner.r_dot * real::<T>(2.0)
                + self.r * inner.r_ddot,
        }
    }

    /// The point `local(t)`, given in the rotating frame, in the outer frame:
    /// `x = R l`, `ẋ = Ṙ l + R l̇`, `ẍ = R̈ l + 2 Ṙ l̇ + R l̈`.
    pub fn apply(&self, local: &PointTrajectory<T>) -> PointTrajectory<T> {
        PointTrajectory {
            p: self.r * local.p,
            v: self.r_dot * local.p + self.r * local.v,
            a: self.r_ddot * local.p + self.r_dot * local.v * real::<T>(2.0) + self.r * local.a,
        }
    }
}

impl<T: RealField + Copy> PointTrajectory<T> {
    /// A point at rest.
    pub fn fixed(p: Vector3<T>) -> Self {
        PointTrajectory {
            p,
            v: Vector3::zeros(),
            a: Vector3::zeros(),
        }
    }

    /// The sum of two trajectories (`self` then the offset `other`).
    pub fn plus(&self, other: &Self) -> Self {
        PointTrajectory {
            p: self.p + other.p,
            v: self.v + other.v,
            a: self.a + other.a,
        }
    }
}

/// Skew-symmetric matrix `S(w)` with `S(w) x = w × x` (eq. 13).
pub fn skew<T: RealField + Copy>(w: &Vector3<T>) -> Matrix3<T> {
    let o = T::zero();
    Matrix3::new(o, -w.z, w.y, w.z, o, -w.x, -w.y, w.x, o)
}

/// Vector of the skew-symmetric part of `m` (the inverse of [`skew`] on
/// skew-symmetric matrices).
pub fn vee<T: RealField + Copy>(m: &Matrix3<T>) -> Vector3<T> {
    Vector3::new(
        m[(2, 1)] - m[(1, 2)],
        m[(0, 2)] - m[(2, 0)],
        m[(1, 0)] - m[(0, 1)],
    ) * real::<T>(0.5)
}

fn check_len<T>(kind: ChainKind, q: &[T], qd: &[T], qdd: &[T]) {
    let n = kind.dof();
    assert!(
        q.len() == n && qd.len() == n && qdd.len() == n,
        "{kind:?} needs {n} DoF"
    );
}

/// Hexapod attitude `Rz(psi) Ry(theta) Rx(phi)` from the hexapod's six DoF.
fn hexapod_rotation<T: RealField + Copy>(q: &[T], qd: &[T], qdd: &[T]) -> RotationTrajectory<T> {
    let e = |axis, i: usize| RotationTrajectory::elementary(axis, q[i], qd[i], qdd[i]);
    e(Axis::Z, 5).then(e(Axis::Y, 4)).then(e(Axis::X, 3))
}

/// Attitude `R_IB` of the chain with its time derivatives.
pub fn rotation<T: RealField + Copy>(
    kind: ChainKind,
    q: &[T],
    qd: &[T],
    qdd: &[T],
) -> RotationTrajectory<T> {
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
pub fn mrp<T: RealField + Copy>(
    kind: ChainKind,
    q: &[T],
    qd: &[T],
    qdd: &[T],
) -> PointTrajectory<T> {
    check_len(kind, q, qd, qdd);
    let o = kind.hexapod_offset();
    let v3 = |x: &[T]| Vector3::new(x[o], x[o + 1], x[o + 2]);
    let hex = PointTrajectory {
        p: v3(q),
        v: v3(qd),
        a: v3(qdd),
    };
    let zero = T::zero();
    let drive = PointTrajectory {
        p: Vector3::new(q[0], q[1], zero),
        v: Vector3::new(qd[0], qd[1], zero),
        a: Vector3::new(qdd[0], qdd[1], zero),
    };
    match kind {
        ChainKind::Hexapod => hex,
        ChainKind::YawAbove => drive.plus(&hex),
        ChainKind::YawBelow => {
            let rz = RotationTrajectory::elementary(Axis::Z, q[2], qd[2], qdd[2]);
            drive.plus(&rz.apply(&hex))
        }
    }
}

/// The proper acceleration of the ground, `[0, 0, g]`.
pub fn gravity<T: RealField + Copy>(g: T) -> Vector3<T> {
    Vector3::new(T::zero(), T::zero(), g)
}

/// Exact rigid-body kinematics. q, qd, qdd in the chain's DoF order. r = CRP offset in body frame, g gravity.
///
/// The CRP specific force is computed directly from the CRP's inertial
/// acceleration, `p_C = p + R_IB r`, `f_C = R_IBᵀ (p̈ + R̈_IB r + [0, 0, g])`,
/// independently of eq. (16). `omega_dot` is the vee of the skew part of
/// `d/dt(RᵀṘ) = ṘᵀṘ + RᵀR̈`.
pub fn exact<T: RealField + Copy>(
    kind: ChainKind,
    q: &[T],
    qd: &[T],
    qdd: &[T],
    r: Vector3<T>,
    g: T,
) -> Outputs<T> {
    rigid_body(&rotation(kind, q, qd, qdd), &mrp(kind, q, qd, qdd), r, g)
}

/// Outputs of a rigid body with attitude `rt` whose MRP moves along `m`
/// (inertial frame), CRP at the body-frame offset `r`; as [`exact`].
pub fn rigid_body<T: RealField + Copy>(
    rt: &RotationTrajectory<T>,
    m: &PointTrajectory<T>,
    r: Vector3<T>,
    g: T,
) -> Outputs<T> {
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
pub fn f_crp_moving_offset<T: RealField + Copy>(
    kind: ChainKind,
    q: &[T],
    qd: &[T],
    qdd: &[T],
    r: PointTrajectory<T>,
    g: T,
) -> Vector3<T> {
    let rt = rotation(kind, q, qd, qdd);
    let m = mrp(kind, q, qd, qdd);
    let a_c = m.a + rt.apply(&r).a;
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
pub fn paper_f_mrp_yaw_below<T: RealField + Copy>(
    q: &[T],
    qd: &[T],
    qdd: &[T],
    g: T,
) -> Vector3<T> {
    check_len(ChainKind::YawBelow, q, qd, qdd);
    let r_hex = rot(Axis::Z, q[8]) * rot(Axis::Y, q[7]) * rot(Axis::X, q[6]);
    let a_hex = Vector3::new(qdd[3], qdd[4], qdd[5]);
    let a_tri = Vector3::new(qdd[0], qdd[1], T::zero());
    r_hex.transpose() * (a_hex + rot(Axis::Z, q[2]).transpose() * (a_tri + gravity(g)))
}

/// The rotational joints of `kind` from ground to cabin: axis, index of the
/// angle in `q`, and whether it is a hexapod roll or pitch.
fn rotation_joints(kind: ChainKind) -> Vec<(Axis, usize, bool)> {
    let o = kind.hexapod_offset();
    let hexapod = [
        (Axis::Z, o + 5, false),
        (Axis::Y, o + 4, true),
        (Axis::X, o + 3, true),
    ];
    let yaw_drive = (Axis::Z, 2, false);
    match kind {
        ChainKind::Hexapod => hexapod.to_vec(),
        ChainKind::YawBelow => [&[yaw_drive][..], &hexapod].concat(),
        ChainKind::YawAbove => [&hexapod[..], &[yaw_drive]].concat(),
    }
}

fn unit<T: RealField + Copy>(axis: Axis) -> Vector3<T> {
    match axis {
        Axis::X => Vector3::x(),
        Axis::Y => Vector3::y(),
        Axis::Z => Vector3::z(),
    }
}

/// The small-angle model of the chain (docs/CONVENTIONS.md, "Variants").
///
/// Every joint `j` (ground to cabin) turns its frame by `A_j`: the rotation
/// `Rot(u_j, q_j)` of eq. (2), except that a hexapod roll or pitch uses its
/// first-order form `A_j = I + q_j S(u_j)` (eq. (2) with `sin → q`,
/// `cos → 1`; [`rot_sc`]). With `M_j = A_{j+1} ⋯ A_n` (the cabin relative to
/// frame `j`) and `ω_j` the rate of frame `j` in its own coordinates:
///
/// - `R_IB = A_1 ⋯ A_n` (not orthogonal);
/// - `ω = Σ_j M_jᵀ u_j q̇_j`, `ω_j = Σ_{i ≤ j} (A_{i+1} ⋯ A_j)ᵀ u_i q̇_i`;
/// - `ω̇ = Σ_j M_jᵀ (u_j q̈_j + q̇_j ω_j × u_j)` — the exact-chain formula
///   with `A_j` in place of the rotations, *not* the time derivative of the
///   small-angle `ω` (the two differ by terms of order angle · rate²);
/// - the MRP path is exact (in all three chains every translation comes
///   before the hexapod tilts, and the MRP is the hexapod's centre), and
///   `f_M = R_IBᵀ (p̈ + [0, 0, g])` with the small-angle `R_IB`;
/// - `f_C = f_M + ω̇ × r + ω × (ω × r)` (eq. 16).
///
/// Written with explicit products and sums over the joints, independently
/// of the generator's frame-by-frame recursion.
pub fn small_angle<T: RealField + Copy>(
    kind: ChainKind,
    q: &[T],
    qd: &[T],
    qdd: &[T],
    r: Vector3<T>,
    g: T,
) -> Outputs<T> {
    check_len(kind, q, qd, qdd);
    let joints: Vec<(Vector3<T>, Matrix3<T>, T, T)> = rotation_joints(kind)
        .into_iter()
        .map(|(axis, i, tilt)| {
            let a = if tilt {
                rot_sc(axis, q[i], T::one())
            } else {
                rot(axis, q[i])
            };
            (unit(axis), a, qd[i], qdd[i])
        })
        .collect();
    let n = joints.len();
    // A_{i+1} ⋯ A_j: frame j relative to frame i.
    let between = |i: usize, j: usize| {
        (i + 1..=j).fold(Matrix3::identity(), |acc: Matrix3<T>, k| acc * joints[k].1)
    };
    let rate_of_frame = |j: usize| {
        (0..=j).fold(Vector3::zeros(), |acc: Vector3<T>, i| {
            acc + between(i, j).transpose() * joints[i].0 * joints[i].2
        })
    };
    let r_ib = (0..n).fold(Matrix3::identity(), |acc: Matrix3<T>, k| acc * joints[k].1);
    let omega = rate_of_frame(n - 1);
    let omega_dot = (0..n).fold(Vector3::zeros(), |acc: Vector3<T>, j| {
        let (u, _, rate, accel) = joints[j];
        acc + between(j, n - 1).transpose() * (u * accel + rate_of_frame(j).cross(&u) * rate)
    });
    let m = mrp(kind, q, qd, qdd);
    let f_mrp = r_ib.transpose() * (m.a + gravity(g));
    Outputs {
        p_mrp: m.p,
        r_ib,
        omega,
        omega_dot,
        f_mrp,
        f_crp: f_mrp + omega_dot.cross(&r) + omega.cross(&omega.cross(&r)),
    }
}

/// A kinematic model of a chain, as the generator's variants.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Model {
    /// [`exact`].
    Exact,
    /// The paper's equations: [`paper_f_mrp_yaw_below`] with eq. (16) and the
    /// exact `ω`, `ω̇` for the yaw-below chain; for the other two chains the
    /// corrected eqs. (3) and (7) are exact (errata tests), so [`exact`].
    Paper,
    /// [`small_angle`].
    SmallAngle,
}

/// The outputs of `kind` in `model`.
pub fn model<T: RealField + Copy>(
    kind: ChainKind,
    model: Model,
    q: &[T],
    qd: &[T],
    qdd: &[T],
    r: Vector3<T>,
    g: T,
) -> Outputs<T> {
    match (model, kind) {
        (Model::SmallAngle, _) => small_angle(kind, q, qd, qdd, r, g),
        (Model::Paper, ChainKind::YawBelow) => {
            let out = exact(kind, q, qd, qdd, r, g);
            let f_mrp = paper_f_mrp_yaw_below(q, qd, qdd, g);
            let (w, wd) = (out.omega, out.omega_dot);
            Outputs {
                f_mrp,
                f_crp: f_mrp + wd.cross(&r) + w.cross(&w.cross(&r)),
                ..out
            }
        }
        _ => exact(kind, q, qd, qdd, r, g),
    }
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

/// The workspace's seeded generator ([`testkit::SplitMix64`]) with this
/// suite's seeding and helpers.
#[derive(Clone, Debug)]
pub struct Rng(testkit::SplitMix64);

impl Rng {
    /// The sequence of `seed`.
    pub fn new(seed: u64) -> Self {
        Rng(testkit::SplitMix64::new(
            seed.wrapping_mul(0x9E37_79B9_7F4A_7C15).wrapping_add(1),
        ))
    }

    /// Uniform in `[0, 1)`.
    pub fn unit(&mut self) -> f64 {
        self.0.unit()
    }

    /// Uniform in `[lo, hi)`.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0.uniform(lo, hi)
    }

    /// One value uniform in `[min[i], max[i])` per entry.
    pub fn within(&mut self, min: &[f64], max: &[f64]) -> Vec<f64> {
        min.iter()
            .zip(max)
            .map(|(&lo, &hi)| self.uniform(lo, hi))
            .collect()
    }
}

/// A deterministic generic state of `kind`, different for each `seed`: every
/// value has a random sign and a magnitude in [0.4, 1]·scale, so none is
/// near zero and no angle is special. Scales: angles 1.2 rad, positions 2 m,
/// rates 1.5, accelerations 2.
pub fn generic_state(kind: ChainKind, seed: u64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let mut rng = Rng::new(seed);
    let mut uniform = move |scale: f64| {
        let u = rng.unit();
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
