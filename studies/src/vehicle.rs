//! A driven car: planar dynamic bicycle model with linear tyres, a
//! second-order roll and pitch body model, and a path-following driver,
//! integrated with RK4; its output is the motion at the driver's head.
//!
//! Model (SI units, vehicle frame x forward, y left, z up):
//!
//! - Planar states: CG position `X, Y`, heading `ψ`, lateral speed `v_y`,
//!   yaw rate `r = ψ̇`. The forward speed `v_x(t)` is prescribed by the
//!   course (perfect speed control), so it is an input, not a state.
//! - Tyres: `F_f = C_f α_f`, `F_r = C_r α_r` with
//!   `α_f = δ − (v_y + a r)/v_x`, `α_r = −(v_y − b r)/v_x`;
//!   `m (v̇_y + v_x r) = F_f + F_r`, `I_z ṙ = a F_f − b F_r` (small steering
//!   angles: `cos δ ≈ 1`). Below `V_LOW` the slip denominators are held at
//!   `V_LOW` and the steering term is scaled by `v_x / V_LOW`, so the model
//!   tends to the kinematic bicycle and the lateral states decay when the
//!   car stops instead of dividing by zero.
//! - CG acceleration in the heading frame: `a_x = v̇_x − r v_y`,
//!   `a_y = v̇_y + r v_x`.
//! - Body: roll `φ` and pitch `θ` about the CG follow their quasi-static
//!   values `φ_ss = k_φ a_y` (leaning out of the turn) and
//!   `θ_ss = −k_θ a_x` (nose down when braking) through second-order
//!   dynamics `φ̈ = ω_n² (φ_ss − φ) − 2 ζ ω_n φ̇`. The CG stays in the road
//!   plane; `R_IB = Rz(ψ) Ry(θ) Rx(φ)`.
//! - Head: at the constant body-frame offset `HEAD_OFFSET` from the CG,
//!   `f = R_IBᵀ (p̈_CG + [0, 0, g]) + ω̇ × r + ω × (ω × r)`, with `ω` the
//!   body rates of `R_IB` (so `ω_x`, `ω_y` are exactly the roll and pitch
//!   motion) and `ω̇` their derivative.
//! - Driver: in path coordinates (arclength `s`, lateral error `e_y`,
//!   heading error `e_ψ`, integrated along with the car), steers the
//!   steady-state steering for the path curvature read `d(v)` ahead plus a
//!   correction that would null the lateral error expected at the preview
//!   distance `L = L_0 + T_p v_x` within that distance:
//!   `δ = (l + K_us v_x²) (κ(s + d) − 2 (e_y + L sin(e_ψ + β_ss)) / L²)`.
//!   `β_ss` is the steady-state sideslip on the path, so the correction is
//!   zero on the path; `d(v)` is the first-order lead of the car's
//!   lateral-acceleration response (see `curvature_lead`).

use crate::reference::{check_dt, sample_count, Reference, ReferenceError};
use mpc::GRAVITY;
use nalgebra::Vector3;

/// What a car is asked to drive: a speed profile in time and a path in
/// arclength, the path starting at the origin heading along +x.
pub(crate) trait Course {
    /// Prescribed forward speed `v_x` (m/s, ≥ 0) and its rate (m/s²) at `t`.
    fn speed(&self, t: f64) -> (f64, f64);
    /// Path curvature at arclength `s` (1/m, positive turning left).
    fn curvature(&self, s: f64) -> f64;
}

