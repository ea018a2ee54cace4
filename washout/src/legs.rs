//! The washout's leg evaluation for its safety check: the hexapod's six
//! legs in closed form from its own DoFs (the layout's joints,
//! docs/CONVENTIONS.md "Hexapod legs"), so the check along the braking
//! path costs no tape interpretation. Equal to the chain's tapes to
//! round-off (`legs_match_the_tapes` below).
//!
//! At the hexapod pose `[x, y, z, φ, θ, ψ]`, `R = Rz(ψ) Ry(θ) Rx(φ)`, leg
//! `i` is `d_i = t + u_i − b_i` with `t = [x, y, z + h]` and `u_i = R p_i`.
//! With the spatial rotation axes `a_ψ = e_z`, `a_θ = Rz(ψ) e_y`,
//! `a_φ = Rz(ψ) Ry(θ) e_x` (`∂R/∂α = S(a_α) R`), the angular velocity is
//! `ω = Σ α̇ a_α` and
//!
//! ```text
//! ω̇ = Σ α̈ a_α + θ̇ ψ̇ (e_z × a_θ) + φ̇ (ψ̇ e_z + θ̇ a_θ) × a_φ
//! ḋ = ṫ + ω × u,   d̈ = ẗ + ω̇ × u + ω × (ω × u)
//! l = |d|,   l̇ = d·ḋ / l,   l̈ = (ḋ·ḋ + d·d̈ − l̇²) / l
//! ∂l/∂t = d / l,   ∂l/∂α = (d / l)·(a_α × u).
//! ```

use cuegen_runtime::{HexapodJoints, HexapodLimits, LegLimits, LegOutputs, Legs};
use nalgebra::{Rotation3, Vector3};

use crate::rotation::cross;

/// A hexapod's legs in closed form (see the module docs), with the limits
/// and Jacobian pattern of the chain's own leg evaluation.
#[derive(Clone, Debug)]
pub(crate) struct HexapodLegs {
    base: [[f64; 3]; 6],
    platform: [[f64; 3]; 6],
    height: f64,
    /// Chain indices of the hexapod's `x, y, z, φ, θ, ψ`.
    dofs: [usize; 6],
    limits: LegLimits,
    hexapod_limits: HexapodLimits,
    rows: Vec<usize>,
    cols: Vec<usize>,
    /// Per Jacobian entry, the pose component (0..6) of its column.
    pose_of: Vec<usize>,
}

impl HexapodLegs {
    /// The legs of `joints` for the hexapod at chain DoFs `dofs`, with the
    /// limits and pattern of `chain_legs` (the chain's evaluation); `None`
    /// if its columns are not all among those DoFs.
    pub(crate) fn new(
        joints: &HexapodJoints,
        dofs: [usize; 6],
        chain_legs: &dyn Legs,
    ) -> Option<Self> {
        let cols = chain_legs.leg_jacobian_cols().to_vec();
        let pose_of = cols
            .iter()
            .map(|c| dofs.iter().position(|d| d == c))
            .collect::<Option<_>>()?;
        Some(HexapodLegs {
            base: joints.base,
            platform: joints.platform,
            height: joints.neutral_height,
            dofs,
            limits: *chain_legs.leg_limits(),
            hexapod_limits: chain_legs.hexapod_limits(),
            rows: chain_legs.leg_jacobian_rows().to_vec(),
            cols,
            pose_of,
        })
    }

    /// Leg outputs and `∂l/∂pose` (rows: legs) at the hexapod's pose,
    /// rates and accelerations.
    fn evaluate(&self, p: &[f64; 6], v: &[f64; 6], a: &[f64; 6]) -> (LegOutputs, [[f64; 6]; 6]) {
        let r = Rotation3::from_euler_angles(p[3], p[4], p[5]);
        let (st, ct) = p[4].sin_cos();
        let (sp, cp) = p[5].sin_cos();
        let ez = [0.0, 0.0, 1.0];
        let a_theta = [-sp, cp, 0.0];
        let a_phi = [cp * ct, sp * ct, -st];
        let axes = [a_phi, a_theta, ez];
        let (dphi, dtheta, dpsi) = (v[3], v[4], v[5]);
        let omega: [f64; 3] =
            std::array::from_fn(|k| dphi * a_phi[k] + dtheta * a_theta[k] + dpsi * ez[k]);
        let turn = cross(&ez, &a_theta);
        let zy: [f64; 3] = std::array::from_fn(|k| dpsi * ez[k] + dtheta * a_theta[k]);
        let zy_phi = cross(&zy, &a_phi);
        let omega_dot: [f64; 3] = std::array::from_fn(|k| {
            a[3] * a_phi[k]
                + a[4] * a_theta[k]
                + a[5] * ez[k]
                + dtheta * dpsi * turn[k]
                + dphi * zy_phi[k]
        });
        let t = [p[0], p[1], p[2] + self.height];
        let mut out = LegOutputs::default();
        let mut jac = [[0.0; 6]; 6];
        for (i, row) in jac.iter_mut().enumerate() {
            let q = self.platform[i];
            let u: [f64; 3] = (r * Vector3::from(q)).into();
            let d: [f64; 3] = std::array::from_fn(|k| t[k] + u[k] - self.base[i][k]);
            let (wu, wdu) = (cross(&omega, &u), cross(&omega_dot, &u));
            let wwu = cross(&omega, &wu);
            let dd: [f64; 3] = std::array::from_fn(|k| v[k] + wu[k]);
            let ddd: [f64; 3] = std::array::from_fn(|k| a[k] + wdu[k] + wwu[k]);
            let l = dot(&d, &d).sqrt();
            let rate = dot(&d, &dd) / l;
            out.length[i] = l;
            out.velocity[i] = rate;
            out.acceleration[i] = (dot(&dd, &dd) + dot(&d, &ddd) - rate * rate) / l;
            let n = d.map(|x| x / l);
            *row = [
                n[0],
                n[1],
                n[2],
                dot(&n, &cross(&axes[0], &u)),
                dot(&n, &cross(&axes[1], &u)),
                dot(&n, &cross(&axes[2], &u)),
            ];
        }
        (out, jac)
    }

