//! The maps between the Euler rates of cuegen's intrinsic z-y'-x'' angles
//! (`R = Rz(ψ) Ry(θ) Rx(φ)`, docs/CONVENTIONS.md) and body rates: the one
//! definition the washout and the live decoders share.

/// Body rates `ω = W(φ, θ) [φ̇, θ̇, ψ̇]` of the Euler rates `rates` at roll
/// `phi` and pitch `theta`: `[φ̇ − sθ ψ̇, cφ θ̇ + sφ cθ ψ̇, −sφ θ̇ + cφ cθ ψ̇]`.
///
/// ```
/// let w = cuegen_runtime::body_rates(0.0, 0.0, [0.1, 0.2, 0.3]);
/// assert_eq!(w, [0.1, 0.2, 0.3]);
/// ```
pub fn body_rates(phi: f64, theta: f64, rates: [f64; 3]) -> [f64; 3] {
    let (sf, cf) = phi.sin_cos();
    let (st, ct) = theta.sin_cos();
    [
        rates[0] - st * rates[2],
        cf * rates[1] + sf * ct * rates[2],
        -sf * rates[1] + cf * ct * rates[2],
    ]
}

/// Euler rates `[φ̇, θ̇, ψ̇]` of the body rates `omega`: the inverse of
/// [`body_rates`], away from θ = ±90°.
pub fn euler_rates(phi: f64, theta: f64, omega: [f64; 3]) -> [f64; 3] {
    let (sf, cf) = phi.sin_cos();
    let (st, ct) = theta.sin_cos();
    let psi_rate = (sf * omega[1] + cf * omega[2]) / ct;
    [
        omega[0] + st * psi_rate,
        cf * omega[1] - sf * omega[2],
        psi_rate,
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `body_rates` is `S(ω) = Rᵀ Ṙ` of `R = Rz(ψ) Ry(θ) Rx(φ)` (nalgebra's), by
    /// central differences along the rates (error O(h²)), and
    /// `euler_rates` inverts it.
    #[test]
    fn body_rates_are_those_of_the_rotation_and_invert() {
        let (angles, rates) = ([0.3, -0.2, 0.7], [0.4, -0.5, 0.6]);
        // nalgebra's roll-pitch-yaw angles are `Rz(ψ) Ry(θ) Rx(φ)`.
        let at = |t: f64| {
            let a: [f64; 3] = std::array::from_fn(|i| angles[i] + rates[i] * t);
            nalgebra::Rotation3::from_euler_angles(a[0], a[1], a[2])
        };
        let h = 1e-5;
        let (r, plus, minus) = (at(0.0), at(h), at(-h));
        let s = |i: usize, j: usize| -> f64 {
            (0..3)
                .map(|k| r[(k, i)] * (plus[(k, j)] - minus[(k, j)]) / (2.0 * h))
                .sum()
        };
        let want = [s(2, 1), s(0, 2), s(1, 0)];
        let got = body_rates(angles[0], angles[1], rates);
        for c in 0..3 {
            assert!((got[c] - want[c]).abs() < 1e-9, "{got:?} vs {want:?}");
        }
        let back = euler_rates(angles[0], angles[1], got);
        for c in 0..3 {
            assert!((back[c] - rates[c]).abs() < 1e-14, "{back:?} vs {rates:?}");
        }
    }
}