// Mid-size saloon (about 1.5 t, 2.8 m wheelbase, front engine).
/// Mass, kg.
const MASS: f64 = 1500.0;
/// Yaw moment of inertia about the CG, kg m².
const YAW_INERTIA: f64 = 2500.0;
/// CG to front axle, m.
const CG_TO_FRONT: f64 = 1.2;
/// CG to rear axle, m.
const CG_TO_REAR: f64 = 1.6;
/// Cornering stiffness of the front axle (both tyres), N/rad.
const STIFFNESS_FRONT: f64 = 100_000.0;
/// Cornering stiffness of the rear axle (both tyres), N/rad.
const STIFFNESS_REAR: f64 = 120_000.0;
/// Wheelbase, m.
const WHEELBASE: f64 = CG_TO_FRONT + CG_TO_REAR;
/// Understeer gradient `m/l (b/C_f − a/C_r)`, rad per m/s² (≈ 1.8°/g).
const UNDERSTEER: f64 =
    MASS / WHEELBASE * (CG_TO_REAR / STIFFNESS_FRONT - CG_TO_FRONT / STIFFNESS_REAR);
/// Speed below which the tyre model blends into the kinematic one, m/s.
const V_LOW: f64 = 1.0;
/// Roll gradient: 4° of roll per g of lateral acceleration, rad per m/s².
const ROLL_GRADIENT: f64 = 4.0 * std::f64::consts::PI / 180.0 / GRAVITY;
/// Roll natural frequency (1.5 Hz), rad/s.
const ROLL_FREQUENCY: f64 = 2.0 * std::f64::consts::PI * 1.5;
/// Roll damping ratio.
const ROLL_DAMPING: f64 = 0.5;
/// Pitch gradient: 1.5° of pitch per g of longitudinal acceleration, rad per m/s².
const PITCH_GRADIENT: f64 = 1.5 * std::f64::consts::PI / 180.0 / GRAVITY;
/// Pitch natural frequency (1.2 Hz), rad/s.
const PITCH_FREQUENCY: f64 = 2.0 * std::f64::consts::PI * 1.2;
/// Pitch damping ratio.
const PITCH_DAMPING: f64 = 0.5;
/// Driver's head relative to the CG in the body frame, m: 0.3 m behind,
/// 0.37 m to the left (left-hand drive), 0.6 m above.
pub(crate) const HEAD_OFFSET: [f64; 3] = [-0.3, 0.37, 0.6];

/// Driver's preview time `T_p`, s.
const PREVIEW_TIME: f64 = 0.8;
/// Driver's preview distance at standstill `L_0`, m.
const PREVIEW_DISTANCE: f64 = 3.0;
/// Longest internal RK4 step, s.
const MAX_STEP: f64 = 1e-3;

// Indices into the integrated state.
const X: usize = 0;
const Y: usize = 1;
const YAW: usize = 2;
const LATERAL_SPEED: usize = 3;
const YAW_RATE: usize = 4;
const ROLL: usize = 5;
const ROLL_RATE: usize = 6;
const PITCH: usize = 7;
const PITCH_RATE: usize = 8;
const ARCLENGTH: usize = 9;
const LATERAL_ERROR: usize = 10;
const HEADING_ERROR: usize = 11;
/// Number of integrated states: the car's and the driver's path coordinates.
const N: usize = 12;

type State = [f64; N];

/// Pose of the car body and its forward speed at one sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// CG position in the road frame, m (`z = 0`: the CG stays at its height).
    pub position: [f64; 3],
    /// Roll angle `φ`, rad (positive: right side down).
    pub roll: f64,
    /// Pitch angle `θ`, rad (positive: nose down).
    pub pitch: f64,
    /// Heading (yaw) angle `ψ`, rad (counter-clockwise from +x).
    pub yaw: f64,
    /// Forward speed `v_x`, m/s.
    pub speed: f64,
}

/// A simulated drive: the reference at the driver's head and the car's pose
/// at the same sample times. The body attitude is
/// `R_IB = Rz(yaw) Ry(pitch) Rx(roll)` and the head sits at
/// [`Trajectory::head_offset`] from the CG in the body frame.
///
/// # Example
///
/// ```
/// let drive = studies::Scenario::Corner.simulate(0.01)?;
/// let end = drive.poses().last().unwrap();
/// assert!((end.yaw.to_degrees() - 90.0).abs() < 1.0);
/// assert_eq!(drive.poses().len(), drive.reference().len());
/// # Ok::<(), studies::ReferenceError>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Trajectory {
    reference: Reference,
    poses: Vec<Pose>,
}

