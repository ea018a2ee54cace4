//! The rotations of the cabin: its attitude and body rates from the
//! yaw-drive's and the hexapod's angles and rates, and the hexapod's Euler
//! rates for given platform rates.

use cuegen_runtime::Layout;
use nalgebra::{Rotation3, Vector3};

/// `R_IB` of the rails, yaw-drive and hexapod (a held DoF is at neutral):
/// the hexapod's `Rz(ψ) Ry(θ) Rx(φ)` after the yaw-drive's `Rz(ψ_d)`, or
/// before it when the drive sits above the hexapod.
pub(crate) fn attitude(psi_d: f64, phi: f64, theta: f64, psi: f64, lay: Layout) -> Rotation3<f64> {
    let hexapod = Rotation3::from_euler_angles(phi, theta, psi);
    let drive = Rotation3::from_axis_angle(&Vector3::z_axis(), psi_d);
    if lay.yaw_drive_above_hexapod {
        hexapod * drive
    } else {
        drive * hexapod
    }
}

/// `a × b`.
pub(crate) fn cross(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    Vector3::from(*a).cross(&Vector3::from(*b)).into()
}

/// Body rates of the cabin for the hexapod's Euler rates `euler` at roll
/// `phi`, pitch `theta` and the yaw-drive's angle `psi_d` and rate
/// `yaw_drive`, from `S(ω) = R_IBᵀ Ṙ_IB` of the two layouts: below the
/// hexapod, `ω = W(φ, θ) [φ̇, θ̇, ψ̇ + ψ̇_d]`; above it,
/// `ω = Rz(ψ_d)ᵀ W(φ, θ) [φ̇, θ̇, ψ̇] + ψ̇_d e_z`, with
/// `W(φ, θ) d = [d₀ − sθ d₂, cφ d₁ + sφ cθ d₂, −sφ d₁ + cφ cθ d₂]`.
pub(crate) fn body_rates(
    phi: f64,
    theta: f64,
    euler: [f64; 3],
    psi_d: f64,
    yaw_drive: f64,
    yaw_above: bool,
) -> [f64; 3] {
    let w = |d: [f64; 3]| cuegen_runtime::body_rates(phi, theta, d);
    if yaw_above {
        let drive = Rotation3::from_axis_angle(&Vector3::z_axis(), psi_d);
        let h = drive.inverse_transform_vector(&Vector3::from(w(euler)));
        [h[0], h[1], h[2] + yaw_drive]
    } else {
        w([euler[0], euler[1], euler[2] + yaw_drive])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `body_rates` is `S(ω) = R_IBᵀ Ṙ_IB` of `attitude`, by central
    /// differences of the rotation along the rates (error O(h²) ≈ 1e-10),
    /// with the yaw-drive below and above the hexapod.
    #[test]
    fn body_rates_are_those_of_the_composed_rotation() {
        let (angles, rates) = ([0.2, 0.3, -0.25, 0.4], [0.7, -0.5, 0.3, -0.6]);
        for yaw_above in [false, true] {
            let lay = Layout {
                yaw_drive: Some(0),
                hexapod: Some([1, 2, 3, 4, 5, 6]),
                yaw_drive_above_hexapod: yaw_above,
                ..Layout::default()
            };
            let at = |t: f64| {
                let a: [f64; 4] = std::array::from_fn(|i| angles[i] + rates[i] * t);
                attitude(a[0], a[1], a[2], a[3], lay)
            };
            let h = 1e-5;
            let (r, plus, minus) = (at(0.0), at(h), at(-h));
            // S = Rᵀ Ṙ, Ṙ by central differences.
            let s: [[f64; 3]; 3] = std::array::from_fn(|i| {
                std::array::from_fn(|j| {
                    (0..3)
                        .map(|k| r[(k, i)] * (plus[(k, j)] - minus[(k, j)]) / (2.0 * h))
                        .sum()
                })
            });
            let want = [s[2][1], s[0][2], s[1][0]];
            let [psi_d, phi, theta, _] = angles;
            let euler = [rates[1], rates[2], rates[3]];
            let got = body_rates(phi, theta, euler, psi_d, rates[0], yaw_above);
            for c in 0..3 {
                assert!(
                    (got[c] - want[c]).abs() < 1e-9,
                    "{yaw_above} {c}: {got:?} {want:?}"
                );
            }
        }
    }
}