    fn pose(&self, x: &[f64]) -> [f64; 6] {
        self.dofs.map(|i| x[i])
    }
}

impl Legs for HexapodLegs {
    fn leg_limits(&self) -> &LegLimits {
        &self.limits
    }
    fn leg_jacobian_rows(&self) -> &[usize] {
        &self.rows
    }
    fn leg_jacobian_cols(&self) -> &[usize] {
        &self.cols
    }
    fn leg_lengths(&self, q: &[f64], length: &mut [f64; 6]) {
        *length = self.evaluate(&self.pose(q), &[0.0; 6], &[0.0; 6]).0.length;
    }
    fn eval_legs(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        legs: &mut LegOutputs,
        jac: &mut [f64],
    ) {
        let (out, j) = self.evaluate(&self.pose(q), &self.pose(qd), &self.pose(qdd));
        *legs = out;
        for (k, value) in jac.iter_mut().enumerate() {
            *value = j[self.rows[k]][self.pose_of[k]];
        }
    }
    fn hexapod_limits(&self) -> HexapodLimits {
        self.hexapod_limits
    }
}

fn dot(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[cfg(test)]
mod tests {
    use super::*;
    use kinematics_gen::{Preset, RuntimeChain, Variant};
    use mpc::Chain;

    /// On every preset with a geometry, at random poses, rates and
    /// accelerations of every DoF (the yaw-drive and rails included, which
    /// the legs do not see), the closed form gives the tapes' lengths,
    /// velocities, accelerations and Jacobian values to 1e-10 (relative to
    /// the leg length, m).
    #[test]
    fn legs_match_the_tapes() {
        let mut seed = 0x9E37_79B9_7F4A_7C15u64;
        let mut uniform = |lo: f64, hi: f64| {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            lo + (hi - lo) * (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut checked = 0;
        for &preset in Preset::ALL {
            let def = preset.chain();
            let Some(geometry) = def.hexapod_geometry() else {
                continue;
            };
            let layout = def.layout().unwrap();
            let tape = RuntimeChain::new(&def, Variant::Exact).unwrap();
            let chain_legs = tape.legs().unwrap();
            let (joints, dofs) = (layout.hexapod_joints.unwrap(), layout.hexapod.unwrap());
            let legs = HexapodLegs::new(&joints, dofs, chain_legs).unwrap();
            let n = def.dofs().len();
            let nnz = chain_legs.leg_jacobian_rows().len();
            for _ in 0..200 {
                let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
                for i in 0..n {
                    let l = &def.dofs()[i].limits;
                    q[i] = uniform(0.5 * l.position.min, 0.5 * l.position.max);
                    qd[i] = uniform(l.velocity.min, l.velocity.max);
                    qdd[i] = uniform(l.acceleration.min, l.acceleration.max);
                }
                let (mut a, mut b) = (LegOutputs::default(), LegOutputs::default());
                let (mut ja, mut jb) = (vec![0.0; nnz], vec![0.0; nnz]);
                chain_legs.eval_legs(&q, &qd, &qdd, &mut a, &mut ja);
                legs.eval_legs(&q, &qd, &qdd, &mut b, &mut jb);
                let scale = geometry.leg_length.max;
                for k in 0..6 {
                    for (x, y) in [
                        (a.length[k], b.length[k]),
                        (a.velocity[k], b.velocity[k]),
                        (a.acceleration[k], b.acceleration[k]),
                    ] {
                        assert!((x - y).abs() < 1e-10 * scale, "{preset} leg {k}: {x} {y}");
                    }
                }
                for (x, y) in ja.iter().zip(&jb) {
                    assert!((x - y).abs() < 1e-10 * scale, "{preset}: {x} {y}");
                }
                let mut lengths = [0.0; 6];
                legs.leg_lengths(&q, &mut lengths);
                assert_eq!(lengths, b.length);
                checked += 1;
            }
        }
        assert_eq!(checked, 3 * 200);
    }
}
