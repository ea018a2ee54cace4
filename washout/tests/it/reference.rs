//! The washout against a second implementation written separately from
//! its module docs (filters as state-space models integrated by the
//! trapezoidal rule, the tilt's limited low-pass as a state-space model
//! stepped by backward Euler, Euler rates by solving `W(φ, θ) ė = ω`, rotations as
//! composed matrices, its own closed loop), and the tilt coordination's
//! mechanism: in a sustained braking the pitch rises at the tilt-rate
//! limit to `−asin(k f_x / g)` (capped at 90 % of the range) and the
//! head's `f_x` becomes the tilted share of gravity; in a steady corner
//! the roll and `f_y` likewise.

use kinematics_gen::{ChainDef, Preset, Stage, Variant};
use mpc::State;
use studies::{simulate, Scenario};
use washout::{Washout, WashoutSettings};

use crate::common;
use crate::global_washout;

/// Tolerance of the comparison, on angles (rad) and translations (m).
const TOLERANCE: f64 = 1e-6;

/// A filter `ẋ = A x + B u`, `y = C x + D u` with two states, integrated by
/// the trapezoidal rule (the bilinear transform of its transfer function).
#[derive(Clone, Copy)]
struct Trapezoidal {
    a: [[f64; 2]; 2],
    b: [f64; 2],
    c: [f64; 2],
    d: f64,
    x: [f64; 2],
    u: f64,
    dt: f64,
}

impl Trapezoidal {
    /// Controllable canonical form of `(c₁ s + c₀) / (s² + a₁ s + a₀) + d`.
    fn canonical(a1: f64, a0: f64, c: [f64; 2], d: f64, dt: f64) -> Self {
        Trapezoidal {
            a: [[0.0, 1.0], [-a0, -a1]],
            b: [0.0, 1.0],
            c,
            d,
            x: [0.0; 2],
            u: 0.0,
            dt,
        }
    }
    /// `s² / (s² + 2ζw s + w²) = 1 − (2ζw s + w²) / (…)`.
    fn high_pass2(w: f64, zeta: f64, dt: f64) -> Self {
        Self::canonical(2.0 * zeta * w, w * w, [-w * w, -2.0 * zeta * w], 1.0, dt)
    }
    /// `s / (s + w) = 1 − w / (s + w)`, the first state alone.
    fn high_pass1(w: f64, dt: f64) -> Self {
        Trapezoidal {
            a: [[-w, 0.0], [0.0, -1.0]],
            b: [1.0, 0.0],
            c: [-w, 0.0],
            d: 1.0,
            x: [0.0; 2],
            u: 0.0,
            dt,
        }
    }
    /// `(2w s + w²) / (s² + 2w s + w²)`.
    fn complementary(w: f64, dt: f64) -> Self {
        Self::canonical(2.0 * w, w * w, [w * w, 2.0 * w], 0.0, dt)
    }
    /// `x_k` from `x_{k−1}`, `u_{k−1}` and `u_k`; returns `y_k`.
    fn next(&mut self, u: f64) -> f64 {
        let h = 0.5 * self.dt;
        // (I − hA) x⁺ = (I + hA) x + h B (u⁻ + u).
        let m = [
            [1.0 - h * self.a[0][0], -h * self.a[0][1]],
            [-h * self.a[1][0], 1.0 - h * self.a[1][1]],
        ];
        let rhs: [f64; 2] = std::array::from_fn(|i| {
            self.x[i]
                + h * (self.a[i][0] * self.x[0] + self.a[i][1] * self.x[1])
                + h * self.b[i] * (self.u + u)
        });
        let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
        self.x = [
            (rhs[0] * m[1][1] - m[0][1] * rhs[1]) / det,
            (m[0][0] * rhs[1] - m[1][0] * rhs[0]) / det,
        ];
        self.u = u;
        self.c[0] * self.x[0] + self.c[1] * self.x[1] + self.d * u
    }
}

type Matrix = [[f64; 3]; 3];

fn product(a: &Matrix, b: &Matrix) -> Matrix {
    std::array::from_fn(|i| std::array::from_fn(|j| (0..3).map(|k| a[i][k] * b[k][j]).sum()))
}

fn apply(m: &Matrix, v: [f64; 3]) -> [f64; 3] {
    std::array::from_fn(|i| (0..3).map(|j| m[i][j] * v[j]).sum())
}

