//! Test-only chain: a hexapod with exact specific force and body rates at a
//! CRP, and a central-finite-difference Jacobian with a dense pattern.
//! Stands in for the generated chains until they exist.
#![allow(dead_code)] // every test binary uses a different part of this module

use cuegen_runtime::Layout;
use kinematics_gen::{Preset, Variant};
use mpc::{integrate, Chain, Limits, Settings, State, MAX_DOF};
use studies::{simulate, Metrics, Scenario};

/// Gravity, m/s².
pub const G: f64 = 9.81;
/// CRP offset of the paper's Fig. 5 in the cabin body frame, m.
pub const CRP: [f64; 3] = [-0.185, 0.40, 1.4];
/// Neutral reference sample: level, at rest (`f = [0, 0, g]`).
pub const REST: [f64; 6] = [0.0, 0.0, G, 0.0, 0.0, 0.0];

const NAMES: [&str; 6] = ["x_h", "y_h", "z_h", "phi", "theta", "psi"];
/// Finite-difference step of the Jacobian: central differences of outputs
/// of size ~10 give truncation ~h²·10 and rounding ~1e-16·10/h, both
/// below 1e-9 at h = 1e-6.
const FD_STEP: f64 = 1e-6;

/// Hexapod `x_h, y_h, z_h, phi, theta, psi` with `R_IB = Rz(ψ)Ry(θ)Rx(φ)`,
/// `ω = W(φ, θ)·[φ̇, θ̇, ψ̇]`, `f_M = R_IBᵀ(p̈ + [0, 0, g])` and
/// `f_C = f_M + ω̇ × r + ω × (ω × r)`.
pub struct Hexapod {
    r: [f64; 3],
    limits: Limits,
    rows: Vec<usize>,
    cols: Vec<usize>,
    mrp: Option<Box<Hexapod>>,
}

/// The test limits: ±0.28 m, ±20°; ±0.5 m/s, ±30°/s; ±5 m/s², ±200°/s².
pub fn limits() -> Limits {
    let sym = |lin: f64, rot: f64| {
        let max = vec![lin, lin, lin, rot, rot, rot];
        (max.iter().map(|x| -x).collect::<Vec<_>>(), max)
    };
    let (q_min, q_max) = sym(0.28, 20f64.to_radians());
    let (qd_min, qd_max) = sym(0.5, 30f64.to_radians());
    let (qdd_min, qdd_max) = sym(5.0, 200f64.to_radians());
    Limits {
        q_min,
        q_max,
        qd_min,
        qd_max,
        qdd_min,
        qdd_max,
    }
}

/// The washout's layout of [`Hexapod::crp`], stated in code: its six
/// DoFs are the hexapod's, the head at [`CRP`].
pub fn layout() -> Layout {
    Layout {
        hexapod: Some([0, 1, 2, 3, 4, 5]),
        crp_offset: CRP,
        gravity: G,
        ..Layout::default()
    }
}

impl Hexapod {
    /// Outputs at offset `r`, without an MRP sibling.
    pub fn at(r: [f64; 3]) -> Self {
        let (rows, cols) = (0..6 * 18).map(|e| (e / 18, e % 18)).unzip();
        Hexapod {
            r,
            limits: limits(),
            rows,
            cols,
            mrp: None,
        }
    }

    /// Outputs at [`CRP`], offering the MRP sibling (`r = 0`).
    pub fn crp() -> Self {
        let mut h = Hexapod::at(CRP);
        h.mrp = Some(Box::new(Hexapod::at([0.0; 3])));
        h
    }

    /// `y = [f_C, ω]`.
    pub fn outputs(&self, q: &[f64], qd: &[f64], qdd: &[f64]) -> [f64; 6] {
        let (sf, cf) = q[3].sin_cos();
        let (st, ct) = q[4].sin_cos();
        let (sp, cp) = q[5].sin_cos();
        // R = Rz(ψ) Ry(θ) Rx(φ), row-major.
        let r_ib = [
            [cp * ct, cp * st * sf - sp * cf, cp * st * cf + sp * sf],
            [sp * ct, sp * st * sf + cp * cf, sp * st * cf - cp * sf],
            [-st, ct * sf, ct * cf],
        ];
        let a = [qdd[0], qdd[1], qdd[2] + G];
        let f_m: [f64; 3] = std::array::from_fn(|j| (0..3).map(|i| r_ib[i][j] * a[i]).sum());
        let w = [[1.0, 0.0, -st], [0.0, cf, sf * ct], [0.0, -sf, cf * ct]];
        let dw_dphi = [[0.0, 0.0, 0.0], [0.0, -sf, cf * ct], [0.0, -cf, -sf * ct]];
        let dw_dtheta = [[0.0, 0.0, -ct], [0.0, 0.0, -sf * st], [0.0, 0.0, -cf * st]];
        let (rate, acc) = (&qd[3..6], &qdd[3..6]);
        let omega: [f64; 3] = std::array::from_fn(|i| (0..3).map(|j| w[i][j] * rate[j]).sum());
        let omega_dot: [f64; 3] = std::array::from_fn(|i| {
            (0..3)
                .map(|j| {
                    (dw_dphi[i][j] * rate[0] + dw_dtheta[i][j] * rate[1]) * rate[j]
                        + w[i][j] * acc[j]
                })
                .sum()
        });
        let wxr = cross(&omega, &self.r);
        let tangential = cross(&omega_dot, &self.r);
        let centripetal = cross(&omega, &wxr);
        [
            f_m[0] + tangential[0] + centripetal[0],
            f_m[1] + tangential[1] + centripetal[1],
            f_m[2] + tangential[2] + centripetal[2],
            omega[0],
            omega[1],
            omega[2],
        ]
    }
}