impl Trajectory {
    /// The motion at the driver's head.
    pub fn reference(&self) -> &Reference {
        &self.reference
    }

    /// The motion at the driver's head, consuming the trajectory.
    pub fn into_reference(self) -> Reference {
        self.reference
    }

    /// The car's pose at every sample of the reference.
    pub fn poses(&self) -> &[Pose] {
        &self.poses
    }

    /// Driver's head relative to the CG in the body frame, m
    /// (`[-0.3, 0.37, 0.6]`: behind, left, above).
    pub fn head_offset(&self) -> [f64; 3] {
        HEAD_OFFSET
    }
}

/// Time derivative of the state and the quantities the outputs need.
struct Rates {
    state: State,
    speed: f64,
    accel: [f64; 2],
}

/// Drives `course` for `duration` seconds from rest on the path start
/// (lateral states zero, speed `course.speed(0)`), sampling every `dt`.
pub(crate) fn simulate(
    course: &impl Course,
    duration: f64,
    dt: f64,
) -> Result<Trajectory, ReferenceError> {
    check_dt(dt)?;
    let n = sample_count(duration, dt);
    let substeps = (dt / MAX_STEP).ceil() as usize;
    let h = dt / substeps as f64;
    let mut x = [0.0; N];
    let mut samples = Vec::with_capacity(n);
    let mut poses = Vec::with_capacity(n);
    for k in 0..n {
        let t = k as f64 * dt;
        let rates = rates(course, t, &x);
        samples.push(head_motion(&x, &rates));
        poses.push(Pose {
            position: [x[X], x[Y], 0.0],
            roll: x[ROLL],
            pitch: x[PITCH],
            yaw: x[YAW],
            speed: rates.speed,
        });
        if k + 1 < n {
            for j in 0..substeps {
                x = rk4_step(course, t + j as f64 * h, &x, h);
            }
        }
    }
    Ok(Trajectory {
        reference: Reference::new(dt, 0.0, samples)?,
        poses,
    })
}

/// Steering angle of the driver, rad, from the speed, the path curvature
/// here and a little ahead, and the lateral and heading errors.
fn steer(
    speed: f64,
    curvature: f64,
    curvature_ahead: f64,
    lateral_error: f64,
    heading_error: f64,
) -> f64 {
    let preview = PREVIEW_DISTANCE + PREVIEW_TIME * speed;
    // Steady-state sideslip on the path: the heading error that keeps the
    // car on it.
    let sideslip = (CG_TO_REAR - MASS * CG_TO_FRONT * speed * speed / (WHEELBASE * STIFFNESS_REAR))
        * curvature;
    let error_ahead = lateral_error + preview * (heading_error + sideslip).sin();
    (WHEELBASE + UNDERSTEER * speed * speed)
        * (curvature_ahead - 2.0 * error_ahead / (preview * preview))
}

/// How far ahead (m) the driver reads the path curvature for the
/// steady-state steering: the first-order lead of the car's
/// lateral-acceleration response to steering, `d = −v G'(0)/G(0)` (speed
/// held at `V_LOW` below it). It grows from `−b` (the kinematic limit) at
/// walking pace through 0.46 m at 50 km/h to 2.5 m at 80 km/h.
fn curvature_lead(speed: f64) -> f64 {
    let v = speed.max(V_LOW);
    let (g0, g1) = lateral_response(v);
    -v * g1 / g0
}