fn transpose(m: &Matrix) -> Matrix {
    std::array::from_fn(|i| std::array::from_fn(|j| m[j][i]))
}

fn rot(axis: usize, angle: f64) -> Matrix {
    let (s, c) = angle.sin_cos();
    let (i, j) = ((axis + 1) % 3, (axis + 2) % 3);
    let mut m = [[0.0; 3]; 3];
    m[axis][axis] = 1.0;
    m[i][i] = c;
    m[j][j] = c;
    m[i][j] = -s;
    m[j][i] = s;
    m
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    common::cross(&a, &b)
}

/// `W(φ, θ)`: body rates of the Euler rates of `Rz(ψ) Ry(θ) Rx(φ)`, column
/// by column the axes `e_x`, `Rx(φ)ᵀ e_y`, `(Ry(θ) Rx(φ))ᵀ e_z`.
fn w_matrix(phi: f64, theta: f64) -> Matrix {
    let rx = rot(0, phi);
    let ryx = product(&rot(1, theta), &rx);
    let cols = [
        [1.0, 0.0, 0.0],
        apply(&transpose(&rx), [0.0, 1.0, 0.0]),
        apply(&transpose(&ryx), [0.0, 0.0, 1.0]),
    ];
    std::array::from_fn(|i| std::array::from_fn(|j| cols[j][i]))
}

/// `m⁻¹ v` by Cramer's rule.
fn solve(m: &Matrix, v: [f64; 3]) -> [f64; 3] {
    let det = |m: &Matrix| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(m);
    std::array::from_fn(|c| {
        let mut mc = *m;
        for r in 0..3 {
            mc[r][c] = v[r];
        }
        det(&mc) / d
    })
}

/// Per DoF: the limits the reference needs.
#[derive(Clone, Copy)]
struct Dof {
    q: (f64, f64),
    qdd: (f64, f64),
}

/// The second implementation of the washout for the presets' layouts:
/// a hexapod, optionally on an xy-drive and a yaw-drive (below it, or above
/// it with the xy-drive at the bottom).
struct Reference {
    s: WashoutSettings,
    g: f64,
    r: [f64; 3],
    dofs: Vec<Dof>,
    /// Indices of `x_h, y_h, z_h, phi, theta, psi`.
    hex: [usize; 6],
    rails: Option<[usize; 2]>,
    yaw_drive: Option<usize>,
    yaw_above: bool,
    /// Tilt angle and rate per axis (the states of its low-pass).
    tilt: [(f64, f64); 2],
    rate_hp: [Trapezoidal; 2],
    yaw_hp: Trapezoidal,
    yaw_split: Trapezoidal,
    hp2: [Trapezoidal; 3],
    hp1: [Trapezoidal; 3],
    rail_hp2: [Trapezoidal; 2],
    rail_hp1: [Trapezoidal; 2],
    rail_split: [Trapezoidal; 2],
    hex_split: [Trapezoidal; 2],
    omega: [f64; 3],
    desired: Vec<(f64, f64)>,
}

impl Reference {
    fn new(def: &ChainDef, s: &WashoutSettings) -> Self {
        let names: Vec<&str> = def.dofs().iter().map(|d| d.name.as_str()).collect();
        let at = |n: &str| names.iter().position(|&m| m == n);
        let hex = ["x_h", "y_h", "z_h", "phi", "theta", "psi"].map(|n| at(n).unwrap());
        let yaw_drive = at("psi_d");
        // The Sapphire Space turns the cabin on the platform: its yaw-drive
        // stage comes after the hexapod.
        let stage = |k: Stage| def.stages().iter().position(|s| *s == k);
        let yaw_above = stage(Stage::YawDrive) > stage(Stage::Hexapod);
        let dt = s.dt();
        let dofs = def
            .dofs()
            .iter()
            .map(|d| Dof {
                q: (d.limits.position.min, d.limits.position.max),
                qdd: (d.limits.acceleration.min, d.limits.acceleration.max),
            })
            .collect();
        Reference {
            g: def.gravity(),
            r: def.crp_offset(),
            dofs,
            hex,
            rails: at("x_d").map(|x| [x, at("y_d").unwrap()]),
            yaw_drive,
            yaw_above,
            tilt: [(0.0, 0.0); 2],
            rate_hp: [Trapezoidal::high_pass2(s.rate_frequency(), 1.0, dt); 2],
            yaw_hp: Trapezoidal::high_pass2(s.yaw_frequency(), 1.0, dt),
            yaw_split: Trapezoidal::complementary(s.yaw_crossover(), dt),
            hp2: std::array::from_fn(|i| {
                Trapezoidal::high_pass2(s.hp_frequency()[i], s.hp_damping(), dt)
            }),
            hp1: [Trapezoidal::high_pass1(s.hp_break(), dt); 3],
            rail_hp2: std::array::from_fn(|i| {
                Trapezoidal::high_pass2(s.rail_frequency()[i], s.hp_damping(), dt)
            }),
            rail_hp1: [Trapezoidal::high_pass1(s.rail_break(), dt); 2],
            rail_split: [Trapezoidal::complementary(s.rail_crossover(), dt); 2],
            hex_split: [Trapezoidal::complementary(s.rail_crossover(), dt); 2],
            omega: [0.0; 3],
            desired: vec![(0.0, 0.0); def.dofs().len()],
            s: s.clone(),
        }
    }

