//! Symbolic derivation of pose, body rates, angular acceleration and
//! specific force of a chain at its MRP and CRP.
//!
//! Velocities and accelerations are propagated from ground to cabin in the
//! frame of each stage (a body-frame recursion), starting from the proper
//! acceleration `[0, 0, g]` of the ground, so the acceleration that reaches
//! the cabin is already the specific force `f = R_IBᵀ (p̈ + [0, 0, g])`:
//!
//! - rotation by `θ` about a unit axis `u` (child frame `R_c = R_p Rot(u, θ)`,
//!   `E = Rot(u, θ)ᵀ`): `ω_c = E ω_p + u θ̇`,
//!   `ω̇_c = E ω̇_p + u θ̈ + (E ω_p) × u θ̇`, `a_c = E a_p`;
//! - translation by `t(q)` in the current frame:
//!   `a_c = a_p + ω̇ × t + ω × (ω × t) + 2 ω × ṫ + ẗ`, `ω` unchanged.
//!
//! The CRP is one more fixed translation by `r`, which gives eq. (16) of the
//! paper, `f_C = f_M + ω̇ × r + ω × (ω × r)`.

use codegen::{Expr, Graph};

use crate::chain::ChainDef;
use crate::stage::{Axis, Stage, Step};
use crate::variant::Variant;

/// A 3-vector of expressions.
pub type Vec3<'g> = [Expr<'g>; 3];

/// The symbolic state of a chain: positions, velocities and accelerations of
/// its DoFs, in `q` order.
pub struct Symbols<'g> {
    /// Positions `q`.
    pub q: Vec<Expr<'g>>,
    /// Velocities `q̇`.
    pub qd: Vec<Expr<'g>>,
    /// Accelerations `q̈`.
    pub qdd: Vec<Expr<'g>>,
}

impl<'g> Symbols<'g> {
    /// Declares the `3 · dof` state variables `q[i]`, `qd[i]`, `qdd[i]`.
    pub fn new(graph: &'g Graph, dof: usize) -> Self {
        Self {
            q: graph.vars("q", dof),
            qd: graph.vars("qd", dof),
            qdd: graph.vars("qdd", dof),
        }
    }

    /// All state variables: `q`, then `q̇`, then `q̈` (the Jacobian columns).
    pub fn all(&self) -> Vec<Expr<'g>> {
        self.q
            .iter()
            .chain(&self.qd)
            .chain(&self.qdd)
            .copied()
            .collect()
    }
}

/// Kinematic quantities of a chain, symbolic in its state.
pub struct Kinematics<'g> {
    /// MRP position in the inertial frame, m.
    pub position: Vec3<'g>,
    /// `R_IB` (body to inertial), row-major.
    pub r_ib: [Vec3<'g>; 3],
    /// Body rates `ω` (body frame), rad/s.
    pub omega: Vec3<'g>,
    /// Angular acceleration `ω̇` (body frame), rad/s².
    pub omega_dot: Vec3<'g>,
    /// Specific force at the MRP (body frame), m/s².
    pub f_mrp: Vec3<'g>,
    /// Specific force at the CRP (body frame), m/s².
    pub f_crp: Vec3<'g>,
}

impl<'g> Kinematics<'g> {
    /// The cueing outputs `y = [f_crp, ω]`.
    pub fn y(&self) -> [Expr<'g>; 6] {
        let [f, w] = [self.f_crp, self.omega];
        [f[0], f[1], f[2], w[0], w[1], w[2]]
    }

    /// The outputs at the MRP, `[f_mrp, ω]`.
    pub fn y_mrp(&self) -> [Expr<'g>; 6] {
        let [f, w] = [self.f_mrp, self.omega];
        [f[0], f[1], f[2], w[0], w[1], w[2]]
    }
}

fn add<'g>(a: Vec3<'g>, b: Vec3<'g>) -> Vec3<'g> {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

fn cross<'g>(a: Vec3<'g>, b: Vec3<'g>) -> Vec3<'g> {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn scale<'g>(v: Vec3<'g>, s: Expr<'g>) -> Vec3<'g> {
    [v[0] * s, v[1] * s, v[2] * s]
}

fn constant<'g>(g: &'g Graph, v: [f64; 3]) -> Vec3<'g> {
    [g.constant(v[0]), g.constant(v[1]), g.constant(v[2])]
}

/// The coordinate axis `k` and sign if `axis` is `±e_k`.
fn coordinate_axis(axis: Axis) -> Option<(usize, f64)> {
    let k = axis.iter().position(|a| a.abs() == 1.0)?;
    let others_zero = (0..3).all(|i| i == k || axis[i] == 0.0);
    others_zero.then_some((k, axis[k]))
}