/// `(G(0), G'(0))` of the transfer function `G(s) = a_y(s)/δ(s)` of the
/// linear bicycle model at speed `v`.
fn lateral_response(v: f64) -> (f64, f64) {
    let (cf, cr, a, b) = (STIFFNESS_FRONT, STIFFNESS_REAR, CG_TO_FRONT, CG_TO_REAR);
    // ẋ = A x + B δ, a_y = C x + D δ for x = [v_y, r].
    let a11 = -(cf + cr) / (MASS * v);
    let a12 = -v - (a * cf - b * cr) / (MASS * v);
    let a21 = -(a * cf - b * cr) / (YAW_INERTIA * v);
    let a22 = -(a * a * cf + b * b * cr) / (YAW_INERTIA * v);
    let (b1, b2) = (cf / MASS, a * cf / YAW_INERTIA);
    let (c1, c2, d) = (a11, -(a * cf - b * cr) / (MASS * v), cf / MASS);
    let det = a11 * a22 - a12 * a21;
    let solve = |x: [f64; 2]| {
        [
            (a22 * x[0] - a12 * x[1]) / det,
            (a11 * x[1] - a21 * x[0]) / det,
        ]
    };
    let y1 = solve([b1, b2]);
    let y2 = solve(y1);
    // G(0) = D − C A⁻¹ B, G'(0) = −C A⁻² B.
    (d - (c1 * y1[0] + c2 * y1[1]), -(c1 * y2[0] + c2 * y2[1]))
}

/// The closed-loop equations of motion (see the module docs).
fn rates(course: &impl Course, t: f64, x: &State) -> Rates {
    let (v, v_dot) = course.speed(t);
    let (v_y, r) = (x[LATERAL_SPEED], x[YAW_RATE]);
    let (sin_e, cos_e) = x[HEADING_ERROR].sin_cos();
    let kappa = course.curvature(x[ARCLENGTH]);
    let s_dot = (v * cos_e - v_y * sin_e) / (1.0 - kappa * x[LATERAL_ERROR]);
    let e_y_dot = v * sin_e + v_y * cos_e;
    let delta = steer(
        v,
        kappa,
        course.curvature(x[ARCLENGTH] + curvature_lead(v)),
        x[LATERAL_ERROR],
        x[HEADING_ERROR],
    );

    let grip = (v / V_LOW).min(1.0);
    let inv_v = 1.0 / v.max(V_LOW);
    let force_front = STIFFNESS_FRONT * (delta * grip - (v_y + CG_TO_FRONT * r) * inv_v);
    let force_rear = -STIFFNESS_REAR * (v_y - CG_TO_REAR * r) * inv_v;
    let v_y_dot = (force_front + force_rear) / MASS - v * r;
    let r_dot = (CG_TO_FRONT * force_front - CG_TO_REAR * force_rear) / YAW_INERTIA;
    let a_x = v_dot - r * v_y;
    let a_y = v_y_dot + r * v;

    let (sin_psi, cos_psi) = x[YAW].sin_cos();
    let mut d = [0.0; N];
    d[X] = v * cos_psi - v_y * sin_psi;
    d[Y] = v * sin_psi + v_y * cos_psi;
    d[YAW] = r;
    d[LATERAL_SPEED] = v_y_dot;
    d[YAW_RATE] = r_dot;
    d[ROLL] = x[ROLL_RATE];
    d[ROLL_RATE] = second_order(
        ROLL_GRADIENT * a_y - x[ROLL],
        x[ROLL_RATE],
        ROLL_FREQUENCY,
        ROLL_DAMPING,
    );
    d[PITCH] = x[PITCH_RATE];
    d[PITCH_RATE] = second_order(
        -PITCH_GRADIENT * a_x - x[PITCH],
        x[PITCH_RATE],
        PITCH_FREQUENCY,
        PITCH_DAMPING,
    );
    d[ARCLENGTH] = s_dot;
    d[LATERAL_ERROR] = e_y_dot;
    d[HEADING_ERROR] = r - kappa * s_dot;
    Rates {
        state: d,
        speed: v,
        accel: [a_x, a_y],
    }
}

/// Acceleration of a damped second-order system with the given deflection
/// from its target and rate.
fn second_order(offset: f64, rate: f64, frequency: f64, damping: f64) -> f64 {
    frequency * frequency * offset - 2.0 * damping * frequency * rate
}