    /// The tilt's limited low-pass (the documented rule): the
    /// critically damped `ẋ = A x + B u`, `x = (θ, θ̇)`, `u` the target,
    /// one backward-Euler step `(I − dt A) x⁺ = x + dt B u` for the rate
    /// it would take; toward the target at most `accel / rate` (at most
    /// `1/dt`) times the distance to it, at most the rate limit, changing
    /// by at most `accel · dt`; the angle then advances by the rate.
    fn tilt_rate(&mut self, c: usize, target: f64) -> f64 {
        let (dt, w, rate, accel) = (
            self.s.dt(),
            self.s.tilt_frequency(),
            self.s.tilt_rate_limit(),
            self.s.tilt_acceleration_limit(),
        );
        let (angle, current) = self.tilt[c];
        let a = [[0.0, 1.0], [-w * w, -2.0 * w]];
        let m = [
            [1.0 - dt * a[0][0], -dt * a[0][1]],
            [-dt * a[1][0], 1.0 - dt * a[1][1]],
        ];
        let rhs = [angle, current + dt * w * w * target];
        let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
        let free = (m[0][0] * rhs[1] - m[1][0] * rhs[0]) / det;
        let error = target - angle;
        let gain = (accel / rate).min(1.0 / dt);
        let wanted = if free.signum() == error.signum() && free.abs() > gain * error.abs() {
            gain * error
        } else {
            free
        }
        .clamp(-rate, rate);
        let next = current + (wanted - current).clamp(-accel * dt, accel * dt);
        self.tilt[c] = (angle + next * dt, next);
        next
    }