/// `Rot(u, θ)ᵀ v` given `s = sin θ`, `c = cos θ` (for `inverse = true`), or
/// `Rot(u, θ) v` (for `inverse = false`).
fn rotate<'g>(axis: Axis, s: Expr<'g>, c: Expr<'g>, v: Vec3<'g>, inverse: bool) -> Vec3<'g> {
    let g = s.graph();
    match coordinate_axis(axis) {
        Some((k, sign)) => {
            let s = if (sign < 0.0) != inverse { -s } else { s };
            // In the plane (i, j) orthogonal to e_k with (i, j, k) cyclic:
            // Rot(e_k, θ) maps (vi, vj) to (c vi - s vj, s vi + c vj).
            let (i, j) = ((k + 1) % 3, (k + 2) % 3);
            let mut out = v;
            out[i] = c * v[i] - s * v[j];
            out[j] = s * v[i] + c * v[j];
            out
        }
        None => {
            // Rodrigues: Rot(u, θ) v = c v + s (u × v) + (1 - c)(u · v) u.
            let u = constant(g, axis);
            let s = if inverse { -s } else { s };
            let u_dot_v = u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
            let k = (1.0 - c) * u_dot_v;
            add(add(scale(v, c), scale(cross(u, v), s)), scale(u, k))
        }
    }
}

/// Velocity-level state of the recursion, in the current frame.
struct Motion<'g> {
    omega: Vec3<'g>,
    omega_dot: Vec3<'g>,
    acc: Vec3<'g>,
    r_ib: [Vec3<'g>; 3],
    position: Vec3<'g>,
}

impl<'g> Motion<'g> {
    /// Rotation of the frame about `axis` by angle `(s, c)`, at rate `rate`
    /// and acceleration `accel` (both `None` for a fixed rotation).
    fn turn(&mut self, axis: Axis, s: Expr<'g>, c: Expr<'g>, rates: Option<(Expr<'g>, Expr<'g>)>) {
        let g = s.graph();
        let w_parent = rotate(axis, s, c, self.omega, true);
        self.omega_dot = rotate(axis, s, c, self.omega_dot, true);
        self.omega = w_parent;
        self.acc = rotate(axis, s, c, self.acc, true);
        if let Some((rate, accel)) = rates {
            let u = constant(g, axis);
            self.omega = add(self.omega, scale(u, rate));
            self.omega_dot = add(
                add(self.omega_dot, scale(u, accel)),
                scale(cross(w_parent, u), rate),
            );
        }
        // R_c = R_p Rot(u, θ): each row of R_p times Rot(u, θ), i.e. Rot(u, θ)ᵀ
        // applied to each row.
        for row in &mut self.r_ib {
            *row = rotate(axis, s, c, *row, true);
        }
    }

    /// Translation by `t` with rates `t_dot`, `t_ddot`; `transport` adds the
    /// terms caused by the rotation of the current frame.
    fn translate(&mut self, t: Vec3<'g>, t_dot: Vec3<'g>, t_ddot: Vec3<'g>, transport: bool) {
        if transport {
            let w_x_t = cross(self.omega, t);
            let coriolis = cross(self.omega, t_dot);
            let terms = add(
                add(cross(self.omega_dot, t), cross(self.omega, w_x_t)),
                add(coriolis, coriolis),
            );
            self.acc = add(self.acc, terms);
        }
        self.acc = add(self.acc, t_ddot);
        let r = self.r_ib;
        let dp = [0, 1, 2].map(|i| r[i][0] * t[0] + r[i][1] * t[1] + r[i][2] * t[2]);
        self.position = add(self.position, dp);
    }
}

/// Runs the recursion over `steps` from the identity pose at rest, with
/// proper acceleration `[0, 0, gravity]` of the starting frame.
fn propagate<'g>(
    g: &'g Graph,
    steps: &[Step],
    variant: Variant,
    s: &Symbols<'g>,
    gravity: f64,
) -> Motion<'g> {
    let zero = g.constant(0.0);
    let one = g.constant(1.0);
    let mut m = Motion {
        omega: [zero; 3],
        omega_dot: [zero; 3],
        acc: [zero, zero, g.constant(gravity)],
        r_ib: [[one, zero, zero], [zero, one, zero], [zero, zero, one]],
        position: [zero; 3],
    };
    let mut k = 0;
    while k < steps.len() {
        match steps[k] {
            Step::Slide { .. } => {
                // Consecutive slides form one translation of the same frame.
                let (mut t, mut td, mut tdd) = ([zero; 3], [zero; 3], [zero; 3]);
                while let Some(&Step::Slide { axis, dof }) = steps.get(k) {
                    let u = constant(g, axis);
                    t = add(t, scale(u, s.q[dof]));
                    td = add(td, scale(u, s.qd[dof]));
                    tdd = add(tdd, scale(u, s.qdd[dof]));
                    k += 1;
                }
                m.translate(t, td, tdd, variant != Variant::Paper);
                continue;
            }
            Step::Turn {
                axis,
                dof,
                hexapod_tilt,
            } => {
                let angle = s.q[dof];
                let (sin, cos) = if hexapod_tilt && variant == Variant::SmallAngle {
                    (angle, one)
                } else {
                    (angle.sin(), angle.cos())
                };
                m.turn(axis, sin, cos, Some((s.qd[dof], s.qdd[dof])));
            }
            Step::Shift(t) => m.translate(constant(g, t), [zero; 3], [zero; 3], true),
            Step::Tilt { axis, angle } => {
                m.turn(axis, g.constant(angle.sin()), g.constant(angle.cos()), None);
            }
        }
        k += 1;
    }
    m
}