/// `[f_x, f_y, f_z, ω_x, ω_y, ω_z]` at the driver's head.
fn head_motion(x: &State, rates: &Rates) -> [f64; 6] {
    let (sin_phi, cos_phi) = x[ROLL].sin_cos();
    let (sin_theta, cos_theta) = x[PITCH].sin_cos();
    let (phi_d, theta_d, psi_d) = (x[ROLL_RATE], x[PITCH_RATE], x[YAW_RATE]);
    let (phi_dd, theta_dd, psi_dd) = (
        rates.state[ROLL_RATE],
        rates.state[PITCH_RATE],
        rates.state[YAW_RATE],
    );
    // Body rates of R_IB = Rz(ψ) Ry(θ) Rx(φ) and their derivative.
    let omega = [
        phi_d - sin_theta * psi_d,
        cos_phi * theta_d + sin_phi * cos_theta * psi_d,
        -sin_phi * theta_d + cos_phi * cos_theta * psi_d,
    ];
    let omega_dot = [
        phi_dd - cos_theta * theta_d * psi_d - sin_theta * psi_dd,
        -sin_phi * phi_d * theta_d + cos_phi * theta_dd + cos_phi * cos_theta * phi_d * psi_d
            - sin_phi * sin_theta * theta_d * psi_d
            + sin_phi * cos_theta * psi_dd,
        -cos_phi * phi_d * theta_d
            - sin_phi * theta_dd
            - sin_phi * cos_theta * phi_d * psi_d
            - cos_phi * sin_theta * theta_d * psi_d
            + cos_phi * cos_theta * psi_dd,
    ];
    // R_IBᵀ (p̈_CG + g e_z) = Rx(φ)ᵀ Ry(θ)ᵀ [a_x, a_y, g].
    let [a_x, a_y] = rates.accel;
    let u = cos_theta * a_x - sin_theta * GRAVITY;
    let w = sin_theta * a_x + cos_theta * GRAVITY;
    let f_cg = [u, cos_phi * a_y + sin_phi * w, -sin_phi * a_y + cos_phi * w];
    let (omega, head) = (Vector3::from(omega), Vector3::from(HEAD_OFFSET));
    let tangential = Vector3::from(omega_dot).cross(&head);
    let centripetal = omega.cross(&omega.cross(&head));
    [
        f_cg[0] + tangential[0] + centripetal[0],
        f_cg[1] + tangential[1] + centripetal[1],
        f_cg[2] + tangential[2] + centripetal[2],
        omega[0],
        omega[1],
        omega[2],
    ]
}