    fn command(&mut self, q: &[f64], qd: &[f64], f_ref: [f64; 6]) -> Vec<f64> {
        let (s, g, dt) = (self.s.clone(), self.g, self.s.dt());
        let [xh, yh, zh, iphi, itheta, ipsi] = self.hex;
        let (phi, theta, psi) = (q[iphi], q[itheta], q[ipsi]);
        let psi_d = self.yaw_drive.map_or(0.0, |i| q[i]);
        let turn = rot(2, psi_d);
        // 1. Tilt targets in the platform frame.
        let k_f = [0, 1].map(|c| s.tilt_gain() * f_ref[c]);
        let platform_force = if self.yaw_above {
            apply(&turn, [k_f[0], k_f[1], 0.0])
        } else {
            [k_f[0], k_f[1], 0.0]
        };
        let mut tilt = [0.0; 2];
        for (c, (index, target)) in [
            (iphi, (platform_force[1] / g).clamp(-1.0, 1.0).asin()),
            (itheta, -(platform_force[0] / g).clamp(-1.0, 1.0).asin()),
        ]
        .into_iter()
        .enumerate()
        {
            // 90 % of the MPC's QP position bounds.
            let d = self.dofs[index];
            let half = 0.5 * (d.q.1 - d.q.0);
            let lo = d.q.0 + d.qdd.1 * dt * dt / 4.0 + 1e-5 * half;
            let hi = d.q.1 + d.qdd.0 * dt * dt / 4.0 - 1e-5 * half;
            tilt[c] = self.tilt_rate(c, target.clamp(0.9 * lo, 0.9 * hi));
        }
        // 2. Rotations: body rates, the yaw-drive's share, Euler rates.
        let rates = [0, 1].map(|c| self.rate_hp[c].next(s.rotation_gain() * f_ref[3 + c]));
        let yaw = self.yaw_hp.next(s.rotation_gain() * f_ref[5]);
        let drive_rate = match self.yaw_drive {
            Some(_) => self.yaw_split.next(yaw),
            None => 0.0,
        };
        let w = w_matrix(phi, theta);
        let body = [rates[0], rates[1], yaw];
        let mut euler = if self.yaw_above {
            // ω = Rz(ψ_d)ᵀ W ė + ψ̇_d e_z.
            let platform = apply(&turn, [body[0], body[1], body[2] - drive_rate]);
            solve(&w, platform)
        } else {
            // ω = W (ė + ψ̇_d e_z).
            let e = solve(&w, body);
            [e[0], e[1], e[2] - drive_rate]
        };
        euler[0] += tilt[0];
        euler[1] += tilt[1];
        let omega = if self.yaw_above {
            let h = apply(&w, euler);
            let b = apply(&transpose(&turn), h);
            [b[0], b[1], b[2] + drive_rate]
        } else {
            apply(&w, [euler[0], euler[1], euler[2] + drive_rate])
        };
        // 3. The lever arm of those rates at the head.
        let omega_dot: [f64; 3] = std::array::from_fn(|c| (omega[c] - self.omega[c]) / dt);
        self.omega = omega;
        let lever: [f64; 3] = {
            let t = cross(omega_dot, self.r);
            let n = cross(omega, cross(omega, self.r));
            std::array::from_fn(|c| t[c] + n[c])
        };
        // 4. Translations in the inertial frame.
        let k = s.translational_gain();
        let f_in = [
            k[0] * f_ref[0] - lever[0],
            k[1] * f_ref[1] - lever[1],
            g + k[2] * (f_ref[2] - g) - lever[2],
        ];
        let hexapod = product(&product(&rot(2, psi), &rot(1, theta)), &rot(0, phi));
        let r_ib = if self.yaw_above {
            product(&hexapod, &turn)
        } else {
            product(&turn, &hexapod)
        };
        let mut a_in = apply(&r_ib, f_in);
        a_in[2] -= g;
        let a: [f64; 3] = std::array::from_fn(|i| {
            let h2 = self.hp2[i].next(a_in[i]);
            self.hp1[i].next(h2)
        });
        let (rail, hex_xy) = match self.rails {
            Some(_) => {
                // The rails' own channel (their gain and high-pass) below
                // the crossover, the hexapod's channel above it.
                // Without the tilt's share of gravity: `R_IB (f_in − g e_z)`.
                let kr = s.rail_gain();
                let f_rail = [
                    kr[0] * f_ref[0] - lever[0],
                    kr[1] * f_ref[1] - lever[1],
                    f_in[2] - g,
                ];
                let b = apply(&r_ib, f_rail);
                let low = [0, 1].map(|c| {
                    let h = self.rail_hp1[c].next(self.rail_hp2[c].next(b[c]));
                    self.rail_split[c].next(h)
                });
                let hex_low = [0, 1].map(|c| self.hex_split[c].next(a[c]));
                (low, [a[0] - hex_low[0], a[1] - hex_low[1]])
            }
            None => ([0.0; 2], [a[0], a[1]]),
        };
        // 5. Desired accelerations.
        let n = q.len();
        let mut desired = vec![0.0; n];
        let yaw_accel = self
            .yaw_drive
            .map_or(0.0, |i| (drive_rate - self.desired[i].1) / dt);
        if let Some(i) = self.yaw_drive {
            desired[i] = yaw_accel;
        }
        if let Some([x, y]) = self.rails {
            desired[x] = rail[0];
            desired[y] = rail[1];
        }
        let hex_planar = match self.yaw_drive {
            // p = p_d + Rz(ψ_d) p_h: p̈_h = Rz(ψ_d)ᵀ a − ψ̈ e_z × p_h
            // − 2ψ̇ e_z × ṗ_h − ψ̇² e_z × (e_z × p_h).
            Some(i) if !self.yaw_above => {
                let (p, v) = ([q[xh], q[yh], 0.0], [qd[xh], qd[yh], 0.0]);
                let ez = [0.0, 0.0, 1.0];
                let base = apply(&transpose(&turn), [hex_xy[0], hex_xy[1], 0.0]);
                let (t, co, ce) = (cross(ez, p), cross(ez, v), cross(ez, cross(ez, p)));
                let rate = qd[i];
                [0, 1]
                    .map(|c| base[c] - yaw_accel * t[c] - 2.0 * rate * co[c] - rate * rate * ce[c])
            }
            _ => hex_xy,
        };
        desired[xh] = hex_planar[0];
        desired[yh] = hex_planar[1];
        desired[zh] = a[2];
        for (c, &i) in [iphi, itheta, ipsi].iter().enumerate() {
            desired[i] = (euler[c] - self.desired[i].1) / dt;
        }
        // Tracking PD, exact integration of the desired motion, clamp.
        let wt = s.tracking_frequency();
        (0..n)
            .map(|i| {
                let (qd_des, vd_des) = self.desired[i];
                let u = desired[i] + 2.0 * wt * (vd_des - qd[i]) + wt * wt * (qd_des - q[i]);
                self.desired[i] = (
                    qd_des + vd_des * dt + 0.5 * desired[i] * dt * dt,
                    vd_des + desired[i] * dt,
                );
                u.clamp(self.dofs[i].qdd.0, self.dofs[i].qdd.1)
            })
            .collect()
    }
}

