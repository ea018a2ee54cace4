//! Attitude kinematics shared by the decoders of other simulators' packets:
//! cuegen's intrinsic z-y'-x'' Euler angles (docs/CONVENTIONS.md), their
//! rotation, the derivative of the body rates and gravity in the body
//! frame (the maps between Euler rates and body rates are the runtime's,
//! `cuegen_runtime::{body_rates, euler_rates}`).

use nalgebra::Vector3;

/// `R_IB = Rz(ψ) Ry(θ) Rx(φ)`, rows.
pub(crate) fn rotation(phi: f64, theta: f64, psi: f64) -> [[f64; 3]; 3] {
    let (sf, cf) = phi.sin_cos();
    let (st, ct) = theta.sin_cos();
    let (sp, cp) = psi.sin_cos();
    [
        [cp * ct, cp * st * sf - sp * cf, cp * st * cf + sp * sf],
        [sp * ct, sp * st * sf + cp * cf, sp * st * cf - cp * sf],
        [-st, ct * sf, ct * cf],
    ]
}

/// `d/dt ω` for Euler rates `e` and accelerations `ė`.
pub(crate) fn body_rate_derivative(phi: f64, theta: f64, e: [f64; 3], de: [f64; 3]) -> [f64; 3] {
    let (sf, cf) = phi.sin_cos();
    let (st, ct) = theta.sin_cos();
    let [dphi, dtheta, dpsi] = e;
    let [ddphi, ddtheta, ddpsi] = de;
    [
        ddphi - ddpsi * st - dpsi * ct * dtheta,
        ddtheta * cf - dtheta * sf * dphi
            + ddpsi * sf * ct
            + dpsi * (cf * ct * dphi - sf * st * dtheta),
        -ddtheta * sf - dtheta * cf * dphi + ddpsi * cf * ct
            - dpsi * (sf * ct * dphi + cf * st * dtheta),
    ]
}

pub(crate) fn dot(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// `a × b`.
pub(crate) fn cross(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    Vector3::from(*a).cross(&Vector3::from(*b)).into()
}

/// Gravity's specific force in the body frame at roll `phi` and pitch
/// `theta`: `R_IBᵀ [0, 0, g] = g [−sin θ, sin φ cos θ, cos φ cos θ]`
/// (yaw does not enter).
pub(crate) fn gravity_in_body(phi: f64, theta: f64, g: f64) -> [f64; 3] {
    let (sf, cf) = phi.sin_cos();
    let (st, ct) = theta.sin_cos();
    [-g * st, g * sf * ct, g * cf * ct]
}

#[cfg(test)]
mod tests {
    use super::*;
    use cuegen_runtime::body_rates;

    fn close(a: &[f64], b: &[f64], tol: f64) {
        for (x, y) in a.iter().zip(b) {
            assert!((x - y).abs() < tol, "{a:?} vs {b:?}");
        }
    }

    /// The derivative of the body rates matches finite differences of
    /// `body_rates` along a smooth path of the Euler angles.
    #[test]
    fn body_rate_derivative_matches_finite_differences() {
        let path = |t: f64| [0.3 * t.sin(), -0.2 * (1.1 * t).cos(), 0.5 * t];
        let rate = |t: f64| [0.3 * t.cos(), 0.22 * (1.1 * t).sin(), 0.5];
        let accel = |t: f64| [-0.3 * t.sin(), 0.242 * (1.1 * t).cos(), 0.0];
        let h = 1e-6;
        for t in [0.1, 0.7, 1.9] {
            let w = |t: f64| {
                let [p, th, _] = path(t);
                body_rates(p, th, rate(t))
            };
            let fd: Vec<f64> = (0..3)
                .map(|i| (w(t + h)[i] - w(t - h)[i]) / (2.0 * h))
                .collect();
            let [p, th, _] = path(t);
            close(&body_rate_derivative(p, th, rate(t), accel(t)), &fd, 1e-8);
        }
    }

    /// Gravity in the body frame is the last row of `R_IB` times g, at any
    /// yaw.
    #[test]
    fn gravity_in_body_is_the_rotated_vertical() {
        for (phi, theta, psi) in [(0.1, -0.2, 0.3), (-0.5, 0.4, 2.0), (0.0, 0.0, -1.0)] {
            let r = rotation(phi, theta, psi);
            close(
                &gravity_in_body(phi, theta, 9.81),
                &r[2].map(|c| 9.81 * c),
                1e-12,
            );
        }
    }
}