pub fn cross(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

impl Chain for Hexapod {
    fn dof(&self) -> usize {
        6
    }
    fn dof_names(&self) -> &[&str] {
        &NAMES
    }
    fn limits(&self) -> &Limits {
        &self.limits
    }
    fn jacobian_rows(&self) -> &[usize] {
        &self.rows
    }
    fn jacobian_cols(&self) -> &[usize] {
        &self.cols
    }
    fn eval(&self, q: &[f64], qd: &[f64], qdd: &[f64], y: &mut [f64; 6]) {
        *y = self.outputs(q, qd, qdd);
    }
    fn eval_with_jacobian(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        y: &mut [f64; 6],
        jac: &mut [f64],
    ) {
        *y = self.outputs(q, qd, qdd);
        let mut w = [0.0; 18];
        w[..6].copy_from_slice(q);
        w[6..12].copy_from_slice(qd);
        w[12..].copy_from_slice(qdd);
        for col in 0..18 {
            let mut plus = w;
            let mut minus = w;
            plus[col] += FD_STEP;
            minus[col] -= FD_STEP;
            let yp = self.outputs(&plus[..6], &plus[6..12], &plus[12..]);
            let ym = self.outputs(&minus[..6], &minus[6..12], &minus[12..]);
            for row in 0..6 {
                jac[row * 18 + col] = (yp[row] - ym[row]) / (2.0 * FD_STEP);
            }
        }
    }
    fn mrp(&self) -> Option<&dyn Chain> {
        self.mrp.as_deref().map(|h| h as &dyn Chain)
    }
}

/// `rows` samples of the reference `f(t)` at step `dt`.
pub fn reference(rows: usize, dt: f64, f: impl Fn(f64) -> [f64; 6]) -> Vec<[f64; 6]> {
    (0..rows).map(|k| f(k as f64 * dt)).collect()
}

/// Sustained longitudinal step of `a` m/s² starting at `t0`.
pub fn longitudinal_step(a: f64, t0: f64) -> impl Fn(f64) -> [f64; 6] {
    move |t| {
        let mut r = REST;
        if t >= t0 {
            r[0] = a;
        }
        r
    }
}

/// Lateral sine of amplitude `a` m/s² and angular frequency `w` rad/s.
pub fn lateral_sine(a: f64, w: f64) -> impl Fn(f64) -> [f64; 6] {
    move |t| {
        let mut r = REST;
        r[1] = a * (w * t).sin();
        r
    }
}

/// The plant: exact integration of `qdd` held for `dt` from `state`.
pub fn advance(state: &State, qdd: &[f64], dt: f64) -> State {
    let n = state.dof();
    let (mut q, mut qd) = ([0.0; MAX_DOF], [0.0; MAX_DOF]);
    for i in 0..n {
        (q[i], qd[i]) = integrate(state.q()[i], state.qd()[i], qdd[i], dt);
    }
    State::new(&q[..n], &qd[..n]).unwrap()
}

/// The metrics of `scenario` run in closed loop on the exact generated
/// `preset` with `settings`, from neutral.
pub fn run_scenario(preset: Preset, scenario: Scenario, settings: Settings) -> Metrics {
    let chain = presets::chain(preset.name(), Variant::Exact.name()).expect("a generated preset");
    let reference = scenario.reference(settings.dt()).unwrap();
    let mut mpc = mpc::Mpc::new(chain, settings).unwrap();
    let sim = simulate(
        chain,
        &mut mpc,
        reference.samples(),
        &State::neutral(chain.dof()).unwrap(),
    );
    sim.metrics()
}