/// On every preset, with its shipped tuning and with the defaults, the
/// washout's hexapod angles and translations (and every other DoF) in
/// braking, the steady corner and the lane change are those of the second
/// implementation to 1e-6, run in its own closed loop (braking where the
/// washout reports a fallback: its safety check is the property test's).
#[test]
fn matches_a_second_implementation() {
    let dt = 0.05;
    for &preset in Preset::ALL {
        let def = preset.chain();
        let plant =
            presets::chain(preset.name(), Variant::Exact.name()).expect("a generated preset");
        for settings in [
            global_washout(preset, dt),
            WashoutSettings::builder().dt(dt).build().unwrap(),
        ] {
            for scenario in [Scenario::Braking, Scenario::Corner, Scenario::LaneChange] {
                let reference = scenario.reference(dt).unwrap();
                let mut washout =
                    Washout::new(plant, &def.layout().unwrap(), settings.clone()).unwrap();
                let n = def.dofs().len();
                let sim = simulate(
                    plant,
                    &mut washout,
                    reference.samples(),
                    &State::neutral(n).unwrap(),
                );
                let mut second = Reference::new(&def, &settings);
                let (mut q, mut qd) = (vec![0.0; n], vec![0.0; n]);
                let (mut worst, mut fallbacks) = (0.0f64, 0);
                for (k, (record, r)) in sim.records().iter().zip(reference.samples()).enumerate() {
                    for (i, (a, b)) in record.q.iter().zip(&q).enumerate() {
                        let e = (a - b).abs();
                        worst = worst.max(e);
                        assert!(e < TOLERANCE, "{preset} {scenario} step {k} dof {i}: {e}");
                    }
                    let mut u = second.command(&q, &qd, *r);
                    // Where the washout's safety check refused its command
                    // (the untuned defaults run into the end stops), both
                    // brake: `−q̇/dt` within the acceleration limits.
                    if record.status.is_fallback() {
                        for (i, u) in u.iter_mut().enumerate() {
                            let d = second.dofs[i];
                            *u = (-qd[i] / dt).clamp(d.qdd.0, d.qdd.1);
                        }
                        fallbacks += 1;
                    }
                    for i in 0..n {
                        (q[i], qd[i]) =
                            (q[i] + qd[i] * dt + 0.5 * u[i] * dt * dt, qd[i] + u[i] * dt);
                    }
                }
                println!(
                    "{preset} {scenario}: largest difference {worst:.2e}, {fallbacks} fallbacks"
                );
            }
        }
    }
}

/// A held specific force `f` (rates zero) from rest for `seconds`.
fn held(f: [f64; 2], seconds: f64, dt: f64) -> Vec<[f64; 6]> {
    let ramp = 0.5;
    (0..=(seconds / dt).round() as usize)
        .map(|k| {
            let s = (k as f64 * dt / ramp).min(1.0);
            [f[0] * s, f[1] * s, 9.81, 0.0, 0.0, 0.0]
        })
        .collect()
}