/// One classical fourth-order Runge–Kutta step of length `h` from `t`.
fn rk4_step(course: &impl Course, t: f64, x: &State, h: f64) -> State {
    let f = |t: f64, x: &State| rates(course, t, x).state;
    let add = |x: &State, k: &State, c: f64| std::array::from_fn(|i| x[i] + c * k[i]);
    let k1 = f(t, x);
    let k2 = f(t + 0.5 * h, &add(x, &k1, 0.5 * h));
    let k3 = f(t + 0.5 * h, &add(x, &k2, 0.5 * h));
    let k4 = f(t + h, &add(x, &k3, h));
    std::array::from_fn(|i| x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Constant speed on a circle of constant curvature from the start.
    struct Circle {
        speed: f64,
        curvature: f64,
    }

    impl Course for Circle {
        fn speed(&self, _t: f64) -> (f64, f64) {
            (self.speed, 0.0)
        }
        fn curvature(&self, _s: f64) -> f64 {
            self.curvature
        }
    }

    /// Steady-state cornering against the closed-form linear bicycle model:
    /// for the yaw rate `r` (taken from the heading track), the lateral
    /// speed is `v_y = (b − m a v²/(l C_r)) r`, the CG accelerations are
    /// `a_x = −r v_y`, `a_y = r v`, roll and pitch their quasi-static
    /// values, and the head feels the tilted CG specific force plus
    /// `ω × (ω × r)`. After 20 s the slowest closed-loop mode (the driver's,
    /// decaying at about 1.4/s) is below 1e-12, so the remaining
    /// differences are the central-difference errors `(r dt)²/6 ≈ 2e-8`
    /// relative: tolerances are 1e-6 relative.
    #[test]
    fn steady_cornering_matches_closed_form() {
        let (v, kappa, dt) = (15.0, 1.0 / 50.0, 1e-3);
        let course = Circle {
            speed: v,
            curvature: kappa,
        };
        let traj = simulate(&course, 20.0, dt).unwrap();
        let p = traj.poses();
        let (a, b, c) = (p[p.len() - 3], p[p.len() - 2], p[p.len() - 1]);
        let r = (c.yaw - a.yaw) / (2.0 * dt);
        let vel = [
            (c.position[0] - a.position[0]) / (2.0 * dt),
            (c.position[1] - a.position[1]) / (2.0 * dt),
        ];
        let v_y = -b.yaw.sin() * vel[0] + b.yaw.cos() * vel[1];
        let v_y_model =
            (CG_TO_REAR - MASS * CG_TO_FRONT * v * v / (WHEELBASE * STIFFNESS_REAR)) * r;
        assert!(
            (v_y - v_y_model).abs() < 1e-6 * v_y_model.abs(),
            "{v_y} vs {v_y_model}"
        );

        let (a_x, a_y) = (-r * v_y_model, r * v);
        let (phi, theta) = (ROLL_GRADIENT * a_y, -PITCH_GRADIENT * a_x);
        assert!((b.roll - phi).abs() < 1e-6 * phi.abs());
        assert!((b.pitch - theta).abs() < 1e-6 * theta.abs());

        let (sp, cp, st, ct) = (phi.sin(), phi.cos(), theta.sin(), theta.cos());
        let omega = [-st * r, sp * ct * r, cp * ct * r];
        let u = ct * a_x - st * GRAVITY;
        let w = st * a_x + ct * GRAVITY;
        let (omega_v, head) = (Vector3::from(omega), Vector3::from(HEAD_OFFSET));
        let lever = omega_v.cross(&omega_v.cross(&head));
        let expected = [
            u + lever[0],
            cp * a_y + sp * w + lever[1],
            -sp * a_y + cp * w + lever[2],
            omega[0],
            omega[1],
            omega[2],
        ];
        let row = traj.reference().samples()[p.len() - 2];
        for i in 0..6 {
            let scale = if i < 3 { GRAVITY } else { r };
            assert!(
                (row[i] - expected[i]).abs() < 1e-6 * scale,
                "channel {i}: {row:?} vs {expected:?}"
            );
        }
    }

    /// The lateral response behind the driver's lead: its steady-state gain
    /// is the textbook `a_y/δ = v²/(l + K_us v²)`, and at walking pace the
    /// lead tends to `−b`, the kinematic bicycle's (its CG path curvature is
    /// `δ/l + (b/l) dδ/ds`, so `δ ≈ l κ(s − b)`).
    #[test]
    fn lateral_response_limits() {
        for v in [2.0, 10.0, 30.0] {
            let (g0, _) = lateral_response(v);
            let textbook = v * v / (WHEELBASE + UNDERSTEER * v * v);
            assert!(
                (g0 - textbook).abs() < 1e-12 * textbook,
                "{g0} vs {textbook}"
            );
        }
        let v = 1e-3;
        let (g0, g1) = lateral_response(v);
        assert!((-v * g1 / g0 + CG_TO_REAR).abs() < 1e-4);
    }

    /// At standstill the tyre model must not push the car: with the steering
    /// wheel turned and no speed, nothing moves.
    #[test]
    fn standstill_stays_put() {
        let traj = simulate(
            &Circle {
                speed: 0.0,
                curvature: 0.1,
            },
            2.0,
            0.01,
        )
        .unwrap();
        for (pose, row) in traj.poses().iter().zip(traj.reference().samples()) {
            assert_eq!(pose.position, [0.0; 3]);
            assert_eq!(row, &[0.0, 0.0, GRAVITY, 0.0, 0.0, 0.0]);
        }
    }
}