/// Derives the kinematics of `chain` in variant `variant`.
///
/// # Example
/// ```
/// use codegen::Graph;
/// use kinematics_gen::{derive, Preset, Symbols, Variant};
/// let g = Graph::new();
/// let chain = Preset::Hexapod.chain();
/// let s = Symbols::new(&g, chain.dofs().len());
/// let k = derive(&g, &chain, Variant::Exact, &s);
/// // At rest and level, the specific force is g upwards.
/// let vars = vec![0.0; 18];
/// assert_eq!(k.f_crp[2].eval(&vars), 9.81);
/// ```
pub fn derive<'g>(
    g: &'g Graph,
    chain: &ChainDef,
    variant: Variant,
    s: &Symbols<'g>,
) -> Kinematics<'g> {
    let m = propagate(g, &chain.steps(), variant, s, chain.gravity());
    let f_mrp = m.acc;
    let r = constant(g, chain.crp_offset());
    let f_crp = add(
        f_mrp,
        add(cross(m.omega_dot, r), cross(m.omega, cross(m.omega, r))),
    );
    Kinematics {
        position: m.position,
        r_ib: m.r_ib,
        omega: m.omega,
        omega_dot: m.omega_dot,
        f_mrp,
        f_crp,
    }
}

/// Lengths and their time derivatives of the six legs of a chain's hexapod,
/// symbolic in the chain's state (leg `i` joins base joint `i` to platform
/// joint `i`).
pub struct LegKinematics<'g> {
    /// Leg lengths `l`, m.
    pub length: [Expr<'g>; 6],
    /// Leg velocities `l̇ = ∂l/∂q q̇`, m/s.
    pub velocity: [Expr<'g>; 6],
    /// Leg accelerations `l̈ = ∂l̇/∂q q̇ + ∂l̇/∂q̇ q̈ = J q̈ + J̇ q̇`, m/s².
    pub acceleration: [Expr<'g>; 6],
}

/// `d/dt e(q, q̇) = ∂e/∂q q̇ + ∂e/∂q̇ q̈` (the chain rule).
fn time_derivative<'g>(g: &'g Graph, e: Expr<'g>, s: &Symbols<'g>) -> Expr<'g> {
    let by_q = s.q.iter().zip(&s.qd).map(|(&q, &qd)| g.diff(e, q) * qd);
    let by_qd =
        s.qd.iter()
            .zip(&s.qdd)
            .map(|(&qd, &qdd)| g.diff(e, qd) * qdd);
    g.sum(by_q.chain(by_qd))
}

/// Derives the legs of the hexapod stage of `chain`, or `None` if the chain
/// has no [`HexapodGeometry`](crate::HexapodGeometry).
///
/// The pose `(t, R)` of the platform relative to the base is the hexapod
/// stage's own recursion (its DoFs only, exact rotations), so stages below
/// and above it do not enter; `l_i = |t + [0, 0, h] + R p_i − b_i|`. The
/// same in every [`Variant`]: the variants model the cueing outputs, the
/// legs are the machine's (docs/CONVENTIONS.md, "Hexapod legs").
///
/// # Example
/// ```
/// use codegen::Graph;
/// use kinematics_gen::{derive_legs, Preset, Symbols};
/// let g = Graph::new();
/// let chain = Preset::MoogClass.chain();
/// let s = Symbols::new(&g, chain.dofs().len());
/// let legs = derive_legs(&g, &chain, &s).unwrap();
/// let neutral = chain.hexapod_geometry().unwrap().leg_lengths(&[0.0; 6]);
/// assert!((legs.length[0].eval(&[0.0; 18]) - neutral[0]).abs() < 1e-15);
/// ```
pub fn derive_legs<'g>(
    g: &'g Graph,
    chain: &ChainDef,
    s: &Symbols<'g>,
) -> Option<LegKinematics<'g>> {
    let geometry = chain.hexapod_geometry()?;
    let stage = chain.stages().iter().position(|st| *st == Stage::Hexapod)?;
    let zero = g.constant(0.0);
    let pose = propagate(g, &chain.stage_steps()[stage], Variant::Exact, s, 0.0);
    let lift = g.constant(geometry.neutral_height);
    let t = add(pose.position, [zero, zero, lift]);
    let r = pose.r_ib;
    let length: [Expr<'g>; 6] = std::array::from_fn(|i| {
        let p = constant(g, geometry.platform_joints[i]);
        let b = constant(g, geometry.base_joints[i]);
        let d: Vec3<'g> =
            std::array::from_fn(|k| t[k] + r[k][0] * p[0] + r[k][1] * p[1] + r[k][2] * p[2] - b[k]);
        (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt()
    });
    let velocity = length.map(|l| time_derivative(g, l, s));
    let acceleration = velocity.map(|v| time_derivative(g, v, s));
    Some(LegKinematics {
        length,
        velocity,
        acceleration,
    })
}