/// The tilt mechanism on every preset with its shipped tuning, at 20 Hz:
/// a braking of −3 m/s² (and a corner of 2 m/s²; held longer, the moog-class
/// legs run out with its tuning) after a 0.5 s ramp, held
/// until the filters have settled. The pitch (roll) rate never exceeds the tilt-rate limit
/// (to rounding: the DoF follows its desired motion exactly, so the
/// tracking PD adds nothing), reaches it while the tilt
/// builds up (where the low-passed target rises faster than that),
/// and the angle settles at `−asin(k f_x / g)` (`asin(k f_y / g)`),
/// capped at 90 % of the range, to 1e-4 rad; the head's specific force is
/// then the tilted share of gravity, `−g sin θ` (`g sin φ cos θ`), to
/// 1e-3 m/s², as the translations have washed out.
#[test]
fn tilt_rises_at_its_rate_limit_to_the_tilted_share_of_gravity() {
    let dt = 0.05;
    for &preset in Preset::ALL {
        let def = preset.chain();
        let plant =
            presets::chain(preset.name(), Variant::Exact.name()).expect("a generated preset");
        let n = def.dofs().len();
        let settings = global_washout(preset, dt);
        let names: Vec<&str> = def.dofs().iter().map(|d| d.name.as_str()).collect();
        for (axis, force, name) in [(0usize, [-3.0, 0.0], "theta"), (1, [0.0, 2.0], "phi")] {
            let i = names.iter().position(|&m| m == name).unwrap();
            let limits = &def.dofs()[i].limits;
            let k_f = settings.tilt_gain() * force[axis];
            let uncapped = if axis == 0 {
                -(k_f / 9.81).asin()
            } else {
                (k_f / 9.81).asin()
            };
            // 90 % of the QP's position bounds (shrunk by the braking margin).
            let (lo, hi) = (limits.position.min, limits.position.max);
            let (margin, half) = (dt * dt / 4.0, 0.5 * (hi - lo));
            let (lo, hi) = (
                0.9 * (lo + limits.acceleration.max * margin + 1e-5 * half),
                0.9 * (hi + limits.acceleration.min * margin - 1e-5 * half),
            );
            let target = uncapped.clamp(lo, hi);
            let limit = settings.tilt_rate_limit();
            // Held until the slowest pole of the tilt and translational
            // filters has decayed 30 time constants past the tilt's ramp.
            let slowest = [
                settings.tilt_frequency(),
                settings.hp_frequency()[axis],
                settings.hp_break(),
                settings.rail_frequency()[axis],
                settings.rail_break(),
                settings.rail_crossover(),
            ]
            .into_iter()
            .fold(f64::INFINITY, f64::min);
            let seconds = 20.0 + target.abs() / limit + 30.0 / slowest;
            let mut w = Washout::new(plant, &def.layout().unwrap(), settings.clone()).unwrap();
            let reference = held(force, seconds, dt);
            let sim = simulate(plant, &mut w, &reference, &State::neutral(n).unwrap());
            let m = sim.metrics();
            assert_eq!((m.fallbacks, m.limit_violations), (0, 0), "{preset} {name}");
            let fastest = sim
                .records()
                .iter()
                .map(|r| r.qd[i].abs())
                .fold(0.0, f64::max);
            assert!(
                fastest <= limit * (1.0 + 1e-12),
                "{preset} {name}: {fastest} > {limit}"
            );
            // The low-passed target (critically damped, `w`) rises at most
            // at `|target| w / e`: where that is above the limit, the tilt
            // runs at the limit.
            let w = settings.tilt_frequency();
            if target.abs() * w / std::f64::consts::E > 1.05 * limit {
                assert!(
                    fastest >= 0.99 * limit,
                    "{preset} {name}: {fastest} < {limit}"
                );
            }
            let last = sim.records().last().unwrap();
            assert!(
                (last.q[i] - target).abs() < 1e-4,
                "{preset} {name}: {} vs {target}",
                last.q[i]
            );
            let (phi, theta) = (
                last.q[names.iter().position(|&m| m == "phi").unwrap()],
                last.q[names.iter().position(|&m| m == "theta").unwrap()],
            );
            let share = if axis == 0 {
                -9.81 * theta.sin()
            } else {
                9.81 * phi.sin() * theta.cos()
            };
            assert!(
                (last.y[axis] - share).abs() < 1e-3,
                "{preset} {name}: f {} vs {share}",
                last.y[axis]
            );
            println!(
                "{preset} {name}: target {:.3}°, reached {:.3}°, fastest {:.3}°/s, f {:.3}",
                target.to_degrees(),
                last.q[i].to_degrees(),
                fastest.to_degrees(),
                last.y[axis]
            );
        }
    }
}
